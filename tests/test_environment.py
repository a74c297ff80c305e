"""The lock file, pyproject.toml and the conda environment of envs/ agree (conda itself cannot run here)."""

from __future__ import annotations

import re
import tomllib

import yaml
from conftest import REPO


def _normalise(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _lock() -> dict[str, str]:
    pins = {}
    for line in (REPO / "requirements.lock").read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        assert "==" in line, f"requirements.lock: not an exact pin: {line!r}"
        name, version = line.split("==")
        pins[_normalise(name)] = version
    return pins


def _direct_dependencies() -> list[str]:
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    names = project["dependencies"] + [n for extra in project["optional-dependencies"].values() for n in extra]
    return [_normalise(re.split(r"[<>=!~\[ ]", n)[0]) for n in names]


def test_every_dependency_is_pinned_in_the_lock():
    lock = _lock()
    missing = [name for name in _direct_dependencies() if name not in lock]
    assert not missing, f"requirements.lock lacks {missing}"


def test_conda_environment_pins_equal_the_lock():
    env = yaml.safe_load((REPO / "envs" / "hydromount.yaml").read_text())
    lock = _lock()
    conda = {}
    for spec in env["dependencies"]:
        assert isinstance(spec, str), "no pip section: every package comes from conda"
        name, _, version = spec.partition("=")
        conda[_normalise(name)] = version
    assert conda.pop("python").startswith("3.11")
    runtime = _direct_dependencies()[
        : len(tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["dependencies"])
    ]
    assert sorted(conda) == sorted(runtime), "envs/hydromount.yaml must list exactly the runtime dependencies"
    for name, version in conda.items():
        assert version == lock[name], f"{name}: envs/hydromount.yaml has {version}, requirements.lock {lock[name]}"
