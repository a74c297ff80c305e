# Design sweep: how the decoupler gap and the inertia track's turbulent loss of mount D (fluid
# model) trade the engine-bounce damping against the stiffness at small, high-frequency motion.
# `make all` runs it (rules sweep_*); `hydromount sweep run` runs it without Snakemake. Paths are
# relative to this file. paper_notes.md, A21.
name: decoupler_design
description: Mount D (fluid model), decoupler gap x inertia-track turbulent resistance
vehicle: ../params/vehicle_half.yaml
mounts:
  fluid: ../params/mount_D_fluid.yaml
sampling: grid
parameters:
  # Mount D's own gap is 0.5 mm; at 0.2 mm p-p the plate stays free for gaps above ~0.15 mm.
  mount.decoupler_gap: {start: 0.1 mm, stop: 0.5 mm, num: 5}
  # Mount D's own R_i1 is 1.206e12 Pa s^2/m^6 (params/mount_D_fluid.yaml).
  mount.track_turbulent_resistance: {start: 0.25e12 Pa*s^2/m^6, stop: 4.0e12 Pa*s^2/m^6, num: 4, spacing: log}
chunk_size: 10
outputs:
  dynamic_stiffness:
    amplitudes_pp_mm: [0.2, 1.0]
    freqs_hz: [2, 4, 6, 8, 10, 15, 25, 50]
  # Engine bounce from the quasi-linear mount fitted to each point's K* at 1 mm (Fig. 8 -> Table 4).
  modes: {amplitude_pp_mm: 1.0}
  transmitted_force: {force_amplitude_n: 1000, freq_hz: 10, duration_s: 3, periods: 10}
