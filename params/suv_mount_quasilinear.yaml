# Quasi-linear hydraulic mount for the example SUV (paper_notes.md, A25): every parameter of mount D
# x 1.5, like the SUV's body masses and its rubber mount, so that the inertia-track resonance
# sqrt(k_1 / m_ie) stays where mount D's is. Its fluid and approximate models
# (suv_mount_fluid.yaml, suv_mount_approximate.yaml) are mount D's with the same scaling.
type: quasi_linear
name: SUV hydraulic mount, quasi-linear at X = 2 mm
source: params/suv_mount_quasilinear.yaml header (mount D x 1.5)
excitation_pp: 2 mm
k_r: 570 N/mm
b_r: 213 N-s/m
k_1: 516 N/mm
b_ie: 3450 N-s/m
m_ie: 56.4 kg
