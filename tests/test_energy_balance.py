"""The energy balance of every steady state of the Fig. 8 table (paper_notes.md, A12): over one
record the input work equals what is dissipated, lost in impacts and still held by the mount at the
record's end, to the bound A12 states."""

from __future__ import annotations

import pandas as pd
import pytest

pytestmark = [pytest.mark.pipeline, pytest.mark.xdist_group("pipeline")]

WORST_BALANCE = 2e-4
"""A12's bound on |W - D - impact losses - stored energy change| / W at the points of the Fig. 8 table."""


def test_every_steady_state_of_fig8_balances_its_energy(built):
    """Repeating or not: a record that does not repeat (the attractors found by waiting) ends with
    another stored energy than it started with, which the balance books (before it did not, and
    those records missed by up to 1.2e-3)."""
    table = pd.read_csv(built / "results" / "fig8_dynamic_stiffness.csv")
    periodic = table["periodic"].astype(bool)
    assert periodic.sum() > 0.9 * len(table) and (~periodic).sum() > 0  # both kinds are checked
    assert table["energy_balance_error"].abs().max() < WORST_BALANCE
