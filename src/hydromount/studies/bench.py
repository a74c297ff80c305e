"""`hydromount bench`: the fast steady-state paths against the reference, timed in one run.

Three measurements, each a ratio between methods measured in the same process (or the same session)
on the same machine, so that a shared, noisy machine changes both sides alike:

1. the Fig. 8 grid (fluid and approximate model, the config's amplitudes and frequencies), swept with
   the reference (scipy Radau, waiting for periodicity) and with each fast path (shooting, harmonic
   balance with the DLFT contact): seconds per point, the ratio to the reference, and the largest
   deviation from it in |K*| and loss angle (over every point, and over the points where the
   reference settled on a periodic state); and the same grid for the fluid model with its
   decoupler fixed, the smooth model, where the balance needs no contact;
2. the cost of the fastest path for 50, 200 and 800 points (it should grow linearly);
3. the whole pipeline, `snakemake --forceall`, in a copy of the repository with the fast and with the
   reference solvers (config ``solvers``).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd

from hydromount.analysis.approximate_estimate import rig_model
from hydromount.params import load_mount
from hydromount.studies.nonlinear_mounts import stiffness_sweep
from hydromount.studies.responses import frequency_grid

REPO = Path(__file__).resolve().parents[3]


def _sweep(spec, freq_hz, amplitudes_pp_m, solver: str, label: str = "") -> tuple[pd.DataFrame, float]:
    start = time.perf_counter()
    table = stiffness_sweep(spec, freq_hz, amplitudes_pp_m, label or spec.type, solver)
    return table, time.perf_counter() - start


def fig8_benchmark_cases(config: dict, amplitudes_pp_mm=None, freq_step_hz=None):
    """The Fig. 8 grid of the pipeline config: (mount files by kind, the cases of :func:`grid_benchmark`,
    frequencies [Hz], amplitudes [m p-p]); ``amplitudes_pp_mm`` and ``freq_step_hz`` replace the
    config's. The cases: the fluid model, the approximate model and the fluid model with its decoupler
    fixed, each by shooting, harmonic balance and the reference. A KeyError, TypeError or ValueError
    for a config without them."""
    grid = config["fig8"]
    mounts = {kind: Path(config["mounts"][kind]) for kind in ("fluid", "approximate")}
    fluid = load_mount(mounts["fluid"])
    solvers = ("shooting", "harmonic_balance", "reference")
    cases = {
        "fluid": (fluid, solvers),
        "approximate": (load_mount(mounts["approximate"]), solvers),
        "fluid_fixed": (fluid.model_copy(update={"decoupler": "fixed"}), solvers),
    }
    amplitudes = [a * 1e-3 for a in (amplitudes_pp_mm or grid["amplitudes_pp_mm"])]
    freq_hz = frequency_grid(grid["freq_min_hz"], grid["freq_max_hz"], freq_step_hz or grid["freq_step_hz"])
    return mounts, cases, freq_hz, amplitudes


def grid_benchmark(
    cases: dict[str, tuple], freq_hz, amplitudes_pp_m, say: Callable[[str], None] = print, repeats: int = 3
) -> pd.DataFrame:
    """Seconds per point and deviation from the reference for each model and solver (one row each,
    ``amplitude_pp_mm`` NaN), and with more than one amplitude the same for each amplitude's column
    (a row each, ``amplitude_pp_mm`` set; from the same runs: each amplitude is its own sweep and
    clock). ``cases`` maps a label to (mount spec, solvers), the solvers including "reference". A fast solver
    that fails somewhere on the grid (a RuntimeError: the harmonic balance of the cavitating mount D
    does not converge at 1 Hz, 0.3 mm p-p) gets a row with its ``failure`` and no timing; the other
    solvers go on. A failing reference ends the benchmark (there is nothing to compare with).

    Each fast solver sweeps each amplitude's column ``repeats`` times, once just before the
    reference's sweep of that column and the rest just after it, and its time (per column, and the
    whole grid's: the sum of the columns' medians) is the median over them (``seconds_min`` and
    ``seconds_max`` give the spread of the whole grid's sums of one repeat each); the reference,
    minutes to hours long, runs once. Why: a fast sweep takes seconds, a snapshot of a shared
    machine's load, while the reference's run averages that load over its whole length; the same
    code's fast sweep took 3.2 to 5.3 s in runs minutes apart, and one 3 Hz period of the fluid model
    0.48 to 0.75 ms in runs a minute apart (same process layout). Interleaved column by column, the
    fast path's snapshots are spread over the reference's run instead of bunched at its two ends.
    Every repeat must give the same table to the last bit (``repeats_identical``): the paths are
    deterministic, so a difference would be a bug, reported and not hidden.

    What is timed is the steady-state solve of each point, the same for every solver: the models are
    built before any clock starts. The paper's reading of the approximate model takes its constants at
    each amplitude from a quasi-linear estimate of the fluid model (15 fluid-model points by shooting,
    cached per amplitude in the process); made inside the first solver's sweep, it was charged to
    that solver alone, at every amplitude after the first (the compile warm-up made the first)."""
    if repeats < 1:
        raise ValueError(f"repeats must be at least 1, not {repeats}")
    rows, by_amplitude = [], []
    for label, (spec, solvers) in cases.items():
        for amplitude in amplitudes_pp_m:  # the approximate model's estimates (cached), outside the clocks
            rig_model(spec, amplitude)
        if "shooting" in solvers:  # compile (or load the compiled cache) before any clock starts
            stiffness_sweep(spec, freq_hz[:2], amplitudes_pp_m[:1], label, "shooting")
        fast = [solver for solver in solvers if solver != "reference"]
        runs_of = {solver: (1 if solver == "reference" else repeats) for solver in solvers}
        columns = {solver: [] for solver in solvers}
        seconds = {solver: np.full((runs_of[solver], len(amplitudes_pp_m)), np.nan) for solver in solvers}
        failures, identical = {}, dict.fromkeys(solvers, True)
        for k, amplitude in enumerate(amplitudes_pp_m):
            order = [*((solver, 0) for solver in fast), ("reference", 0)]
            order += [(solver, run) for run in range(1, repeats) for solver in fast]
            for solver, run in order:
                if solver in failures:
                    continue
                try:  # each amplitude its own sweep in frequency, as in one: the columns' cost
                    table, spent = _sweep(spec, freq_hz, [amplitude], solver, label)
                except RuntimeError as exc:  # a fast path that fails somewhere is a result, not a crash
                    if solver == "reference":
                        raise
                    failures[solver] = str(exc)
                    say(f"  {label:12s} {solver:16s} failed: {exc}")
                    continue
                found = table.set_index(["amplitude_pp_mm", "freq_hz"])
                if run == 0:
                    columns[solver].append(found)
                else:
                    identical[solver] = identical[solver] and found.equals(columns[solver][k])
                seconds[solver][run, k] = spent
            timed = ", ".join(
                f"{solver} {np.median(seconds[solver][:, k]):.3g} s" for solver in solvers if solver not in failures
            )
            say(f"  {label:12s} {amplitude * 1e3:g} mm p-p, {len(freq_hz)} points: {timed}")
        tables = {solver: pd.concat(columns[solver]) for solver in solvers if solver not in failures}
        reference = tables["reference"]
        for solver in solvers:
            if solver in failures:
                rows.append({"model": label, "solver": solver, "points": 0, "failure": failures[solver]})
                continue
            runs = seconds[solver]  # (repeats, amplitudes) [s]
            reference_runs = seconds["reference"][0]
            spread = {"repeats": len(runs), "repeats_identical": identical[solver]}
            totals = runs.sum(axis=1)  # the whole grid's time in each repeat (for the spread)
            row = _comparison(label, solver, tables[solver], reference, float(np.median(runs, axis=0).sum()),
                              float(reference_runs.sum()))  # fmt: skip
            rows.append({**row, **spread, "seconds_min": float(totals.min()), "seconds_max": float(totals.max())})
            if len(amplitudes_pp_m) > 1:
                for k, amplitude in enumerate(amplitudes_pp_m):
                    row = _comparison(label, solver, columns[solver][k], columns["reference"][k],
                                      float(np.median(runs[:, k])), float(reference_runs[k]))  # fmt: skip
                    by_amplitude.append(
                        {
                            **row,
                            **spread,
                            "seconds_min": float(runs[:, k].min()),
                            "seconds_max": float(runs[:, k].max()),
                            "amplitude_pp_mm": amplitude * 1e3,
                        }
                    )
    table = pd.DataFrame(rows)
    table["amplitude_pp_mm"] = np.nan
    return pd.concat([table, pd.DataFrame(by_amplitude)], ignore_index=True)


def _comparison(label: str, solver: str, found: pd.DataFrame, reference: pd.DataFrame, seconds: float,
                reference_seconds: float) -> dict:  # fmt: skip
    """One row of :func:`grid_benchmark`: ``found`` against ``reference`` (indexed alike)."""
    reference = reference.loc[found.index]
    # Where the reference never repeated within its 150 periods it reports the average of 40 more:
    # near a period doubling (mount D at 2 mm p-p, 31-36 Hz) that is a transient still growing
    # into the doubled orbit (tests/test_period_doubling.py), no steady state to be held to.
    settled = reference["periodic"].astype(bool)
    # a balance also finds unstable orbits (marked so by the integrator's multipliers, A20)
    verdict = found["stable"].astype("boolean")
    unstable, undecided = verdict.eq(False).fillna(False), verdict.isna()
    stable = found[verdict.eq(True).fillna(False)]
    magnitude = (found["magnitude_N_per_m"] / reference["magnitude_N_per_m"] - 1).abs()
    angle = (found["loss_angle_deg"] - reference["loss_angle_deg"]).abs()
    return {
        "model": label,
        "solver": solver,
        "points": len(found),
        "seconds": seconds,
        "s_per_point": seconds / len(found),
        "ratio_to_reference": reference_seconds / seconds,
        "max_rel_magnitude_difference": float(magnitude.max()),
        "max_loss_angle_difference_deg": float(angle.max()),
        "max_rel_magnitude_difference_settled": float(magnitude[settled].max()),
        "max_loss_angle_difference_deg_settled": float(angle[settled].max()),
        "unsettled_reference_points": int((~settled).sum()),
        "unstable_points": int(unstable.sum()),
        "undecided_points": int(undecided.sum()),  # the reference's, shooting's waiting ones
        "max_rel_magnitude_difference_stable": float(
            (stable["magnitude_N_per_m"] / reference.loc[stable.index, "magnitude_N_per_m"] - 1).abs().max()
        ),
        "failure": "",
    }


def scaling_benchmark(mount_file: Path, counts=(50, 200, 800), amplitude_pp_m: float = 2e-3, solver: str = "shooting"):
    """Seconds per point of ``solver`` for grids of ``counts`` frequencies over 1-50 Hz."""
    spec = load_mount(mount_file)
    stiffness_sweep(spec, np.array([5.0, 6.0]), [amplitude_pp_m], "warm-up", solver)
    rows = []
    for count in counts:
        freq_hz = np.linspace(1.0, 50.0, count)
        _, seconds = _sweep(spec, freq_hz, [amplitude_pp_m], solver)
        rows.append({"points": count, "seconds": seconds, "s_per_point": seconds / count})
    return pd.DataFrame(rows)


def pipeline_benchmark(cores: int = 2, say: Callable[[str], None] = print) -> pd.DataFrame:
    """Wall time of `snakemake --forceall` with the fast and with the reference solvers, each in a
    fresh copy of the repository (no results, no cache)."""
    rows = []
    for label, solvers in (("fast", {"rig": "shooting", "vehicle": "compiled"}), ("reference", None)):
        solvers = solvers or {"rig": "reference", "vehicle": "reference"}
        with tempfile.TemporaryDirectory(prefix="hydromount-bench-") as tmp:
            work = Path(tmp) / "repo"
            shutil.copytree(
                REPO,
                work,
                ignore=shutil.ignore_patterns(
                    ".venv", ".git", ".snakemake", "logs", "benchmarks", "results", "figures", ".*_cache", ".hypothesis"
                ),
            )
            override = work / "bench_solvers.yaml"
            override.write_text(f"solvers: {{rig: {solvers['rig']}, vehicle: {solvers['vehicle']}}}\n")
            command = [sys.executable, "-m", "snakemake", "--forceall", "--cores", str(cores), "--quiet"]
            command += ["--configfile", "config/config.yaml", str(override)]
            start = time.perf_counter()
            done = subprocess.run(command, cwd=work, capture_output=True, text=True)
            seconds = time.perf_counter() - start
            if done.returncode != 0:
                raise RuntimeError(f"snakemake with the {label} solvers failed:\n{done.stderr[-2000:]}")
        rows.append({"solvers": label, "rig": solvers["rig"], "vehicle": solvers["vehicle"], "seconds": seconds})
        say(f"  pipeline, {label} solvers: {seconds:.1f} s")
    table = pd.DataFrame(rows)
    table["ratio_to_reference"] = table.loc[table["solvers"] == "reference", "seconds"].iloc[0] / table["seconds"]
    return table
