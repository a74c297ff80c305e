# Hydraulic mount for the example SUV (params/suv_half.yaml; paper_notes.md, A25), non-linear fluid
# model (Eqs. 1-6, Fig. 5). Mount D's fluid system (params/mount_D_fluid.yaml, A11) with the piston
# area A_r x 1.2247 = sqrt(1.5): the chamber compliances, track and decoupler inertances and
# resistances stay (the same fluid passages), so every equivalent mechanical parameter A_r^2 x (...)
# -- k_1, m_ie, b_ie, b_de, k_2 -- grows by 1.5, like the quasi-linear SUV mount; k_r, b_r and m_r
# are mount D's x 1.5, and the decoupler area grows with A_r so that l_ge = l_g A_d / A_r stays 0.33 mm.
type: fluid
name: SUV hydraulic mount, fluid model
source: params/suv_mount_fluid.yaml header (mount D's fluid model, A_r x sqrt(1.5))
decoupler: free
k_r: 563.6 N/mm
b_r: 287.4 N-s/m
m_r: 0.45 kg
piston_area: 36.74 cm^2
top_compliance: 1.316e-11 m^5/N
vacuum_pressure: -60 kPa
vacuum_compliance_ratio: 4
bottom_compliance: 9.0e-10 m^5/N
track_inertance: 4.46e6 kg/m^4
track_resistance: 3.3e7 Pa*s/m^3
track_turbulent_resistance: 1.013e12 Pa*s^2/m^6
decoupler_inertance: 1575 kg/m^4
decoupler_resistance: 5.56e6 Pa*s/m^3
decoupler_turbulent_resistance: 1.3e8 Pa*s^2/m^6
decoupler_area: 24.49 cm^2
decoupler_gap: 0.5 mm
