# Design sweep: how the decoupler gap and the inertia track's turbulent loss of mount D (fluid
# model) change its dynamic stiffness, the engine-bounce damping and the force sent to the body.
# `make all` runs it (rule sweep_*); `hydromount sweep run` runs it without Snakemake. Paths are
# relative to this file. paper_notes.md, A21.
name: decoupler_design
description: Mount D (fluid model), decoupler gap x inertia-track turbulent resistance
vehicle: ../params/vehicle_half.yaml
mounts:
  fluid: ../params/mount_D_fluid.yaml
sampling: grid
parameters:
  mount.decoupler_gap: {start: 0.2 mm, stop: 1.0 mm, num: 5}
  mount.track_turbulent_resistance: {start: 0.25e12 Pa*s^2/m^6, stop: 4.0e12 Pa*s^2/m^6, num: 4, spacing: log}
chunk_size: 10
outputs:
  dynamic_stiffness:
    amplitudes_pp_mm: [0.1, 1.0]
    freqs_hz: [2, 5, 8, 10, 12, 15, 20, 30, 50]
  modes: {amplitude_pp_mm: 1.0}
  transmitted_force: {force_amplitude_n: 1000, freq_hz: 10, duration_s: 4, periods: 10}
