# The example SUV's hydraulic mount (paper_notes.md, A25), approximate clearance model (Eqs. 7-12,
# Fig. 6), the paper's reading: k_1, b_ie, m_ie at the nominal amplitude from the quasi-linear estimate
# of the fluid model's virtual measurement there, the others from Table 5 (paper_notes.md, A27).
type: approximate
name: SUV hydraulic mount, approximate model
source: Table 5 applied to params/suv_mount_fluid.yaml
fluid_model: suv_mount_fluid.yaml
track_resistance: quasi_linear_estimate
