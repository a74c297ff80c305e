"""Throughput of a sweep through Snakemake: locally on 1 and 2 cores, and through SLURM, each in a
fresh copy of the repository, measured in one run.

Per run: wall time, points per second, the chunks' own compute time (Snakemake's ``benchmark:``
files) and the scheduling overhead per chunk, defined alike for every executor as the capacity not
spent computing, ``(wall x slots - sum of chunk compute) / chunks`` (slots: the cores, or the SLURM
node's CPUs). Through SLURM also, from ``sacct``: each chunk job's wait in the queue (submit to
start) and its time inside the job beyond the rule's own (Snakemake starting on the node).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import pandas as pd
import yaml

from hydromount.sweeps.spec import Sweep

REPO = Path(__file__).resolve().parents[3]
_IGNORE = shutil.ignore_patterns(
    ".venv", ".git", ".snakemake", "logs", "benchmarks", "results", "figures", ".*_cache", ".hypothesis"
)


def slurm_profile(source: Path, directory: Path, account: str, partition: str) -> Path:
    """A copy of a SLURM profile with the account and partition replaced (the profile's resources,
    runtime and memory, are kept)."""
    profile = yaml.safe_load((source / "config.yaml").read_text())
    profile.setdefault("default-resources", {})
    profile["default-resources"].update({"slurm_account": account, "slurm_partition": partition})
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "config.yaml").write_text(yaml.safe_dump(profile, sort_keys=False))
    return directory


def _chunk_seconds(work: Path, sweep: Sweep) -> list[float]:
    """Each chunk's own wall time, from Snakemake's benchmark files."""
    seconds = []
    for k in range(sweep.chunk_count):
        table = pd.read_csv(work / "benchmarks" / "sweeps" / sweep.name / f"chunk_{k:04d}.tsv", sep="\t")
        seconds.append(float(table["s"].iloc[0]))
    return seconds


def chunk_job_ids(work: Path, sweep: Sweep) -> dict[str, int]:
    """{SLURM job id: chunk index}, from the line each chunk's log writes ("... in SLURM job N")."""
    ids = {}
    for k in range(sweep.chunk_count):
        log = (work / "logs" / "sweeps" / sweep.name / f"chunk_{k:04d}.log").read_text()
        marker = " in SLURM job "
        if marker not in log:
            raise RuntimeError(f"chunk {k} did not run in a SLURM job (its log names none)")
        ids[log.split(marker, 1)[1].split()[0]] = k
    return ids


def sacct(job_ids, fields: list[str]) -> list[list[str]]:
    """The accounting's ``fields`` of each job (allocations only, ``sacct -X``), one list per job."""
    out = subprocess.run(
        ["sacct", "-X", "-n", "-P", "-j", ",".join(job_ids), f"--format={','.join(fields)}"],
        capture_output=True,
        text=True,
        check=True,
        timeout=60,
    ).stdout
    return [line.split("|") for line in out.strip().splitlines()]


def _slurm_jobs(work: Path, sweep: Sweep) -> pd.DataFrame:
    """sacct's submit, start and end of each chunk's SLURM job (the ids the chunk logs name)."""
    ids = chunk_job_ids(work, sweep)
    rows = []
    for job, state, submit, start, end in sacct(ids, ["JobIDRaw", "State", "Submit", "Start", "End"]):
        rows.append(
            {
                "chunk": ids[job],
                "job_id": job,
                "state": state,
                "submit": pd.Timestamp(submit),
                "start": pd.Timestamp(start),
                "end": pd.Timestamp(end),
            }
        )
    return pd.DataFrame(rows).sort_values("chunk")


def run_sweep(
    sweep_file: Path,
    work: Path,
    args: list[str],
    timeout_s: float,
) -> float:
    """Run `snakemake sweeps` for ``sweep_file`` in ``work`` (a fresh copy); its wall time [s]."""
    shutil.copytree(REPO, work, ignore=_IGNORE)
    relative = Path(sweep_file).resolve().relative_to(REPO)
    command = [sys.executable, "-m", "snakemake", "sweeps", "--config", f"sweeps=[{relative}]", *args]
    start = time.perf_counter()
    done = subprocess.run(command, cwd=work, capture_output=True, text=True, timeout=timeout_s)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"snakemake {' '.join(args)} failed:\n{done.stderr[-3000:]}")
    return seconds


def sweep_benchmark(
    sweep: Sweep,
    cores: tuple[int, ...] = (1, 2),
    slurm: dict | None = None,
    say: Callable[[str], None] = print,
    timeout_s: float = 1800.0,
) -> pd.DataFrame:
    """One row per run: executor, slots, wall_s, points_per_s, compute_s (sum over chunks),
    overhead_per_chunk_s; through SLURM also queue_wait_per_chunk_s and in_job_overhead_per_chunk_s.
    ``slurm``: {"profile": Path, "account": str, "partition": str, "cpus": int, "args": [...]}."""
    points, chunks = len(sweep.points), sweep.chunk_count
    say(f"sweep {sweep.name}: {points} points in {chunks} chunks of up to {sweep.spec.chunk_size}")
    runs = [("local", n, ["--cores", str(n)]) for n in cores]
    rows = []
    with tempfile.TemporaryDirectory(prefix="hydromount-sweep-bench-") as tmp:
        if slurm:
            profile = slurm_profile(Path(slurm["profile"]), Path(tmp) / "profile", slurm["account"], slurm["partition"])
            runs.append(("slurm", int(slurm["cpus"]), ["--profile", str(profile), *slurm.get("args", [])]))
        for executor, slots, args in runs:
            work = Path(tmp) / f"{executor}-{slots}"
            wall = run_sweep(sweep.path, work, args, timeout_s)
            compute = _chunk_seconds(work, sweep)
            row = {
                "executor": executor,
                "slots": slots,
                "points": points,
                "chunks": chunks,
                "wall_s": wall,
                "points_per_s": points / wall,
                "compute_s": sum(compute),
                "overhead_per_chunk_s": (wall * min(slots, chunks) - sum(compute)) / chunks,
            }
            if executor == "slurm":
                jobs = _slurm_jobs(work, sweep)
                if not (jobs["state"] == "COMPLETED").all():
                    raise RuntimeError(f"SLURM jobs not completed:\n{jobs}")
                elapsed = (jobs["end"] - jobs["start"]).dt.total_seconds().to_numpy()
                row["queue_wait_per_chunk_s"] = (jobs["start"] - jobs["submit"]).dt.total_seconds().mean()
                row["in_job_overhead_per_chunk_s"] = float((elapsed - compute).mean())
            rows.append(row)
            say(
                f"  {executor:5s} {slots} slot(s): {wall:6.1f} s, {points / wall:6.3g} points/s, "
                f"overhead {row['overhead_per_chunk_s']:.2f} s per chunk"
            )
    return pd.DataFrame(rows)


def slurm_available() -> bool:
    """A SLURM controller answers (``scontrol ping``)."""
    if shutil.which("scontrol") is None:
        return False
    try:
        done = subprocess.run(["scontrol", "ping"], capture_output=True, text=True, timeout=10, env=os.environ)
    except subprocess.TimeoutExpired:
        return False
    return done.returncode == 0 and "UP" in done.stdout
