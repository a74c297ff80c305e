# The two-sample example of sweeps/claims_robustness.yaml that `make all` runs (config
# claims_robustness; paper_notes.md, A28 says why each range).
name: claims_robustness_example
description: The unknowns the paper omits sampled, each sample calibrated to mount D, the paper's claims on each
vehicle: ../params/vehicle_half.yaml
mounts:
  fluid: ../params/mount_D_fluid.yaml
# seed 53: both of its samples are accepted, so that `make all` runs every claim (seed 14's two are
# not); one keeps the start-up transient (end taper, 38.6 s), the other drops it (Hann, 9.0 s)
sampling: {method: lhs, samples: 2, seed: 53}
parameters:
  mount.piston_area: {low: 20 cm^2, high: 50 cm^2}
  mount.track_resistance: {low: 1.5e7 Pa*s/m^3, high: 7.0e7 Pa*s/m^3, distribution: log_uniform}
  mount.bottom_compliance: {low: 3.0e-10 m^5/N, high: 3.0e-9 m^5/N, distribution: log_uniform}
  mount.free_gas_volume: {low: 0.001 cm^3, high: 0.1 cm^3, distribution: log_uniform}
  mount.vapour_pressure: {low: 1.5 kPa, high: 3.2 kPa}
  mount.decoupler_gap: {low: 0.3 mm, high: 0.7 mm}
  mount.vacuum_pressure: {low: -80 kPa, high: -40 kPa}
  mount.vacuum_compliance_ratio: {low: 2, high: 8, distribution: log_uniform}
  rubber.b_r: {low: 146.1 N-s/m, high: 160.4 N-s/m}
  spectra.duration_s: {low: 5 s, high: 40 s}
  spectra.transient: {choices: [kept, dropped]}
  spectra.window: {choices: [end_taper, rectangular, hann]}
chunk_size: 1
outputs:
  claims:
    target: ../params/mount_quasilinear_D.yaml
    paper_results: ../data/paper_results.yaml
    approximate_models:
      approximate: ../params/mount_D_approximate.yaml
      approximate_describing_function: ../params/mount_D_approximate_describing_function.yaml
      approximate_flow_law: ../params/mount_D_approximate_flow_law.yaml
    calibration: {amplitude_pp_mm: 2.0, tolerance: 0.05, max_iterations: 12}
    # config fig7 and fig8
    fig7: {freq_hz: 5.0, amplitude_pp_mm: 1.0}
    fig8: {amplitudes_pp_mm: [0.3, 0.5, 1.0, 2.0, 3.0], freq_min_hz: 1.0, freq_max_hz: 50.0, freq_step_hz: 1.0}
    rubber: ../params/mount_rubber.yaml
    # config fig9's force and sample rate, config fig10's rtol, the record the point's spectra.*: Fig. 9's
    # two linear vehicles (exact responses, under a second), Fig. 10's vehicle with the sample's mount
    # (decoupler fixed) and with mount D's quasi-linear model (a few seconds a sample)
    fig9: {force_amplitude_n: 1000.0, force_freq_hz: 10.0, sample_rate_hz: 200.0}
    fig10: {force_amplitude_n: 1000.0, force_freq_hz: 10.0, sample_rate_hz: 200.0, rtol: 1.0e-8}
