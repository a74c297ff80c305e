"""Sweep figures: maps of |K*| and loss angle over the swept parameters, and the design trade-off
between engine-bounce damping and high-frequency stiffness. Gathered table in, figure out."""

from __future__ import annotations

import pandas as pd
from matplotlib.lines import Line2D

from hydromount.plots import DOUBLE_COLUMN_IN, OKABE_ITO, SINGLE_COLUMN_IN, apply_style, data_id, figure_legend, plt
from hydromount.sweeps.evaluate import engine_bounce
from hydromount.sweeps.spec import Axis, Sweep


def _stiffness(table: pd.DataFrame, quantity: str) -> pd.DataFrame:
    rows = table[(table["output"] == "dynamic_stiffness") & (table["quantity"] == quantity)]
    if rows.empty:
        raise ValueError("the sweep table has no dynamic_stiffness rows (the sweep file asks for none)")
    return rows


# A swept key in words and with the symbol the parameter files' comments and paper_notes.md use.
PARAMETER_WORDS = {
    "decoupler_gap": ("decoupler gap", "l_g"),
    "decoupler_area": ("decoupler area", "A_d"),
    "decoupler_inertance": ("decoupler inertance", "I_d"),
    "decoupler_resistance": ("decoupler resistance", "R_d0"),
    "decoupler_turbulent_resistance": ("decoupler turbulent resistance", "R_d1"),
    "track_inertance": ("inertia-track inertance", "I_i"),
    "track_resistance": ("inertia-track laminar resistance", "R_i0"),
    "track_turbulent_resistance": ("inertia-track turbulent resistance", "R_i1"),
    "top_compliance": ("top-chamber compliance", "C_1"),
    "bottom_compliance": ("bottom-chamber compliance", "C_2"),
    "piston_area": ("piston area", "A_r"),
    "vacuum_pressure": ("vacuum-stage pressure", "p_v"),
    "k_r": ("rubber stiffness", "k_r"),
    "b_r": ("rubber damping", "b_r"),
    "m_r": ("rubber mass", "m_r"),
}
_SUPERSCRIPTS = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def unit_text(unit: str) -> str:
    """A unit as a figure writes it: ``Pa*s^2/m^6`` -> ``Pa s²/m⁶``, ``N-s/m`` -> ``N s/m``."""
    import re

    text = re.sub(r"\^(-?\d+)", lambda m: m.group(1).translate(_SUPERSCRIPTS), unit.replace("**", "^"))
    return re.sub(r"(?<=[A-Za-z])-(?=[A-Za-z])", " ", text).replace("*", " ")


def axis_label(axis: Axis, lines: int = 1) -> str:
    """An axis label with quantity, symbol and unit: ``decoupler gap l_g [mm]``; with ``lines=2``
    the words on the first line and the symbol and unit on the second (a short axis)."""
    key = axis.name.split(".", 1)[1]
    words, symbol = PARAMETER_WORDS.get(key, (key.replace("_", " "), ""))
    unit = f"[{unit_text(axis.unit)}]" if axis.unit else "[-]"
    tail = f"{symbol} {unit}" if symbol else unit
    return f"{words}\n{tail}" if lines == 2 else f"{words} {tail}"


def nominal_values(sweep: Sweep, mount: str) -> dict[str, float]:
    """The swept parameters' values in the mount's (or vehicle's) own file, the design the sweep
    varies, in each axis's unit; a parameter the file does not hold (or holds in another
    dimension) is left out."""
    from hydromount.units import _registry, split_quantity
    from hydromount.yaml_files import read_yaml_mapping

    files = {"mount": read_yaml_mapping(sweep.mount_file(mount)), "vehicle": read_yaml_mapping(sweep.vehicle_file)}
    ureg = _registry()
    values = {}
    for axis in sweep.axes:
        target, key = axis.name.split(".", 1)
        raw = files.get(target, {}).get(key)  # rubber.* and spectra.* (claims sweeps) have no design value
        try:
            if isinstance(raw, (int, float)) and not isinstance(raw, bool) and not axis.unit:
                values[axis.column] = float(raw)
            elif isinstance(raw, str):
                number, unit = split_quantity(raw)
                quantity = ureg.Quantity(number, ureg.Unit(unit.replace("-", "*")) if unit else ureg.dimensionless)
                values[axis.column] = float(quantity.to(ureg.Unit(axis.unit.replace("-", "*"))).magnitude)
        except Exception:  # noqa: BLE001, S112 - a value in another dimension is no nominal point
            continue
    return values


