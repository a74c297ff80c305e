"""Mode labels follow the modes, not their index, and survive awkward parameters."""

from __future__ import annotations

import pandas as pd
import pytest
import yaml
from conftest import QUASI_LINEAR_FILE, RUBBER_FILE, VEHICLE_FILE

from hydromount.cli import main


def _modes(tmp_path, mount_file=RUBBER_FILE, mount_changes=None, vehicle_changes=None):
    vehicle = yaml.safe_load(VEHICLE_FILE.read_text())
    for mass, value in (vehicle_changes or {}).items():
        vehicle["masses"][mass]["mass"] = value
    mount = yaml.safe_load(mount_file.read_text())
    mount.update(mount_changes or {})
    (tmp_path / "v.yaml").write_text(yaml.safe_dump(vehicle))
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(mount))
    out = tmp_path / "modes.csv"
    assert (
        main(["modal", "--vehicle", str(tmp_path / "v.yaml"), "--mount", str(tmp_path / "m.yaml"), "--out", str(out)])
        == 0
    )
    return pd.read_csv(out)


def test_engine_bounce_keeps_its_label_when_it_changes_place(tmp_path):
    """A stiffer rubber mount pushes engine bounce above the rear wheel hop (index 2 -> 3)."""
    table = _modes(tmp_path, mount_changes={"k_r": "450 N/mm"}).set_index("mode")
    assert table.loc["Engine bounce", "index"] == 3
    assert table.loc["Rear wheel hop", "index"] == 2
    assert table.loc["Engine bounce", "dominant_dof"] == "engine"
    assert 9.0 < table.loc["Engine bounce", "fn_hz"] < 9.8


def test_a_massless_inertia_track_gives_engine_bounce_not_a_coupled_mode(tmp_path):
    table = _modes(tmp_path, QUASI_LINEAR_FILE, {"m_ie": "1e-6 kg"})
    assert "Engine bounce" in set(table["mode"])
    assert not any(table["mode"].str.startswith("Coupled"))


@pytest.mark.parametrize("changes", [{"b_ie": "1e12 N-s/m"}, {"b_ie": "0 N-s/m"}, {"k_1": "1 N/mm"}])
def test_extreme_mount_parameters_still_label_every_mode(tmp_path, changes):
    table = _modes(tmp_path, QUASI_LINEAR_FILE, changes)
    assert table["mode"].notna().all()
    damped = table[table["mode"] != "Overdamped (real pole)"]
    assert {"Vehicle bounce", "Front wheel hop", "Rear wheel hop", "Body bending"} <= set(damped["mode"])


def test_tiny_engine_mass_never_names_a_wheel_mode_engine_bounce(tmp_path):
    table = _modes(tmp_path, vehicle_changes={"engine": "1e-6 kg"}).set_index("mode")
    assert table.loc["Front wheel hop", "dominant_dof"] == "front_wheel"
    if "Engine bounce" in table.index:
        assert table.loc["Engine bounce", "dominant_dof"] == "engine"
