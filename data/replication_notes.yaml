# Our explanations of replication rows that differ from the paper (not the paper's words).
# Keyed by the row's `quantity`; appended to the row's note in results/replication.csv.
# The reasoning and the numbers behind each are in paper_notes.md.
"Fig. 9 engine bounce resonance (rubber), engine spectrum: peak frequency": >-
  not replicated: the transient's engine bounce peak sits at the modal 7.96 Hz (Table 3: 8.0) for every
  record of 5-40 s and every window (tested); 8.4 Hz is the engine bounce of a rubber mount of 344 N/mm (mount D's k_1),
  a possible mix-up in the paper's simulation (paper_notes.md, A10)
"Fig. 9 engine bounce resonance: reduction by the quasi-linear hydraulic mount": >-
  not replicated to 5 dB: the reduction at the transient's engine bounce peak depends on the window the
  paper does not state: 28 dB with the end taper used here (29 dB rectangular), 78 dB with a Hann window;
  40 dB lies between (paper_notes.md, A9)
"Fig. 4(b) vehicle pitch resonance (rubber): peak frequency": >-
  the rubber-mount pitch peak is at the modal 15.26 Hz (Table 3: 15.3); it is within tolerance only
  because "around" is held to 1 Hz (the text calls the same resonance "around 15 Hz" for Fig. 9)
"Fig. 4(a) quasi-linear vs direct inversion: largest level difference": >-
  not replicated: the two methods differ by up to 14 dB near the out-of-phase coupled mode (16.7 Hz), where
  the inertia of m_ie, which direct inversion leaves out (F_T ~= F), matters most; minor elsewhere
  (paper_notes.md, A8)
"Fig. 4(b) quasi-linear vs direct inversion: largest level difference": >-
  not replicated: up to 12 dB near the out-of-phase coupled mode (16.5 Hz); see the Fig. 4(a) row
  (paper_notes.md, A8)
"Fig. 8 approximate vs fluid model: largest relative |K*| difference on the grid": >-
  not replicated: the models agree at 0.3 mm p-p (every point within 10 % and 5 deg) and below the
  inertia-track resonance, but near and above it (13-30 Hz) at 1-3 mm p-p the approximate model is up to
  106 % stiffer: there the fluid model's top chamber reaches its vacuum stage (C_1(p_1)), which the
  approximate model's constant k_1 does not have; without the vacuum stage they agree within 6 % near the
  resonance (paper_notes.md, A16)
"Fig. 8 approximate vs fluid model: largest loss-angle difference on the grid": >-
  not replicated: up to 57 deg near the inertia-track resonance at 0.5-3 mm p-p, for the reason of the
  |K*| row (the vacuum stage of C_1(p_1) in the fluid model only) (paper_notes.md, A16)
