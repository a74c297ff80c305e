# A second example study (issue 16): the example SUV of params/suv_*.yaml with three of its mounts,
# on reduced grids so that it runs in a few minutes (tests/test_own_study.py runs it end to end).
#   snakemake --cores 2 --configfile config/study_suv.yaml --report results/report.html --report-after-run
# Every key not given here is config/config.yaml's; `mounts:` is the study's whole set of mounts
# (it replaces the default's, it is not merged into it), so the paper's direct-inversion table,
# approximate models and their studies are not run (README, "Your own vehicle").
vehicle: params/suv_half.yaml
mounts:
  rubber: params/suv_mount_rubber.yaml
  quasi_linear: params/suv_mount_quasilinear.yaml
  fluid: params/suv_mount_fluid.yaml
# Fig. 8 on the rig: one amplitude, 2-50 Hz every 6 Hz.
fig8:
  amplitudes_pp_mm: [2.0]
  freq_min_hz: 2.0
  freq_max_hz: 50.0
  freq_step_hz: 6.0
fig4:
  freq_min_hz: 1.0
  freq_max_hz: 50.0
  freq_step_hz: 0.25
# Fig. 10: the quasi-linear and the fixed-decoupler fluid model only, on a 6 s record.
fig9:
  duration_s: 6.0
fig10:
  run_models: [quasi_linear, fluid_fixed]
  figure_models: [quasi_linear, fluid_fixed]
  other_models: [quasi_linear, fluid_fixed]
# No design sweep: the example sweep is of the paper's mount D; nor the claims robustness (of the
# paper's claims about mount D).
sweeps: []
claims_robustness: null
