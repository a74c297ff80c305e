"""Read the text's claims about a figure off the figure's tidy table.

A claim (``data/paper_results.yaml``) names a curve by column values (``select``), a frequency
band, and a ``kind``:

* ``peak_frequency``: the frequency [Hz] of the largest ``mag_db`` of the curve in the band;
* ``peak_reduction``: the level of ``reference_mount``'s curve at its own peak in the band minus
  the level of ``mount``'s curve at that same frequency [dB] (positive: the mount reduces it).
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
    if kind == "peak_reduction":
        freq_hz, level = _peak(table, {**claim["select"], "mount": claim["reference_mount"]}, claim["band_hz"])
        other = _curve(table, {**claim["select"], "mount": claim["mount"]})
        return level - float(np.interp(freq_hz, other["freq_hz"], other["mag_db"]))
    raise ValueError(f"unknown claim kind {kind!r}")
