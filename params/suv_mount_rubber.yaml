# Rubber mount for the example SUV (params/suv_half.yaml; paper_notes.md, A25): the paper's rubber
# mount x 1.5, like the SUV's body masses (k_r 450 N/mm), and b_r with the paper's ratio
# b_r / k_r = 0.5 ms (225 N-s/m). With the 250 kg powertrain the engine bounce is near 7 Hz.
type: rubber
name: SUV rubber mount
source: params/suv_mount_rubber.yaml header
k_r: 450 N/mm
b_r: 225 N-s/m
