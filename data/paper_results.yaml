# Every number He & Singh (2007) print that the pipeline replicates, as printed. Tests, the
# replication table and the report read them from here and nowhere else.
# Tolerances are half a unit of the last printed digit unless a row says otherwise.
table1_models:
  source: Table 1
  rows:
    - {model_type: Linear, mount: Rubber, figure: "1(b)", analysis_domain: "Time & Modal", modeling_effort: Minimal, dof_paper: "6 DOF", dof: 6, mount_kind: rubber}
    - {model_type: Quasi-Linear, mount: Hydraulic, figure: "1(c)", analysis_domain: "Time & Modal", modeling_effort: Minimal, dof_paper: "6+1 DOF", dof: 7, mount_kind: quasi_linear}
    - {model_type: "\"True\" Non-Linear (Fluid)", mount: Hydraulic, figure: "1(d)", analysis_domain: "Time & Freq. (FFT)", modeling_effort: High, dof_paper: "6+2 DOF", dof: 8, mount_kind: fluid}
    - {model_type: Non-Linear (Approximate method), mount: Hydraulic, figure: "1(e)", analysis_domain: "Time & Freq. (FFT)", modeling_effort: Moderate, dof_paper: "6+2 DOF", dof: 8, mount_kind: approximate}
table3_modes_rubber:
  source: Table 3
  tolerance: {fn_hz: 0.05, zeta_pct: 0.05}
  modes:
    - {index: 1, mode: Vehicle bounce,  fn_hz: 1.1,  zeta_pct: 2.6}
    - {index: 2, mode: Engine bounce,   fn_hz: 8.0,  zeta_pct: 1.1}
    - {index: 3, mode: Rear wheel hop,  fn_hz: 8.7,  zeta_pct: 3.0}
    - {index: 4, mode: Front wheel hop, fn_hz: 11.2, zeta_pct: 3.8}
    - {index: 5, mode: Vehicle pitch,   fn_hz: 15.3, zeta_pct: 1.0}
    - {index: 6, mode: Body bending,    fn_hz: 24.1, zeta_pct: 0.5}
table4_modes_quasilinear:
  source: Table 4
  tolerance: {fn_hz: 0.05, zeta_pct: 0.05}
  modes:
    - {index: 1, mode: Vehicle bounce,                 fn_hz: 1.1,  zeta_pct: 2.6}
    - {index: 2, mode: Coupled mode I (in phase),      fn_hz: 8.2,  zeta_pct: 20.3}
    - {index: 3, mode: Rear wheel hop,                 fn_hz: 8.7,  zeta_pct: 3.0}
    - {index: 4, mode: Front wheel hop,                fn_hz: 11.2, zeta_pct: 3.8}
    - {index: 5, mode: Vehicle pitch,                  fn_hz: 15.6, zeta_pct: 21.5}
    - {index: 6, mode: Coupled mode II (out of phase), fn_hz: 16.6, zeta_pct: 4.8}
    - {index: 7, mode: Body bending,                   fn_hz: 24.1, zeta_pct: 0.9}
text_modal_claims:
  source: text below Table 4
  # "zeta increases 4 and 20 times for the two new engine bounce modes" (vs rubber engine bounce).
  # Printed to one significant figure, so the tolerance is half a unit of that figure.
  ratios:
    - {quantity: zeta ratio coupled mode II / engine bounce, numerator: Coupled mode II (out of phase), denominator: Engine bounce, paper: 4, tolerance: 0.5}
    - {quantity: zeta ratio coupled mode I / engine bounce, numerator: Coupled mode I (in phase), denominator: Engine bounce, paper: 20, tolerance: 5}