def _nominal_marker(ax, nominal: dict, x: Axis, y: Axis | None) -> Line2D | None:
    if x.column not in nominal or (y is not None and y.column not in nominal):
        return None
    y_value = nominal[y.column] if y is not None else None
    if y is None:
        return ax.axvline(nominal[x.column], color=OKABE_ITO["vermillion"], ls="--", lw=0.9, label="nominal design")
    (marker,) = ax.plot(
        nominal[x.column],
        y_value,
        marker="*",
        ms=9,
        color="white",
        mec="black",
        mew=0.8,
        ls="none",
        zorder=5,
        clip_on=False,
        label="nominal design",
    )
    return marker


def _map_panel(ax, fig, points: pd.DataFrame, x: Axis, y: Axis | None, value: str, label: str, cmap: str, gid: str):
    """A map of ``value`` over one or two parameters: a mesh for a full grid, else coloured dots,
    each with its colour bar; a log-spaced parameter on a log axis."""
    if y is None:
        ordered = points.sort_values(x.column)
        ax.plot(ordered[x.column], ordered[value], "o-", color=OKABE_ITO["blue"], ms=3, gid=gid)
        ax.set_ylabel(label)
    else:
        grid = points.pivot_table(index=y.column, columns=x.column, values=value, aggfunc="first")
        if grid.notna().all().all() and grid.size == len(points):
            mesh = ax.pcolormesh(grid.columns, grid.index, grid.to_numpy(), shading="nearest", cmap=cmap, gid=gid)
        else:
            mesh = ax.scatter(points[x.column], points[y.column], c=points[value], cmap=cmap, s=18, gid=gid)
        fig.colorbar(mesh, ax=ax, label=label, pad=0.02)
        ax.set_ylabel(axis_label(y, lines=2))
        if y.log:
            ax.set_yscale("log")
        ax.grid(False)
    ax.set_xlabel(axis_label(x))
    if x.log:
        ax.set_xscale("log")


def stiffness_map_figure(table: pd.DataFrame, sweep: Sweep, mount: str | None = None) -> plt.Figure:
    """For each amplitude (rows): |K*| at the highest frequency (the isolation range) and the
    largest loss angle over frequency (the damping the mount offers), over the first two swept
    parameters of one mount (the first by default), each map with its colour bar and the nominal
    design (the mount file's own values) marked; double column."""
    apply_style()
    mount = mount or next(iter(sweep.spec.mounts))
    table = table[table["mount"] == mount]
    x = sweep.axes[0]
    y = sweep.axes[1] if len(sweep.axes) > 1 else None
    magnitude = _stiffness(table, "magnitude")
    loss = _stiffness(table, "loss_angle")
    amplitudes = sorted(magnitude["amplitude_pp_mm"].unique())
    f_high = magnitude["freq_hz"].max()
    fig, axes = plt.subplots(
        len(amplitudes), 2, figsize=(DOUBLE_COLUMN_IN, 2.3 * len(amplitudes) + 0.9), squeeze=False, sharex=True
    )
    keys = ["point_id", x.column] + ([y.column] if y else [])
    nominal = nominal_values(sweep, mount)
    marker = None
    for row, amplitude in enumerate(amplitudes):
        at = magnitude[(magnitude["amplitude_pp_mm"] == amplitude) & (magnitude["freq_hz"] == f_high)]
        high = at[keys].assign(k_n_per_mm=at["value"].to_numpy() / 1e3)
        peak = loss[loss["amplitude_pp_mm"] == amplitude].groupby(keys, as_index=False)["value"].max()
        _map_panel(
            axes[row, 0],
            fig,
            high,
            x,
            y,
            "k_n_per_mm",
            f"|K*| at {f_high:g} Hz [N/mm]",
            "viridis",
            data_id(mount=mount, amplitude_pp_mm=amplitude, freq_hz=f_high, y="magnitude_N_per_mm"),
        )
        _map_panel(
            axes[row, 1],
            fig,
            peak,
            x,
            y,
            "value",
            "largest loss angle φ_max [deg]",
            "magma",
            data_id(mount=mount, amplitude_pp_mm=amplitude, y="largest_loss_angle_deg"),
        )
        for column, ax in enumerate(axes[row]):
            what = f"|K*| at {f_high:g} Hz" if column == 0 else "largest loss angle"
            ax.set_title(f"({chr(ord('a') + 2 * row + column)}) {what}, X = {amplitude:g} mm (p-p)")
            marker = _nominal_marker(ax, nominal, x, y) or marker
    for ax in axes[:-1].flat:
        ax.set_xlabel("")
    if marker is not None:
        values = ", ".join(f"{nominal[a.column]:.4g} {unit_text(a.unit)}" for a in (x, y) if a is not None)
        figure_legend(fig, [marker], [f"nominal design: the mount file's values ({values})"])
    fig.suptitle(f"Design sweep {sweep.name}: rig dynamic stiffness of mount '{mount}'")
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


