# Rubber mount for the example SUV (params/suv_half.yaml; paper_notes.md, A25): k_r scaled with
# the 180 kg powertrain so that its engine bounce stays near the paper's 8 Hz (k_r / m_engine:
# 450 N/mm / 180 kg against 300 N/mm / 125 kg), b_r with the same loss factor as the paper's
# 150 N-s/m at 300 N/mm (b_r / k_r = 0.5 ms).
type: rubber
name: SUV rubber mount
source: params/suv_mount_rubber.yaml header
k_r: 450 N/mm
b_r: 225 N-s/m
