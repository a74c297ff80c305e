# Mount D known only by its blocked dynamic stiffness: the direct-inversion benchmark of Fig. 4.
# Until the non-linear fluid model exists, the table is the quasi-linear mount D's own blocked
# dynamic stiffness, written by the pipeline (rule mount_D_dynamic_stiffness; paper_notes.md, A8).
type: dynamic_stiffness_table
name: Hydraulic mount D, blocked dynamic stiffness (direct inversion)
source: hydromount stiffness --mount params/mount_quasilinear_D.yaml
table: ../results/mount_D_dynamic_stiffness.csv
amplitude_pp: 2 mm
