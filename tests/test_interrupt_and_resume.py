"""Interruption (issue 15): Ctrl-C stops a sweep chunk at once without writing it or counting the
interrupt as a failed point; a Snakemake run killed hard (SIGKILL to its process group) leaves its
lock behind, and rerunning the same command removes it (no other Snakemake runs there) and resumes,
ending with the files of an uninterrupted run; a live Snakemake keeps its lock."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import REPO
from repo_copy import copy_repo, snakemake, snakemake_command

from hydromount.workflow_lock import other_snakemake_pids, remove_stale_locks


def _locks(workdir: Path) -> list[Path]:
    folder = workdir / ".snakemake" / "locks"
    return sorted(folder.iterdir()) if folder.is_dir() else []


def test_a_live_snakemake_keeps_its_lock_and_a_dead_ones_is_removed(tmp_path):
    locks = tmp_path / ".snakemake" / "locks"
    locks.mkdir(parents=True)
    (locks / "0.input.lock").write_text("x\n")
    # A process whose command line names snakemake, in that directory: a live instance.
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)", "snakemake"], cwd=tmp_path)
    try:
        deadline = time.monotonic() + 10
        while live.pid not in other_snakemake_pids(tmp_path) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert live.pid in other_snakemake_pids(tmp_path)
        assert remove_stale_locks(tmp_path) == [] and (locks / "0.input.lock").exists()
    finally:
        live.kill()
        live.wait()
    assert remove_stale_locks(tmp_path) == [locks / "0.input.lock"] and not list(locks.iterdir())


@pytest.mark.slow
def test_ctrl_c_stops_a_chunk_at_once_and_writes_nothing(tmp_path):
    out = tmp_path / "chunks" / "0000.csv"
    progress = tmp_path / "progress" / "0000.json"
    command = [sys.executable, "-m", "hydromount", "sweep", "chunk", str(REPO / "sweeps" / "decoupler_design.yaml")]
    process = subprocess.Popen(
        [*command, "--chunk", "0", "--out", str(out), "--progress", str(progress)],
        stderr=subprocess.PIPE,
        text=True,
        # Python leaves SIGINT ignored if its parent ignored it; a terminal's Ctrl-C reaches a default handler.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None:
        try:
            if json.loads(progress.read_text())["done"] >= 1:
                break
        except (OSError, ValueError, KeyError):
            pass
        time.sleep(0.05)
    assert process.poll() is None, "the chunk ended before it could be interrupted"
    time.sleep(0.3)  # inside the second point
    process.send_signal(signal.SIGINT)
    sent = time.monotonic()
    _, err = process.communicate(timeout=60)
    stopped_s = time.monotonic() - sent
    assert process.returncode == 130, err[-2000:]
    assert stopped_s < 3, f"took {stopped_s:.1f} s to stop"
    assert "chunk 0 interrupted by SIGINT" in err and "FAILED" not in err and "Traceback" not in err, err[-2000:]
    assert not out.exists() and not list(out.parent.glob("*"))


TARGETS = (
    "results/table1_models.csv",
    "results/table3_modes_rubber.csv",
    "results/table4_modes_quasilinear.csv",
    "results/rubber_damping_inference.csv",
)


@pytest.mark.slow
@pytest.mark.pipeline
def test_a_run_killed_hard_resumes_with_the_same_command(tmp_path):
    work = copy_repo(tmp_path / "killed")
    process = subprocess.Popen(
        snakemake_command(work, *TARGETS, "--cores", "1"),
        cwd=work,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 120
        # Kill once a job has finished and the rest are still to run, with the lock held.
        while time.monotonic() < deadline and process.poll() is None:
            done = [t for t in TARGETS if (work / t).exists()]
            if done and len(done) < len(TARGETS) and _locks(work):
                break
            time.sleep(0.02)
        assert process.poll() is None, "the run ended before it could be killed"
        os.killpg(process.pid, signal.SIGKILL)
    finally:
        process.wait()
    assert _locks(work), "the killed run left no lock: nothing to test"
    resumed = snakemake(work, *TARGETS, "--cores", "1", timeout_s=300)
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert "LockException" not in resumed.stderr and "Removed the lock of an earlier run" in resumed.stderr
    assert not _locks(work)

    reference = copy_repo(tmp_path / "uninterrupted")
    clean = snakemake(reference, *TARGETS, "--cores", "1", timeout_s=300)
    assert clean.returncode == 0, clean.stderr[-3000:]
    for target in TARGETS:
        assert (work / target).read_bytes() == (reference / target).read_bytes(), target
