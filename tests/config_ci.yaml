# A smaller Fig. 8 grid for the end-to-end test in CI (tests/test_pipeline.py): the amplitudes the
# claims and the direct-inversion table need, 8 frequencies over 1-50 Hz. `make all` uses the full
# grid of config/config.yaml.
fig8:
  amplitudes_pp_mm: [0.3, 2.0, 3.0]
  freq_min_hz: 1.0
  freq_max_hz: 50.0
  freq_step_hz: 7.0
# Fig. 10 in CI: the two models the paper plots and the approximate model (about 50 s of integration);
# the free decoupler and the non-linearity switches run in `make all` (their physics is in the tests).
fig10:
  run_models: [quasi_linear, fluid_fixed, approximate]
  other_models: [quasi_linear, approximate]
