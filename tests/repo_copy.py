"""A temporary copy of the repository, and Snakemake run in it (the pipeline, sweep and SLURM tests)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

from conftest import REPO

IGNORE = shutil.ignore_patterns(
    ".venv",
    ".git",
    ".snakemake",
    "logs",
    "benchmarks",
    "results",
    "figures",
    "__pycache__",
    ".pytest_cache",
    ".hypothesis",
    ".ruff_cache",
    "*.egg-info",
)


def copy_repo(destination: Path) -> Path:
    """Copy the repository's sources (no results, no venv) to ``destination``."""
    shutil.copytree(REPO, destination, ignore=IGNORE)
    return destination


def snakemake_command(workdir: Path, *args: str) -> list[str]:
    return [
        sys.executable,
        "-m",
        "snakemake",
        "--directory",
        str(workdir),
        "--snakefile",
        str(workdir / "Snakefile"),
        *args,
    ]


def snakemake(workdir: Path, *args: str, timeout_s: float | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        snakemake_command(workdir, *args), capture_output=True, text=True, cwd=workdir, timeout=timeout_s
    )
