# Hydraulic mount D, approximate clearance model (Eqs. 7-12) with the fluid model's flow-dependent
# inertia-track resistance instead of one constant per amplitude: isolates what the clearance
# representation of the decoupler itself costs (paper_notes.md, A13, A16).
type: approximate
name: Hydraulic mount D, approximate model with the fluid R_i(q) law (not the paper's reading)
source: Table 5 applied to params/mount_D_fluid.yaml
fluid_model: mount_D_fluid.yaml
track_resistance: flow_dependent
