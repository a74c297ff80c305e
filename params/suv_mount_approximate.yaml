# The example SUV's hydraulic mount (paper_notes.md, A25), approximate clearance model (Eqs. 7-12,
# Fig. 6): its effective parameters come from the fluid model's physical ones through Table 5.
type: approximate
name: SUV hydraulic mount, approximate model
source: Table 5 applied to params/suv_mount_fluid.yaml
fluid_model: suv_mount_fluid.yaml
