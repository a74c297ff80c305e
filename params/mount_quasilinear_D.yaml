# Quasi-linear hydraulic mount D of Fig. 1(c), parameters estimated at X = 2 mm (peak-to-peak).
# Topology (derived in paper_notes.md, A4): k_r || b_r engine-body; k_1 engine-m_ie; b_ie m_ie-body.
# The text prints b_r and b_ie in "Nm/s"; a damping coefficient is N-s/m (paper_notes.md, A5).
type: quasi_linear
name: Hydraulic mount D, quasi-linear at X = 2 mm
source: text above Table 4
excitation_pp: 2 mm
k_r: 379 N/mm
b_r: 142 N-s/m
k_1: 344 N/mm
b_ie: 2300 N-s/m
m_ie: 37.6 kg
