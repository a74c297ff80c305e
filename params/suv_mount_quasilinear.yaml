# Quasi-linear hydraulic mount for the example SUV (paper_notes.md, A25): mount D's parameters
# scaled by 1.5 (the powertrain mass ratio 180 / 125 = 1.44, rounded), so that its inertia-track
# resonance (sqrt(k_1 / m_ie)) stays where mount D's is and k_r / m_engine as for the rubber mount.
type: quasi_linear
name: SUV hydraulic mount, quasi-linear at X = 2 mm
source: params/suv_mount_quasilinear.yaml header (mount D x 1.5)
excitation_pp: 2 mm
k_r: 570 N/mm
b_r: 213 N-s/m
k_1: 516 N/mm
b_ie: 3450 N-s/m
m_ie: 56.4 kg
