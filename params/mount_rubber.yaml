# Rubber mount of Fig. 1(b): Voigt element k_r || b_r between engine and front body.
type: rubber
name: Rubber mount (baseline)
source: Table 2 (k_r); b_r inferred from Table 3, see paper_notes.md (A2)
k_r: 300 N/mm
# Table 2 prints no b_r. Every b_r in [146, 160] N-s/m reproduces Table 3's damping ratios to the
# printed precision; 150 N-s/m is the round value in that interval (paper_notes.md, A2).
b_r: 150 N-s/m
