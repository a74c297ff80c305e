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
