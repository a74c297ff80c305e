"""Sweep figures: maps of |K*| and loss angle over the swept parameters, and the design trade-off
between engine-bounce damping and high-frequency stiffness. Gathered table in, figure out."""

from __future__ import annotations

import pandas as pd

from hydromount.plots import apply_style, plt
from hydromount.sweeps.evaluate import engine_bounce
from hydromount.sweeps.spec import Sweep


def _stiffness(table: pd.DataFrame, quantity: str) -> pd.DataFrame:
    rows = table[(table["output"] == "dynamic_stiffness") & (table["quantity"] == quantity)]
    if rows.empty:
        raise ValueError("the sweep table has no dynamic_stiffness rows (the sweep file asks for none)")
    return rows


def _map_panel(ax, fig, points: pd.DataFrame, x, y, value: str, label: str, cmap: str):
    """A map of ``value`` over one or two parameters (:class:`Axis`): a mesh for a full grid, else
    coloured dots; a log-spaced parameter on a log axis."""
    if y is None:
        ordered = points.sort_values(x.column)
        ax.plot(ordered[x.column], ordered[value], "o-", color="#1f5fa8", ms=3)
        ax.set_ylabel(label)
    else:
        grid = points.pivot_table(index=y.column, columns=x.column, values=value, aggfunc="first")
        if grid.notna().all().all() and grid.size == len(points):
            mesh = ax.pcolormesh(grid.columns, grid.index, grid.to_numpy(), shading="nearest", cmap=cmap)
        else:
            mesh = ax.scatter(points[x.column], points[y.column], c=points[value], cmap=cmap, s=18)
        fig.colorbar(mesh, ax=ax, label=label)
        ax.set_ylabel(y.label)
        if y.log:
            ax.set_yscale("log")
    ax.set_xlabel(x.label)
    if x.log:
        ax.set_xscale("log")


def stiffness_map_figure(table: pd.DataFrame, sweep: Sweep, mount: str | None = None) -> plt.Figure:
    """For each amplitude (rows): |K*| at the highest frequency (the isolation range) and the
    largest loss angle over frequency (the damping the mount offers), over the first two swept
    parameters of one mount (the first by default)."""
    apply_style()
    mount = mount or next(iter(sweep.spec.mounts))
    table = table[table["mount"] == mount]
    x = sweep.axes[0]
    y = sweep.axes[1] if len(sweep.axes) > 1 else None
    magnitude = _stiffness(table, "magnitude")
    loss = _stiffness(table, "loss_angle")
    amplitudes = sorted(magnitude["amplitude_pp_mm"].unique())
    f_high = magnitude["freq_hz"].max()
    fig, axes = plt.subplots(len(amplitudes), 2, figsize=(9.0, 3.0 * len(amplitudes) + 0.6), squeeze=False)
    keys = ["point_id", x.column] + ([y.column] if y else [])
    for row, amplitude in enumerate(amplitudes):
        at = magnitude[(magnitude["amplitude_pp_mm"] == amplitude) & (magnitude["freq_hz"] == f_high)]
        high = at[keys].assign(k_n_per_mm=at["value"].to_numpy() / 1e3)
        peak = loss[loss["amplitude_pp_mm"] == amplitude].groupby(keys, as_index=False)["value"].max()
        _map_panel(axes[row, 0], fig, high, x, y, "k_n_per_mm", f"|K*| at {f_high:g} Hz [N/mm]", "viridis")
        _map_panel(axes[row, 1], fig, peak, x, y, "value", "largest loss angle [deg]", "magma")
        for ax in axes[row]:
            ax.set_title(f"{amplitude:g} mm p-p", fontsize=9)
    fig.suptitle(f"{sweep.name}: rig dynamic stiffness of mount '{mount}' over the swept parameters")
    fig.tight_layout()
    return fig


