"""The Snakefile parses with nothing but Snakemake installed: the sweep files are read for the DAG
with PyYAML alone (hydromount.sweeps.dag), and that view agrees with the full reader."""

from __future__ import annotations

import subprocess
import sys

import pytest
import yaml
from conftest import REPO

from hydromount.sweeps.dag import read_sweep_dag
from hydromount.sweeps.spec import load_sweep

SWEEP = REPO / "sweeps" / "decoupler_design.yaml"
# What a plain Snakemake install lacks but the package's environment has.
NOT_IN_A_PLAIN_SNAKEMAKE = (
    "numpy",
    "scipy",
    "pandas",
    "numba",
    "matplotlib",
    "pint",
    "threadpoolctl",
    "snakemake_executor_plugin_slurm",
)


def _variant(tmp_path, **changes):
    data = yaml.safe_load(SWEEP.read_text())
    data.update(changes)
    path = tmp_path / "sweep.yaml"
    for key in ("vehicle",):
        data[key] = str((SWEEP.parent / data[key]).resolve())
    data["mounts"] = {label: str((SWEEP.parent / file).resolve()) for label, file in data["mounts"].items()}
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    "changes",
    [
        {},
        {"chunk_size": 3},
        {"chunk_size": 1000},
        {"mounts": {"fluid": "../params/mount_D_fluid.yaml", "approximate": "../params/mount_D_approximate.yaml"}},
        {"parameters": {"mount.decoupler_gap": {"values": ["0.2 mm", "0.3 mm", "0.5 mm"]}}},
        {
            "sampling": {"samples": 7, "seed": 1},
            "parameters": {"mount.decoupler_gap": {"low": "0.2 mm", "high": "0.5 mm"}},
        },
    ],
)
def test_the_dag_view_agrees_with_the_full_reader(tmp_path, changes):
    path = _variant(tmp_path, **changes) if changes else SWEEP
    dag, full = read_sweep_dag(path), load_sweep(path)
    assert (dag.name, dag.chunk_count, dag.vehicle_file) == (full.name, full.chunk_count, full.vehicle_file)
    assert dag.mount_files == {mount: full.mount_file(mount) for mount in full.spec.mounts}


def test_the_dag_view_lists_an_approximate_mounts_fluid_model(tmp_path):
    path = _variant(tmp_path, mounts={"approximate": "../params/mount_D_approximate.yaml"})
    assert str((REPO / "params" / "mount_D_fluid.yaml").resolve()) in read_sweep_dag(path).input_files()


def test_a_sweep_file_the_dag_cannot_read_is_a_clear_error(tmp_path):
    path = _variant(tmp_path, chunk_size=0)
    with pytest.raises(ValueError, match=r"sweep.yaml: chunk_size: must be a whole number"):
        read_sweep_dag(path)


def _blocked_python(code: str) -> list[str]:
    """A Python that cannot import what a plain Snakemake install lacks, running ``code``."""
    blocker = (
        "import sys, importlib.abc\n"
        "class _Blocked(importlib.abc.MetaPathFinder):\n"
        f"    names = {NOT_IN_A_PLAIN_SNAKEMAKE!r}\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name.split('.')[0] in self.names:\n"
        "            raise ModuleNotFoundError(f'No module named {name!r} (blocked: a plain Snakemake)')\n"
        "sys.meta_path.insert(0, _Blocked())\n"
        # and not found when Snakemake looks for its plugins (the SLURM executor needs pandas)
        "import pkgutil\n"
        "_iter_modules = pkgutil.iter_modules\n"
        "pkgutil.iter_modules = lambda *a, **k: [m for m in _iter_modules(*a, **k) if m.name not in _Blocked.names]\n"
    )
    return [sys.executable, "-c", blocker + code]


def test_the_dag_reader_imports_nothing_a_plain_snakemake_lacks():
    code = f"from hydromount.sweeps.dag import read_sweep_dag; print(read_sweep_dag({str(SWEEP)!r}).chunk_count)"
    result = subprocess.run(_blocked_python(code), capture_output=True, text=True, cwd=REPO / "src")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == str(load_sweep(SWEEP).chunk_count)


@pytest.mark.slow
def test_snakemake_dry_run_needs_only_snakemake(tmp_path):
    """`snakemake -n` of the whole DAG in a copy of the repository, with numpy, pandas, scipy, ...
    unimportable in Snakemake's process (as in a venv with only Snakemake installed)."""
    from repo_copy import copy_repo, snakemake_command

    workdir = copy_repo(tmp_path / "repo")
    arguments = snakemake_command(workdir, "--dry-run", "--forceall", "--cores", "1", "--quiet")[3:]
    code = f"import sys, runpy; sys.argv = ['snakemake', *{arguments!r}]; "
    code += "runpy.run_module('snakemake', run_name='__main__')"
    result = subprocess.run(_blocked_python(code), capture_output=True, text=True, cwd=workdir, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    assert "numpy" not in result.stderr
