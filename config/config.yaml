# Inputs of the pipeline. Point these at your own files to rerun every study on your vehicle/mount.
vehicle: params/vehicle_half.yaml
mounts:
  rubber: params/mount_rubber.yaml
  quasi_linear: params/mount_quasilinear_D.yaml
  # Mount D by its dynamic-stiffness table (direct inversion); the table itself is built by the
  # rule mount_D_dynamic_stiffness from the quasi-linear mount (paper_notes.md, A8).
  direct_inversion: params/mount_D_direct_inversion.yaml
paper_results: data/paper_results.yaml
replication_notes: data/replication_notes.yaml
# Fig. 4: accelerance FRFs over a frequency grid [Hz].
fig4:
  freq_min_hz: 1.0
  freq_max_hz: 50.0
  freq_step_hz: 0.05
# Fig. 9: the engine force and how its time response becomes a spectrum (paper_notes.md, A9).
fig9:
  force_amplitude_n: 1000.0
  force_freq_hz: 10.0
  duration_s: 20.0
  sample_rate_hz: 200.0
  window: end_taper
