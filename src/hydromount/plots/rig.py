"""Rig figures: dynamic stiffness spectra (Fig. 8) and waveforms (Fig. 7)."""

from __future__ import annotations

import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from hydromount.plots.style import (
    COLOURS,
    DOUBLE_COLUMN_IN,
    OKABE_ITO,
    SINGLE_COLUMN_IN,
    _frequency_axis,
    _panel_letter,
    _title,
    apply_style,
    data_id,
    figure_legend,
    plt,
)

AMPLITUDE_MARKERS = ["D", "s", "^", "o", "v", "P", "X"]  # Fig. 8's key: diamond, square, triangle, circle, ...
AMPLITUDE_COLOURS = [OKABE_ITO[c] for c in ("black", "vermillion", "blue", "bluish_green", "orange", "reddish_purple")]


def _amplitude_style(k: int, amplitude_pp_mm: float) -> dict:
    return {
        "marker": AMPLITUDE_MARKERS[k % len(AMPLITUDE_MARKERS)],
        "color": AMPLITUDE_COLOURS[k % len(AMPLITUDE_COLOURS)],
        "ms": 2.6,
        "lw": 0.8,
        "ls": "-",
        "label": f"X = {amplitude_pp_mm:g} mm (p-p)",
    }


STIFFNESS_MODEL_WORDS = {
    "fluid": "fluid model (free decoupler)",
    "approximate": "approximate model (paper's reading)",
    "approximate_describing_function": "approximate (describing-function b_ie)",
    "approximate_flow_law": "approximate (R_i(q) law)",
}


def stiffness_figure(table: pd.DataFrame, title: str = "") -> plt.Figure:
    """Fig. 8: |K*| [N/mm] (top row) and loss angle [deg] (bottom row) vs frequency, a column
    per model (at most four, 7.2 in: the fluid model and the approximate model's three readings), one
    marker and colour per peak-to-peak amplitude."""
    apply_style()
    models = list(dict.fromkeys(table["model"]))
    if len(models) > 4:
        raise ValueError(f"at most four models fit a double column, got {len(models)}")
    fig, axes = plt.subplots(2, len(models), figsize=(DOUBLE_COLUMN_IN, 4.3), squeeze=False, sharex=True, sharey="row")
    amplitudes = sorted(set(table["amplitude_pp_mm"]))
    handles = []
    for column, model in enumerate(models):
        for k, amplitude in enumerate(amplitudes):
            rows = table[(table["model"] == model) & (table["amplitude_pp_mm"] == amplitude)].sort_values("freq_hz")
            style = _amplitude_style(k, amplitude)
            key = {"model": model, "amplitude_pp_mm": amplitude}
            (line,) = axes[0, column].plot(
                rows["freq_hz"], rows["magnitude_N_per_m"] / 1e3, gid=data_id(**key, y="magnitude_N_per_mm"), **style
            )
            axes[1, column].plot(
                rows["freq_hz"], rows["loss_angle_deg"], gid=data_id(**key, y="loss_angle_deg"), **style
            )
            if column == 0:
                handles.append(line)
        # two lines, "(a) name" over "(qualifier)": four panels share a double column
        words = STIFFNESS_MODEL_WORDS.get(model, model).replace(" (", "\n(", 1)
        axes[0, column].set_title(f"{_panel_letter(column)} {words}")
        axes[1, column].set_xlabel("frequency f [Hz]")
        _frequency_axis(axes[0, column], table["freq_hz"].max())
    axes[0, 0].set_ylabel("dynamic stiffness |K*| [N/mm]")
    axes[1, 0].set_ylabel("loss angle φ [deg]")
    figure_legend(fig, handles, ncols=len(handles))
    _title(fig, title)
    return fig


