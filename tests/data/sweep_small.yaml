# A small design sweep for the tests (kill-and-resume, SLURM, the sweep benchmark): two mounts x
# four points, two points a chunk, outputs cheap enough for a few seconds a chunk.
name: small
vehicle: ../../params/vehicle_half.yaml
mounts:
  fluid: ../../params/mount_D_fluid.yaml
  # The describing-function reading: at point 7 (gap 0.7 mm, k_r 450 N/mm) the paper's reading fails in
  # the vehicle's transmitted-force run (step size underflow at 1000 N); this fixture tests kill-and-resume.
  approximate: ../../params/mount_D_approximate_describing_function.yaml
sampling: grid
parameters:
  mount.decoupler_gap: {values: [0.3 mm, 0.7 mm]}
  mount.k_r: {values: [300 N/mm, 450 N/mm]}
chunk_size: 2
outputs:
  dynamic_stiffness: {amplitudes_pp_mm: [0.1, 1.0], freqs_hz: [4, 8, 12, 20, 40]}
  modes: {amplitude_pp_mm: 1.0}
  transmitted_force: {force_amplitude_n: 1000, freq_hz: 10, duration_s: 1.5, periods: 5}
