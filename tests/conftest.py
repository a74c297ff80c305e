"""Shared fixtures: the repository's parameter files and the assembled paper models."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import settings

from hydromount.model import load_network
from hydromount.paper import paper_results

REPO = Path(__file__).resolve().parents[1]
PARAMS = REPO / "params"
VEHICLE_FILE = PARAMS / "vehicle_half.yaml"
RUBBER_FILE = PARAMS / "mount_rubber.yaml"
QUASI_LINEAR_FILE = PARAMS / "mount_quasilinear_D.yaml"

# Deterministic, CI-sized property tests.
settings.register_profile("ci", max_examples=60, deadline=None, derandomize=True)
settings.load_profile("ci")


@pytest.fixture(scope="session")
def paper():
    return paper_results()


@pytest.fixture(scope="session")
def rubber_network():
    return load_network(VEHICLE_FILE, RUBBER_FILE)


@pytest.fixture(scope="session")
def quasi_linear_network():
    return load_network(VEHICLE_FILE, QUASI_LINEAR_FILE)


def quasi_linear_table_mount(directory: Path) -> Path:
    """Write mount D's quasi-linear blocked stiffness (0.5-60 Hz, 0.25 Hz steps) with the
    `stiffness` command, and a dynamic_stiffness_table mount file reading it; return that file."""
    from hydromount.cli import main

    table = directory / "k.csv"
    arguments = [
        "stiffness",
        "--mount",
        str(QUASI_LINEAR_FILE),
        "--freq-min-hz",
        "0.5",
        "--freq-max-hz",
        "60",
        "--freq-step-hz",
        "0.25",
        "--out",
        str(table),
    ]
    assert main(arguments) == 0
    mount_file = directory / "di.yaml"
    mount_file.write_text(f"type: dynamic_stiffness_table\nname: D\ntable: {table.name}\namplitude_pp: 2 mm\n")
    return mount_file
