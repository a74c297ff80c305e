"""Kill and resume: a sweep run by Snakemake whose chunk job is killed mid-way leaves no chunk file
for that job, reports its progress, and completes on the next `snakemake` by computing only the
missing chunks, with the same table as an uninterrupted run."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from repo_copy import copy_repo, snakemake, snakemake_command

from hydromount.io import write_csv
from hydromount.sweeps.chunks import read_chunk, run_all
from hydromount.sweeps.spec import load_sweep

pytestmark = pytest.mark.pipeline

SWEEP = "tests/data/sweep_small.yaml"
CONFIG = f"sweeps=[{SWEEP}]"
DEADLINE_S = 300


def _chunk_pids(k: int) -> list[int]:
    """The processes computing chunk ``k`` (their command line names it)."""
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            argv = (entry / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if b"sweep" in argv and b"chunk" in argv and f"{k:04d}".encode() in argv:
            pids.append(int(entry.name))
    return pids


def _mid_chunk(root: Path, chunks: int) -> int | None:
    """A chunk that has finished a point but not the chunk, once another chunk is complete."""
    done = [k for k in range(chunks) if (root / "chunks" / f"{k:04d}.csv").is_file()]
    if not done:
        return None
    for k in range(chunks):
        progress = root / "progress" / f"{k:04d}.json"
        if k in done or not progress.is_file():
            continue
        try:
            record = json.loads(progress.read_text())
        except ValueError:
            continue  # being replaced
        if 1 <= record["done"] < record["total"]:
            return k
    return None


def test_a_killed_chunk_resumes_and_only_missing_chunks_are_recomputed(tmp_path):
    work = copy_repo(tmp_path / "repo")
    sweep = load_sweep(work / SWEEP)
    root = work / "results" / "sweeps" / sweep.name
    # --cores 1: one chunk at a time, so the kill lands between a finished chunk and unstarted ones.
    process = subprocess.Popen(
        snakemake_command(work, "sweeps", "--cores", "1", "--config", CONFIG),
        cwd=work,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )
    killed = None
    try:
        deadline = time.monotonic() + DEADLINE_S
        while killed is None and time.monotonic() < deadline and process.poll() is None:
            k = _mid_chunk(root, sweep.chunk_count)
            if k is not None:
                for pid in _chunk_pids(k):
                    os.kill(pid, signal.SIGKILL)
                killed = k
            time.sleep(0.02)
        output, _ = process.communicate(timeout=DEADLINE_S)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert killed is not None, "the sweep finished before a chunk could be killed mid-way:\n" + output[-3000:]
    assert process.returncode != 0, output[-3000:]
    assert "Error in rule sweep_chunk" in output, output[-3000:]

    # No partial chunk file: the killed chunk has none; every chunk file there is complete.
    assert not (root / "chunks" / f"{killed:04d}.csv").exists()
    finished = {k: (root / "chunks" / f"{k:04d}.csv") for k in range(sweep.chunk_count)}
    finished = {k: f for k, f in finished.items() if f.exists()}
    assert finished and len(finished) < sweep.chunk_count
    for k, f in finished.items():
        read_chunk(sweep, k, f)
    stamps = {k: f.stat().st_mtime_ns for k, f in finished.items()}

    # Progress of the interrupted sweep: finished chunks plus the killed chunk's finished points.
    status = subprocess.run(
        [sys.executable, "-m", "hydromount", "sweep", "status", str(work / SWEEP), "--dir", str(root)],
        capture_output=True,
        text=True,
    )
    done_points = 2 * len(finished) + 1
    assert status.returncode == 0 and f"{done_points}/{len(sweep.points)} points" in status.stdout, status.stdout

    # Resume: only the missing chunks run, the finished ones are left as they are.
    resumed = snakemake(work, "sweeps", "--cores", "1", "--config", CONFIG, timeout_s=DEADLINE_S)
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    log = resumed.stdout + resumed.stderr
    missing = sweep.chunk_count - len(finished)
    assert log.count("rule sweep_chunk:") == missing, log[-3000:]
    assert {k: f.stat().st_mtime_ns for k, f in finished.items()} == stamps

    # The same table as an uninterrupted run of every point.
    reference = run_all(load_sweep(work / SWEEP), log=lambda line: None)
    table = pd.read_csv(root / "table.csv")
    expected_path = tmp_path / "reference.csv"
    write_csv(reference, expected_path)
    pd.testing.assert_frame_equal(table, pd.read_csv(expected_path), check_exact=True)
