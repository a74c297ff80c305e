# Hydraulic mount D, approximate clearance model (Eqs. 7-12, Fig. 6), the paper's reading: the
# effective constants that follow the amplitude (k_1, b_ie, m_ie) are, at each nominal amplitude X,
# those of the quasi-linear estimate of the fluid model's virtual measurement at X (the paper takes
# them from the quasi-linear model [3]); the others come from the fluid model's physical parameters
# through Table 5, never typed twice (paper_notes.md, A13, A27).
type: approximate
name: Hydraulic mount D, approximate model (paper's reading, quasi-linear estimate)
source: Table 5 applied to params/mount_D_fluid.yaml; k_1, b_ie, m_ie from its quasi-linear estimate at X
fluid_model: mount_D_fluid.yaml
track_resistance: quasi_linear_estimate