# Claims the text makes about figures. `kind` says how the replicated value is read off the
# study's tidy table (src/hydromount/studies/claims.py). A claim with `paper` and `tolerance` is a
# printed number; a claim with `threshold` is a qualitative statement ("controls", "affected")
# that we hold to the stated minimum (the threshold is ours, not the paper's).
# "around N Hz": the text calls the same pitch resonance "around 16 Hz" (Fig. 4) and "around
# 15 Hz" (Fig. 9), so "around" carries at least 1 Hz of slack: tolerance 1 Hz.
fig4_accelerance:
  source: Fig. 4 and the text about it
  claims:
    - quantity: "Fig. 4(a) engine bounce resonance (rubber): peak frequency"
      text: "the hydraulic mount sufficiently controls the engine bounce resonance around 8 Hz in Fig. 4(a)"
      kind: peak_frequency
      select: {response: engine, excitation: engine, mount: rubber}
      band_hz: [5.0, 12.0]
      paper: 8
      tolerance: 1.0
      unit: Hz
    - quantity: "Fig. 4(a) engine bounce resonance: reduction by the quasi-linear hydraulic mount"
      text: "sufficiently controls the engine bounce resonance"
      kind: peak_reduction
      select: {response: engine, excitation: engine}
      reference_mount: rubber
      mount: quasi_linear
      band_hz: [5.0, 12.0]
      threshold: 10
      unit: dB
    - quantity: "Fig. 4(b) vehicle pitch resonance (rubber): peak frequency"
      text: "as well as the vehicle pitch resonance around 16 Hz in Fig. 4(b)"
      kind: peak_frequency
      select: {response: front_body, excitation: front_wheel, mount: rubber}
      band_hz: [13.0, 18.0]
      paper: 16
      tolerance: 1.0
      unit: Hz
    - quantity: "Fig. 4(b) vehicle pitch resonance: reduction by the quasi-linear hydraulic mount"
      text: "as well as the vehicle pitch resonance around 16 Hz in Fig. 4(b)"
      kind: peak_reduction
      select: {response: front_body, excitation: front_wheel}
      reference_mount: rubber
      mount: quasi_linear
      band_hz: [13.0, 18.0]
      threshold: 6
      unit: dB
    # "Minor discrepancies exist between the quasi-linear model predictions and the direct
    # inversion method": held to 3 dB on average and 6 dB at most over 1-50 Hz (our thresholds).
    - quantity: "Fig. 4(a) quasi-linear vs direct inversion: mean level difference"
      text: "minor discrepancies exist between the quasi-linear model predictions and the direct inversion method"
      kind: level_difference_mean
      select: {response: engine, excitation: engine}
      reference_mount: quasi_linear
      mount: direct_inversion
      band_hz: [1.0, 50.0]
      threshold: 3
      direction: at_most
      unit: dB
    - quantity: "Fig. 4(a) quasi-linear vs direct inversion: largest level difference"
      text: "minor discrepancies exist between the quasi-linear model predictions and the direct inversion method"
      kind: level_difference_max
      select: {response: engine, excitation: engine}
      reference_mount: quasi_linear
      mount: direct_inversion
      band_hz: [1.0, 50.0]
      threshold: 6
      direction: at_most
      unit: dB
    - quantity: "Fig. 4(b) quasi-linear vs direct inversion: mean level difference"
      text: "minor discrepancies exist between the quasi-linear model predictions and the direct inversion method"
      kind: level_difference_mean
      select: {response: front_body, excitation: front_wheel}
      reference_mount: quasi_linear
      mount: direct_inversion
      band_hz: [1.0, 50.0]
      threshold: 3
      direction: at_most
      unit: dB
    - quantity: "Fig. 4(b) quasi-linear vs direct inversion: largest level difference"
      text: "minor discrepancies exist between the quasi-linear model predictions and the direct inversion method"
      kind: level_difference_max
      select: {response: front_body, excitation: front_wheel}
      reference_mount: quasi_linear
      mount: direct_inversion
      band_hz: [1.0, 50.0]
      threshold: 6
      direction: at_most
      unit: dB
fig9_displacement_spectra:
  source: Fig. 9 and the text about it
  claims:
    - quantity: "Fig. 9 engine bounce resonance (rubber), engine spectrum: peak frequency"
      text: "the engine bounce resonance at 8.4 Hz (with rubber mount)"
      kind: peak_frequency
      select: {dof: engine, mount: rubber}
      band_hz: [6.0, 9.7]
      paper: 8.4
      tolerance: 0.05
      unit: Hz
    - quantity: "Fig. 9 engine bounce resonance: reduction by the quasi-linear hydraulic mount"
      text: "is reduced up to 40 dB by using the hydraulic mount"
      kind: peak_reduction
      select: {dof: engine}
      reference_mount: rubber
      mount: quasi_linear
      band_hz: [6.0, 9.7]
      paper: 40
      tolerance: 5
      unit: dB
    - quantity: "Fig. 9 vehicle pitch resonance (rubber), front body spectrum: peak frequency"
      text: "the vehicle pitch resonance around 15 Hz"
      kind: peak_frequency
      select: {dof: front_body, mount: rubber}
      band_hz: [13.0, 17.0]
      paper: 15
      tolerance: 1.0
      unit: Hz
    - quantity: "Fig. 9 vehicle pitch resonance: change of the front body level by the hydraulic mount"
      text: "is also affected due to a coupling between hydraulic mount and other vehicle components"
      kind: peak_change
      select: {dof: front_body}
      reference_mount: rubber
      mount: quasi_linear
      band_hz: [13.0, 17.0]
      threshold: 3
      unit: dB
