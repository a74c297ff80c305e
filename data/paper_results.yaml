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
