# Mount D known only by its blocked dynamic stiffness: the direct-inversion benchmark of Fig. 4.
# The table is the fluid model's virtual measurement at X = 2 mm p-p (the "measured dynamic
# stiffness" the quasi-linear parameters were estimated from), written by the pipeline (rule
# mount_D_dynamic_stiffness; paper_notes.md, A8).
type: dynamic_stiffness_table
name: Hydraulic mount D, blocked dynamic stiffness (direct inversion)
source: hydromount stiffness --mount params/mount_D_fluid.yaml --amplitude-pp-mm 2
table: ../results/mount_D_dynamic_stiffness.csv
amplitude_pp: 2 mm