def stiffness_difference_figure(table: pd.DataFrame, model_a: str, model_b: str, title: str = "") -> plt.Figure:
    """Relative |K*| difference [%] and loss-angle difference [deg] of model_a minus model_b, side by
    side (double column), with the +-10 % and +-5 deg bands that the paper's "nearly identical" is
    held to (paper_notes.md; the replication table), explained in the legend."""
    apply_style()
    fig, axes = plt.subplots(1, 2, figsize=(DOUBLE_COLUMN_IN, 2.9), sharex=True)
    handles = []
    for k, amplitude in enumerate(sorted(set(table["amplitude_pp_mm"]))):
        pair = [
            table[(table["model"] == m) & (table["amplitude_pp_mm"] == amplitude)].set_index("freq_hz").sort_index()
            for m in (model_a, model_b)
        ]
        common = pair[0].index.intersection(pair[1].index)
        a, b = pair[0].loc[common], pair[1].loc[common]
        style = _amplitude_style(k, amplitude)
        key = {"model_a": model_a, "model_b": model_b, "amplitude_pp_mm": amplitude}
        (line,) = axes[0].plot(
            common,
            100 * (a["magnitude_N_per_m"] / b["magnitude_N_per_m"] - 1),
            gid=data_id(**key, y="magnitude_ratio_minus_1_pct"),
            **style,
        )
        axes[1].plot(
            common,
            a["loss_angle_deg"] - b["loss_angle_deg"],
            gid=data_id(**key, y="loss_angle_difference_deg"),
            **style,
        )
        handles.append(line)
    for ax, bound in zip(axes, DIFFERENCE_BANDS, strict=True):
        for sign in (-1, 1):
            ax.axhline(sign * bound, color=COLOURS["band"], ls=(0, (4, 2)), lw=0.8, zorder=0)
        ax.set_xlabel("frequency f [Hz]")
    words_a, words_b = (STIFFNESS_MODEL_WORDS.get(m, m).split(" (")[0] for m in (model_a, model_b))
    axes[0].set_title(f"(a) |K*|, {words_a} relative to {words_b}")
    axes[1].set_title(f"(b) loss angle, {words_a} minus {words_b}")
    axes[0].set_ylabel(f"|K*_{model_a[0]}| / |K*_{model_b[0]}| − 1 [%]")
    axes[1].set_ylabel(f"φ_{model_a[0]} − φ_{model_b[0]} [deg]")
    _frequency_axis(axes[0], table["freq_hz"].max())
    band = Line2D(
        [],
        [],
        color=COLOURS["band"],
        ls=(0, (4, 2)),
        lw=0.8,
        label=f"±{DIFFERENCE_BANDS[0]:g} % (a), ±{DIFFERENCE_BANDS[1]:g}° (b): the paper's 'nearly identical'",
    )
    figure_legend(fig, [*handles, band], ncols=3)
    _title(fig, title)
    return fig


DIFFERENCE_BANDS = (10.0, 5.0)
"""The bands of the difference figure: |K*| within 10 % and the loss angle within 5 deg, the
tolerances the replication table holds the paper's "nearly identical" to."""


WAVEFORM_AXIS = {"kPa": "chamber pressure p [kPa]", "N": "elastic force F [N]"}


WAVEFORM_PERIODS_SHOWN = 3
"""Fig. 7 draws this many steady periods from the start of its table (which holds whole repeat
cycles, as many as the claims need: :func:`hydromount.studies.nonlinear_mounts.waveform_table`)."""


def shown_waveform_rows(table: pd.DataFrame) -> pd.DataFrame:
    """The rows of a waveform table that Fig. 7 draws: the first ``WAVEFORM_PERIODS_SHOWN`` periods."""
    return table[table["phase"] < WAVEFORM_PERIODS_SHOWN]


def waveform_figure(table: pd.DataFrame, title: str = "") -> plt.Figure:
    """Fig. 7: one panel per model, its internal waveforms over the first ``WAVEFORM_PERIODS_SHOWN``
    steady periods (p1 solid, p2 dashed; F1 solid, F2 dashed), with the decoupler-closed intervals
    shaded; single column."""
    apply_style()
    table = shown_waveform_rows(table)
    models = list(dict.fromkeys(table["model"]))
    fig, axes = plt.subplots(
        len(models), 1, figsize=(SINGLE_COLUMN_IN, 1.6 * len(models) + 0.9), squeeze=False, sharex=True
    )
    pairs = {"p1": "-", "p2": "--", "F1": "-", "F2": "--"}
    colours = {"p1": OKABE_ITO["black"], "F1": OKABE_ITO["black"], "p2": OKABE_ITO["blue"], "F2": OKABE_ITO["blue"]}
    for k, (ax, model) in enumerate(zip(axes[:, 0], models, strict=True)):
        rows = table[table["model"] == model]
        shown = [q for q in pairs if q in set(rows["quantity"])]
        units = set()
        for quantity in shown:
            curve = rows[rows["quantity"] == quantity]
            unit = curve["unit"].iloc[0]
            units.add(unit)
            ax.plot(
                curve["phase"],
                curve["value"],
                ls=pairs[quantity],
                color=colours[quantity],
                lw=1.0,
                gid=data_id(model=model, quantity=quantity),
            )
        closed = rows[rows["quantity"] == shown[0]]
        ax.fill_between(
            closed["phase"],
            0,
            1,
            where=(closed["decoupler"] != "free").to_numpy(),
            color=COLOURS["closed"],
            transform=ax.get_xaxis_transform(),
            lw=0,
            zorder=0,
        )
        ax.set_title(f"{_panel_letter(k)} {model.replace('_', ' ')} model: {', '.join(shown)}")
        (unit,) = units
        ax.set_ylabel(WAVEFORM_AXIS.get(unit, f"value [{unit}]"))
        ax.set_xlim(0, closed["phase"].max())
    axes[-1, 0].set_xlabel("time t / period T [-]")
    handles = [
        Line2D([], [], color=OKABE_ITO["black"], ls="-", label="top chamber: p1, F1"),
        Line2D([], [], color=OKABE_ITO["blue"], ls="--", label="bottom chamber: p2, F2"),
        Patch(color=COLOURS["closed"], label="decoupler closed"),
    ]
    figure_legend(fig, handles, ncols=2)
    _title(fig, title)
    return fig
