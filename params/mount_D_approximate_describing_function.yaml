# Hydraulic mount D, approximate clearance model (Eqs. 7-12, Fig. 6), this replication's first
# reading, not the paper's: all effective parameters from the fluid model's physical ones through
# Table 5, b_ie the describing function of R_i(q) at the flow of the track's resonance at the nominal
# amplitude X, the top chamber's vacuum stage kept (paper_notes.md, A13, A16).
type: approximate
name: Hydraulic mount D, approximate model (describing-function b_ie)
source: Table 5 applied to params/mount_D_fluid.yaml
fluid_model: mount_D_fluid.yaml
track_resistance: describing_function
