"""Read the text's claims about a figure off the figure's tidy table.

A claim (``data/paper_results.yaml``) names a curve by column values (``select``), a frequency
band, and a ``kind``:

* ``peak_frequency``: the frequency [Hz] of the largest ``mag_db`` of the curve in the band;
* ``peak_reduction``: the level of ``reference_mount``'s curve at its own peak in the band minus
  the level of ``mount``'s curve at that same frequency [dB] (positive: the mount reduces it);
* ``peak_change``: the absolute value of that difference [dB] ("is affected", either way);
* ``level_difference_max`` / ``level_difference_mean``: the largest / mean |difference| between the
  ``mount`` and ``reference_mount`` curves over the band [dB].
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from hydromount.analysis.peaks import peak_in_band


def _curve(table: pd.DataFrame, select: dict) -> pd.DataFrame:
    mask = np.ones(len(table), dtype=bool)
    for column, value in select.items():
        mask &= (table[column] == value).to_numpy()
    curve = table[mask].sort_values("freq_hz")
    if curve.empty:
        raise KeyError(f"no rows with {select}")
    return curve


def _peak(table: pd.DataFrame, select: dict, band_hz) -> tuple[float, float]:
    curve = _curve(table, select)
    return peak_in_band(curve["freq_hz"].to_numpy(), curve["mag_db"].to_numpy(), tuple(band_hz))


def claim_value(claim: dict, table: pd.DataFrame) -> float:
    """The replicated value of one claim (unit as the claim states)."""
    kind = claim["kind"]
    if kind == "peak_frequency":
        return _peak(table, claim["select"], claim["band_hz"])[0]
    if kind in ("peak_reduction", "peak_change"):
        freq_hz, level = _peak(table, {**claim["select"], "mount": claim["reference_mount"]}, claim["band_hz"])
        other = _curve(table, {**claim["select"], "mount": claim["mount"]})
        reduction = level - float(np.interp(freq_hz, other["freq_hz"], other["mag_db"]))
        return reduction if kind == "peak_reduction" else abs(reduction)
    if kind in ("level_difference_max", "level_difference_mean"):
        low, high = claim["band_hz"]
        curves = [_curve(table, {**claim["select"], "mount": m}) for m in (claim["reference_mount"], claim["mount"])]
        curves = [c[(c["freq_hz"] >= low) & (c["freq_hz"] <= high)] for c in curves]
        if curves[0].empty or not np.array_equal(curves[0]["freq_hz"].to_numpy(), curves[1]["freq_hz"].to_numpy()):
            raise ValueError(
                f"curves {claim['reference_mount']!r} and {claim['mount']!r} need the same frequencies "
                f"in {claim['band_hz']} Hz"
            )
        difference = np.abs(curves[0]["mag_db"].to_numpy() - curves[1]["mag_db"].to_numpy())
        return float(difference.max() if kind == "level_difference_max" else difference.mean())
    raise ValueError(f"unknown claim kind {kind!r}")