_MOUNT_MARKERS = ["o", "s", "^", "D", "v"]


def _tradeoff_panel(ax, data: pd.DataFrame, y: str, scale: float, colour: Axis, norm, pareto: bool):
    """One dot per point, coloured by ``colour``'s value (one marker per mount); with ``pareto``
    the front's points ringed and, when it has more than one, joined in order of damping."""
    dots, ring = None, None
    for k, (mount, rows) in enumerate(data.groupby("mount", sort=False)):
        dots = ax.scatter(
            rows["damping_ratio_pct"],
            rows[y] / scale,
            c=rows[colour.column],
            cmap="viridis",
            norm=norm,
            marker=_MOUNT_MARKERS[k % len(_MOUNT_MARKERS)],
            s=22,
            edgecolors="none",
            zorder=3,
            label=mount,
            gid=data_id(mount=mount, y=y),
        )
        if pareto:
            front = rows[rows["pareto"]].sort_values("damping_ratio_pct")
            ring = ax.scatter(
                front["damping_ratio_pct"],
                front[y] / scale,
                s=75,
                facecolors="none",
                edgecolors=OKABE_ITO["vermillion"],
                linewidths=1.1,
                zorder=4,
                gid=data_id(mount=mount, y=y, pareto=True),
            )
            if len(front) > 1:
                ax.plot(front["damping_ratio_pct"], front[y] / scale, "-", color=OKABE_ITO["vermillion"], lw=0.8)
    ax.set_xlabel("engine-bounce damping ratio ζ [%]")
    return dots, ring


def tradeoff_figure(table: pd.DataFrame, sweep: Sweep) -> plt.Figure:
    """Engine-bounce damping against high-frequency stiffness (and, when the sweep computes it,
    against the transmitted force's fundamental at the engine frequency), one dot per point,
    coloured by the first swept parameter (colour bar); on the stiffness panel the Pareto front
    (no other point has more damping and no more stiffness, nor less stiffness and no less
    damping) is ringed, joined when it has several points, and its size given in the legend.
    Double column with the force panel, single column without."""
    apply_style()
    data = tradeoff_table(table, sweep)
    colour = sweep.axes[0]
    with_force = "transmitted_force_fundamental_N" in data.columns
    fig, axes = plt.subplots(
        1,
        2 if with_force else 1,
        figsize=(DOUBLE_COLUMN_IN if with_force else SINGLE_COLUMN_IN, 3.0),
        squeeze=False,
    )
    values = data[colour.column]
    norm = (
        plt.matplotlib.colors.LogNorm(values.min(), values.max())
        if colour.log
        else plt.Normalize(values.min(), values.max())
    )
    a, f = data["stiffness_amplitude_pp_mm"].iloc[0], data["stiffness_freq_hz"].iloc[0]
    dots, ring = _tradeoff_panel(axes[0, 0], data, "high_freq_stiffness_N_per_m", 1e3, colour, norm, pareto=True)
    axes[0, 0].set_ylabel(f"|K*| at {f:g} Hz, X = {a:g} mm (p-p) [N/mm]")
    axes[0, 0].set_title("(a) damping vs high-frequency stiffness")
    if with_force:
        force = sweep.spec.outputs.transmitted_force
        _tradeoff_panel(axes[0, 1], data, "transmitted_force_fundamental_N", 1.0, colour, norm, pareto=False)
        axes[0, 1].set_ylabel(f"F_T at {force.freq_hz:g} Hz [N] ({force.force_amplitude_n:g} N on the engine)")
        axes[0, 1].set_title("(b) damping vs force sent to the body")
    fig.colorbar(dots, ax=axes[0, :].tolist(), label=axis_label(colour), pad=0.02)
    size = int(data["pareto"].sum())
    front_label = (
        "Pareto front: one point (it has the most damping and the least stiffness)"
        if size == 1
        else f"Pareto front: {size} points, joined"
    )
    handles = [Line2D([], [], ls="none", marker="o", mfc="none", mec=OKABE_ITO["vermillion"], ms=8, label=front_label)]
    if data["mount"].nunique() > 1:
        handles += [
            Line2D([], [], ls="none", marker=_MOUNT_MARKERS[k % len(_MOUNT_MARKERS)], color="0.4", label=f"mount {m}")
            for k, m in enumerate(dict.fromkeys(data["mount"]))
        ]
    figure_legend(fig, handles, ncols=min(len(handles), 2))
    fig.suptitle(f"Design sweep {sweep.name}: trade-offs")
    return fig
