"""The rubber damping b_r that Table 2 omits is inferred from Table 3 (paper_notes.md, A2)."""

import pytest
from conftest import RUBBER_FILE, VEHICLE_FILE

from hydromount.params import load_mount, load_vehicle
from hydromount.studies.rubber_damping import infer_rubber_damping


@pytest.mark.slow
def test_file_value_of_b_r_lies_in_the_interval_that_reproduces_table3(paper):
    printed = paper["table3_modes_rubber"]
    table = infer_rubber_damping(
        load_vehicle(VEHICLE_FILE), load_mount(RUBBER_FILE), printed["modes"], printed["tolerance"]["zeta_pct"]
    ).set_index("mode")
    every = table.loc["all"]
    assert every["within"], table
    # The engine bounce damping ratio is what pins b_r down; the interval is narrow (~15 N-s/m).
    assert abs(every["b_r_lower"] - table.loc["Engine bounce", "b_r_lower"]) < 0.01
    assert 10 < every["b_r_upper"] - every["b_r_lower"] < 20
    # The interval quoted in paper_notes.md (A2).
    assert every["b_r_lower"] == pytest.approx(146.1, abs=0.05)
    assert every["b_r_upper"] == pytest.approx(160.5, abs=0.05)
    # Modes that hardly load the mount accept any b_r on the grid.
    assert table.loc["Front wheel hop", "b_r_lower"] == 0 and table.loc["Front wheel hop", "b_r_upper"] == 1000