def tradeoff_table(table: pd.DataFrame, sweep: Sweep) -> pd.DataFrame:
    """Per point: engine-bounce damping ratio [%] and |K*| [N/m] at the smallest amplitude and the
    highest frequency of the sweep, with the point's parameters, and whether no other point of the
    same mount has both more damping and less stiffness (``pareto``)."""
    magnitude = _stiffness(table, "magnitude")
    a_min, f_high = magnitude["amplitude_pp_mm"].min(), magnitude["freq_hz"].max()
    stiff = magnitude[(magnitude["amplitude_pp_mm"] == a_min) & (magnitude["freq_hz"] == f_high)]
    stiff = stiff[["point_id", "value"]].rename(columns={"value": "high_freq_stiffness_N_per_m"})
    bounce = engine_bounce(table)
    params = table.drop_duplicates("point_id")[["point_id", "mount", *[a.column for a in sweep.axes]]]
    out = params.merge(bounce, on="point_id").merge(stiff, on="point_id")
    out["stiffness_amplitude_pp_mm"], out["stiffness_freq_hz"] = a_min, f_high
    force = table[(table["output"] == "transmitted_force") & (table["quantity"] == "fundamental")]
    if not force.empty:
        force = force[["point_id", "value"]].rename(columns={"value": "transmitted_force_fundamental_N"})
        out = out.merge(force, on="point_id")
    pareto = []
    for row in out.itertuples():
        same = out[out["mount"] == row.mount]
        damping, stiffness = same["damping_ratio_pct"], same["high_freq_stiffness_N_per_m"]
        # Values within TIE_TOLERANCE of each other are equal: the steady states are accurate to
        # ~1e-7, and at gaps the plate never closes the stiffness differs from point to point only
        # by the solver's noise (3e-9), which must not decide who is on the front.
        more_damping = damping > row.damping_ratio_pct * (1 + TIE_TOLERANCE)
        less_stiff = stiffness < row.high_freq_stiffness_N_per_m * (1 - TIE_TOLERANCE)
        as_damped = damping >= row.damping_ratio_pct * (1 - TIE_TOLERANCE)
        as_soft = stiffness <= row.high_freq_stiffness_N_per_m * (1 + TIE_TOLERANCE)
        pareto.append(not (as_damped & as_soft & (more_damping | less_stiff)).any())
    out["pareto"] = pareto
    return out


TIE_TOLERANCE = 1e-6
"""Relative difference below which two points' damping or stiffness count as equal on the front."""


def _tradeoff_panel(ax, data: pd.DataFrame, y: str, scale: float, colour, pareto: bool):
    markers = ["o", "s", "^", "D", "v"]
    dots = None
    for k, (mount, rows) in enumerate(data.groupby("mount", sort=False)):
        dots = ax.scatter(
            rows["damping_ratio_pct"],
            rows[y] / scale,
            c=rows[colour.column],
            cmap="viridis",
            marker=markers[k % len(markers)],
            s=28,
            label=mount,
        )
        if pareto:
            front = rows[rows["pareto"]].sort_values("damping_ratio_pct")
            ax.plot(front["damping_ratio_pct"], front[y] / scale, "-", color="0.4", lw=0.8)
    ax.set_xlabel("engine-bounce damping ratio [%]")
    return dots


def tradeoff_figure(table: pd.DataFrame, sweep: Sweep) -> plt.Figure:
    """Engine-bounce damping against high-frequency stiffness (and, when the sweep computes it,
    against the transmitted force's fundamental at the engine frequency), one dot per point,
    coloured by the first swept parameter; the stiffness panel joins the Pareto front (more damping
    for no more stiffness)."""
    apply_style()
    data = tradeoff_table(table, sweep)
    colour = sweep.axes[0]
    with_force = "transmitted_force_fundamental_N" in data.columns
    fig, axes = plt.subplots(1, 2 if with_force else 1, figsize=(10.0 if with_force else 6.0, 4.2), squeeze=False)
    a, f = data["stiffness_amplitude_pp_mm"].iloc[0], data["stiffness_freq_hz"].iloc[0]
    dots = _tradeoff_panel(axes[0, 0], data, "high_freq_stiffness_N_per_m", 1e3, colour, pareto=True)
    axes[0, 0].set_ylabel(f"|K*| at {f:g} Hz, {a:g} mm p-p [N/mm]")
    axes[0, 0].set_title("damping vs high-frequency stiffness (line: Pareto front)", fontsize=9)
    if with_force:
        force = sweep.spec.outputs.transmitted_force
        _tradeoff_panel(axes[0, 1], data, "transmitted_force_fundamental_N", 1.0, colour, pareto=False)
        axes[0, 1].set_ylabel(f"F_T at {force.freq_hz:g} Hz under {force.force_amplitude_n:g} N [N]")
        axes[0, 1].set_title("damping vs force sent to the body at the engine frequency", fontsize=9)
    fig.colorbar(dots, ax=axes[0, -1], label=colour.label)
    if data["mount"].nunique() > 1:
        axes[0, 0].legend(title="mount")
    fig.suptitle(f"{sweep.name}: design trade-offs")
    fig.tight_layout()
    return fig
