# Hydraulic mount D, approximate clearance model (Eqs. 7-12, Fig. 6): its effective parameters
# are computed from the fluid model's physical ones through Table 5, never typed twice.
type: approximate
name: Hydraulic mount D, approximate model
source: Table 5 applied to params/mount_D_fluid.yaml
fluid_model: mount_D_fluid.yaml
