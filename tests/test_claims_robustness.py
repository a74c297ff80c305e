"""The claims-robustness study (paper_notes.md, A28): the sampling, the per-sample calibration to mount
D, the verdicts (the replication table's own), the robustness table's statistics on constructed cases,
the best reconstruction as a loadable mount file, and the small study end to end."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
import yaml
from conftest import REPO

from hydromount.params import load_mount
from hydromount.replication import build_replication
from hydromount.studies.fluid_calibration import calibrate, quasi_linear_estimate, target_from_quasi_linear
from hydromount.sweeps.claims import (
    CLAIM_STUDIES,
    claim_verdicts,
    rig_tables,
    start_at_piston_area,
    track_bore_interval_m,
)
from hydromount.sweeps.dag import read_sweep_dag
from hydromount.sweeps.evaluate import result_row
from hydromount.sweeps.robustness import (
    best_point,
    first_order_index,
    noise_level,
    plot_robustness,
    robustness_table,
    wilson_interval,
    write_best_mount,
)
from hydromount.sweeps.spec import load_sweep, point_table

FULL = REPO / "sweeps" / "claims_robustness.yaml"
EXAMPLE = REPO / "sweeps" / "claims_robustness_example.yaml"
PARAMS = REPO / "params"


def _variant(tmp_path, **changes):
    """The full sweep file with ``changes``, its paths made absolute (so it can live in tmp_path)."""
    data = yaml.safe_load(FULL.read_text())
    data["vehicle"] = str(PARAMS / "vehicle_half.yaml")
    data["mounts"] = {"fluid": str(PARAMS / "mount_D_fluid.yaml")}
    claims = data["outputs"]["claims"]
    claims["target"] = str(PARAMS / "mount_quasilinear_D.yaml")
    claims["paper_results"] = str(REPO / "data" / "paper_results.yaml")
    claims["approximate_models"] = {k: str(REPO / "sweeps" / v) for k, v in claims["approximate_models"].items()}
    for key, value in changes.items():
        if key.startswith("outputs.claims."):
            claims[key.split(".", 2)[2]] = value
        else:
            data[key] = value
    path = tmp_path / "robustness.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


# ---- sampling ------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["sobol", "lhs"])
def test_sampling_is_reproducible_seeded_and_inside_the_ranges(tmp_path, method):
    def points(seed):
        path = _variant(tmp_path, sampling={"method": method, "samples": 16, "seed": seed})
        return load_sweep(path)

    a, b, c = points(14), points(14), points(15)
    assert a.points == b.points and a.points != c.points
    values = np.array([p.values for p in a.points])
    for k, axis in enumerate(a.axes):
        assert values[:, k].min() >= axis.low and values[:, k].max() <= axis.high, axis.name


def test_latin_hypercube_puts_one_sample_in_each_stratum_of_every_unknown(tmp_path):
    sweep = load_sweep(_variant(tmp_path, sampling={"method": "lhs", "samples": 10, "seed": 2}))
    values = np.array([p.values for p in sweep.points])
    for k, axis in enumerate(sweep.axes):
        u = (
            (np.log(values[:, k]) - math.log(axis.low)) / (math.log(axis.high) - math.log(axis.low))
            if axis.log
            else (values[:, k] - axis.low) / (axis.high - axis.low)
        )
        assert sorted(np.floor(u * 10).astype(int)) == list(range(10)), axis.name


def test_sobol_sample_of_a_power_of_two_is_balanced(tmp_path):
    # a scrambled Sobol sequence of 2^m points has exactly half its points in each half of every axis
    sweep = load_sweep(_variant(tmp_path, sampling={"method": "sobol", "samples": 32, "seed": 14}))
    for k, axis in enumerate(sweep.axes):
        column = np.array([p.values[k] for p in sweep.points])
        middle = math.sqrt(axis.low * axis.high) if axis.log else (axis.low + axis.high) / 2
        assert np.sum(column < middle) == 16, axis.name


def test_the_dag_view_of_the_claims_sweeps_agrees_and_lists_their_files():
    for path in (FULL, EXAMPLE):
        dag, full = read_sweep_dag(path), load_sweep(path)
        assert (dag.name, dag.chunk_count) == (full.name, full.chunk_count)
        inputs = dag.input_files()
        for name in ("mount_quasilinear_D.yaml", "mount_D_approximate_flow_law.yaml", "mount_D_fluid.yaml"):
            assert any(f.endswith(name) for f in inputs), name
        assert any(f.endswith("paper_results.yaml") for f in inputs)


# ---- physical checks and calibration ---------------------------------------------------------------


def test_mount_Ds_track_is_a_feasible_bore():
    # A24: mount D's cavitating set is a 6 mm track 0.124 m long with a loss coefficient of 1.8
    spec = load_mount(PARAMS / "mount_D_fluid.yaml")
    low, high = track_bore_interval_m(spec.track_inertance, spec.track_turbulent_resistance)
    assert low <= 6e-3 <= high
    # a 2 m track of the same bore has 16x the inertance: no bore of 4-10 mm gives it with K 1-3
    assert math.isnan(track_bore_interval_m(16 * spec.track_inertance, spec.track_turbulent_resistance)[0])


def test_the_start_at_another_piston_area_keeps_the_effective_values():
    base = load_mount(PARAMS / "mount_D_fluid.yaml")
    moved = start_at_piston_area(base.model_copy(update={"piston_area": 45e-4}), base)
    for area, spec in ((base.piston_area, base), (45e-4, moved)):
        assert spec.piston_area == pytest.approx(area)
    assert moved.piston_area**2 / moved.top_compliance == pytest.approx(base.piston_area**2 / base.top_compliance)
    assert moved.piston_area**2 * moved.track_inertance == pytest.approx(base.piston_area**2 * base.track_inertance)
    assert moved.piston_area**3 * moved.track_turbulent_resistance == pytest.approx(
        base.piston_area**3 * base.track_turbulent_resistance
    )


@pytest.mark.slow
def test_a_calibrated_sample_reproduces_mount_D_within_5_percent_on_the_fig8_grid():
    """A sample far from the file's set (A_r 45 cm^2, a softer vacuum stage, more gas) is calibrated;
    its quasi-linear estimate on another frequency set (Fig. 8's 1-50 Hz by 1 Hz, the replication's)
    is within 5 % of mount D in all five parameters."""
    base = load_mount(PARAMS / "mount_D_fluid.yaml")
    sample = base.model_copy(
        update={"piston_area": 45e-4, "vacuum_pressure": -45e3, "vacuum_compliance_ratio": 6.0, "free_gas_volume": 5e-8}
    )
    target = target_from_quasi_linear(load_mount(PARAMS / "mount_quasilinear_D.yaml"))
    result = calibrate(start_at_piston_area(sample, base), target, tolerance=0.05)
    assert result.converged and result.max_relative_error <= 0.05
    estimate = quasi_linear_estimate(result.spec, 2e-3, np.arange(1.0, 51.0))
    for name, value in target.items():
        assert estimate[name] == pytest.approx(value, rel=0.05), name


# ---- the table's statistics -------------------------------------------------------------------------


def test_wilson_interval_against_published_values():
    # 8 of 10: the Wilson 95 % interval is 0.490-0.943 (Newcombe, Stat. Med. 17, 1998, Table I style)
    low, high = wilson_interval(8, 10)
    assert (low, high) == pytest.approx((0.4902, 0.9433), abs=1e-4)
    # 0 of n: the upper end is z^2 / (n + z^2)
    z2 = 1.959963984540054**2
    assert wilson_interval(0, 16) == pytest.approx((0.0, z2 / (16 + z2)))
    assert wilson_interval(16, 16)[1] == pytest.approx(1.0)
    assert all(math.isnan(v) for v in wilson_interval(0, 0))


def test_first_order_index_finds_the_unknown_a_value_depends_on():
    rng = np.random.default_rng(1)
    x1, x2 = rng.random(400), rng.random(400)
    y = x1**2
    # within 20 bins of x1 little of y's variance is left; x2 scores about the noise level
    assert first_order_index(x1, y) > 0.98
    assert first_order_index(x2, y) < 3 * noise_level(400)
    # a value the same in every sample has no deciding unknown, even where its mean rounds (1.1 Hz)
    assert math.isnan(first_order_index(x1, np.full(400, 1.1)))


def _constructed_table(sweep) -> pd.DataFrame:
    """Ten points: 8 accepted (points 2 and 5 not), claim A holds in 6 of them, claim B's value is the
    piston area (so A_r decides it), and point 7 satisfies both (the best)."""
    points = point_table(sweep).drop(columns=["chunk"])
    rows = []
    for point in points.itertuples():
        pid = point.point_id
        accepted = pid not in (2, 5)

        def row(output, quantity, value, unit="1", pid=pid):
            rows.append({"point_id": pid, **result_row(output, quantity, unit, value)})

        row("calibration", "accepted", float(accepted))
        row("calibration", "max_relative_error", 0.01 * (pid + 1))
        row("calibrated_parameter", "k_r", 380e3 + pid, "N/m")
        if accepted:
            holds_a = pid in (0, 1, 3, 4, 6, 7)
            area = points.loc[points.point_id == pid, "mount.piston_area_cm2"].iloc[0]
            row("claim_value", "claim A", float(holds_a))
            row("claim_holds", "claim A", float(holds_a))
            row("claim_value", "claim B", area, "cm^2")
            row("claim_holds", "claim B", float(pid == 7))
    results = pd.DataFrame(rows)
    return points.merge(results, on="point_id")


def test_robustness_table_on_a_constructed_case(tmp_path):
    sweep = load_sweep(_variant(tmp_path, sampling={"method": "lhs", "samples": 10, "seed": 5}))
    table = _constructed_table(sweep)
    summary = robustness_table(sweep, table).set_index("claim")
    a, b = summary.loc["claim A"], summary.loc["claim B"]
    assert (a["samples_drawn"], a["samples_rejected"], a["samples"], a["holds"]) == (10, 2, 8, 6)
    assert a["fraction"] == pytest.approx(0.75)
    assert (a["ci_low"], a["ci_high"]) == pytest.approx(wilson_interval(6, 8))
    # 8 samples make 2 bins: a value linear in A_r keeps about 1/4 of its variance within them
    assert b["deciding_unknown"] == "mount.piston_area" and b["first_order_index"] > 0.5
    assert b["index_noise_level"] == pytest.approx(noise_level(8))
    assert best_point(table) == 7 and a["best_sample"] == 7 and bool(b["best_sample_holds"])
    assert b["best_sample_value"] == pytest.approx(table.loc[table.point_id == 7, "mount.piston_area_cm2"].iloc[0])
    plot_robustness(robustness_table(sweep, table), tmp_path / "robustness.png")
    assert (tmp_path / "robustness.png").stat().st_size > 0


def test_the_best_reconstruction_is_a_loadable_mount_file(tmp_path):
    sweep = load_sweep(_variant(tmp_path, sampling={"method": "lhs", "samples": 10, "seed": 5}))
    table = _constructed_table(sweep)
    out = tmp_path / "best.yaml"
    assert write_best_mount(sweep, table, out) == 7
    spec = load_mount(out)
    _, sampled = sweep.load(sweep.points[7])
    assert spec.type == "fluid" and spec.k_r == pytest.approx(380e3 + 7)
    assert spec.piston_area == pytest.approx(sampled.piston_area)
    assert spec.free_gas_volume == pytest.approx(sampled.free_gas_volume)


# ---- the small study end to end ----------------------------------------------------------------------


@pytest.mark.slow
def test_a_small_study_runs_end_to_end_with_the_replication_tables_verdicts(tmp_path):
    """One sample on a coarse Fig. 8 grid, through the sweep machinery (run_all), into the robustness
    table and a best mount that loads; its verdicts are those build_replication gives on the same
    tables, and its calibration rows reproduce mount D within the tolerance."""
    from hydromount.paper import paper_results
    from hydromount.sweeps.chunks import run_all

    path = _variant(
        tmp_path,
        sampling={"method": "sobol", "samples": 1, "seed": 14},
        chunk_size=1,
        # the rig claims only (Fig. 10 has its own test below)
        **{
            "outputs.claims.fig8": {"amplitudes_pp_mm": [0.3, 2.0, 3.0], "freq_min_hz": 2.0, "freq_step_hz": 4.0},
            "outputs.claims.fig10": None,
        },
    )
    sweep = load_sweep(path)
    table = run_all(sweep, log=lambda line: None)
    calibration = table[table.output == "calibration"].set_index("quantity")["value"]
    assert calibration["converged"] == 1 and calibration["max_relative_error"] <= 0.05
    summary = robustness_table(sweep, table)
    assert len(summary) > 10 and set(summary["samples"]) <= {0, 1}
    # the example's first Sobol point (seed 14) is accepted: a plausible mount within 5 % of mount D
    assert calibration["accepted"] == 1
    best = tmp_path / "best.yaml"
    assert write_best_mount(sweep, table, best) == 0
    fluid = load_mount(best)
    # the same verdicts as the replication table's on the best mount's own tables
    approximate = {
        label: load_mount(file).model_copy(update={"fluid": fluid})
        for label, file in sweep.spec.outputs.claims.approximate_models.items()
    }
    tables = rig_tables(fluid, approximate, sweep.spec.outputs.claims, "shooting")
    paper = paper_results()
    replication = build_replication({s: paper[s] for s in CLAIM_STUDIES}, tables)
    ours = {q: h for q, _, _, h in claim_verdicts(paper, tables)}
    assert ours == dict(zip(replication["quantity"], replication["within_tolerance"].astype(bool), strict=True))
    holds = table[table.output == "claim_holds"].set_index("quantity")["value"].astype(bool).to_dict()
    assert holds == ours


@pytest.mark.slow
def test_the_fig10_claims_of_a_sample_are_the_replication_tables_verdicts():
    """The optional Fig. 10 part: the vehicle with a fluid mount (decoupler fixed) and with mount D's
    quasi-linear model, under config fig9's force and record; every Fig. 10 row gets the verdict that
    build_replication gives on the same tables, and the quasi-linear model's steady state has no
    super-harmonics (a linear mount cannot make them)."""
    from hydromount.paper import paper_results
    from hydromount.params import load_vehicle
    from hydromount.sweeps.claims import vehicle_tables
    from hydromount.sweeps.spec import Fig10Settings

    fluid = load_mount(PARAMS / "mount_D_fluid.yaml")
    quasi_linear = load_mount(PARAMS / "mount_quasilinear_D.yaml")
    tables = vehicle_tables(load_vehicle(PARAMS / "vehicle_half.yaml"), fluid, quasi_linear, Fig10Settings())
    paper = paper_results()
    replication = build_replication({"fig10_acceleration_spectra": paper["fig10_acceleration_spectra"]}, tables)
    ours = {q: h for q, _, _, h in claim_verdicts(paper, tables) if q.startswith("Fig. 10")}
    assert len(ours) == len(paper["fig10_acceleration_spectra"]["claims"])
    assert ours == dict(zip(replication["quantity"], replication["within_tolerance"].astype(bool), strict=True))
    harmonics = tables["fig10_harmonics"]
    linear = harmonics[(harmonics.model == "quasi_linear") & (harmonics.order > 1) & (harmonics.dof != "mount")]
    assert linear["relative_to_fundamental"].max() < 1e-3
