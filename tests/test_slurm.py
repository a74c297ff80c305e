"""The sweep through a real SLURM (`make test-slurm` starts a single-node one on 127.0.0.1 with
tools/slurm/cluster.sh and stops it afterwards): every job runs as a SLURM job, accounted by sacct,
and the gathered table equals the same sweep run locally, point for point."""

from __future__ import annotations

import subprocess
import sys

import pandas as pd
import pytest
from conftest import REPO
from repo_copy import copy_repo, snakemake

from hydromount.sweeps.bench import chunk_job_ids, sacct, slurm_available, slurm_profile
from hydromount.sweeps.spec import load_sweep

pytestmark = pytest.mark.slurm

SWEEP = "tests/data/sweep_small.yaml"


@pytest.fixture(scope="module")
def slurm_run(tmp_path_factory):
    assert slurm_available(), "no SLURM controller answers: run through `make test-slurm`"
    work = copy_repo(tmp_path_factory.mktemp("slurm") / "repo")
    profile = slurm_profile(REPO / "profiles" / "slurm", work / "test-profile", "hydromount", "local")
    run = snakemake(
        work,
        "sweeps",
        "--profile",
        str(profile),
        "--slurm-init-seconds-before-status-checks",
        "2",
        "--config",
        f"sweeps=[{SWEEP}]",
        timeout_s=900,
    )
    assert run.returncode == 0, run.stderr[-4000:]
    return work, run


def test_every_chunk_ran_as_a_completed_slurm_job(slurm_run):
    work, run = slurm_run
    sweep = load_sweep(work / SWEEP)
    job_ids = list(chunk_job_ids(work, sweep))  # raises if a chunk's log names no SLURM job
    assert len(job_ids) == sweep.chunk_count
    accounted = sacct(job_ids, ["JobIDRaw", "State", "Account", "Partition"])
    assert sorted(row[0] for row in accounted) == sorted(job_ids)
    assert all(row[1:] == ["COMPLETED", "hydromount", "local"] for row in accounted), accounted
    # The plan and the gather went through SLURM too: the executor submitted every job.
    submitted = run.stdout.count("has been submitted with SLURM jobid") + run.stderr.count(
        "has been submitted with SLURM jobid"
    )
    assert submitted == sweep.chunk_count + 2


def test_the_slurm_table_equals_the_local_run_point_for_point(slurm_run, tmp_path):
    work, _ = slurm_run
    local = tmp_path / "local.csv"
    done = subprocess.run(
        [sys.executable, "-m", "hydromount", "sweep", "run", str(REPO / SWEEP), "--out", str(local)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    slurm = work / "results" / "sweeps" / "small" / "table.csv"
    pd.testing.assert_frame_equal(pd.read_csv(slurm), pd.read_csv(local), check_exact=True)
    assert slurm.read_bytes() == local.read_bytes()
