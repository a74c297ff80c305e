"""The energy balance of every steady state of the Fig. 8 table (paper_notes.md, A12): over one
record the input work equals what is dissipated and lost in impacts, to the bound A12 states."""

from __future__ import annotations

import pandas as pd
import pytest

pytestmark = [pytest.mark.pipeline, pytest.mark.xdist_group("pipeline")]

WORST_BALANCE = 2e-4
"""A12's bound on |W - D - impact losses| / W at the periodic points of the Fig. 8 table."""


def test_every_periodic_steady_state_of_fig8_balances_its_energy(built):
    table = pd.read_csv(built / "results" / "fig8_dynamic_stiffness.csv")
    periodic = table[table["periodic"].astype(bool)]
    assert len(periodic) > 0.9 * len(table)
    assert periodic["energy_balance_error"].abs().max() < WORST_BALANCE
