"""Snakemake's lock left behind by a run that was killed hard (SIGKILL, a lost terminal, a crash):
Snakemake removes its lock files only when it exits normally, so the next `make all` failed with a
LockException until someone ran `snakemake --unlock` by hand.

The Snakefile calls :func:`remove_stale_locks` in Snakemake's main process before Snakemake locks
the directory: the lock files are removed only when no other Snakemake process is alive with this
working directory (read from /proc: Linux, as the pipeline's tests and SLURM nodes are). A running
instance keeps its lock, and a second one started beside it still stops with Snakemake's own error.
Jobs run on cluster nodes never get here (they are not the main process). Light: standard library only.
"""

from __future__ import annotations

import os
from pathlib import Path


def _ancestors(pid: int) -> set[int]:
    """``pid`` and its parents up to init (make, the shell, this Snakemake)."""
    found = set()
    while pid > 1 and pid not in found:
        found.add(pid)
        try:
            stat = Path(f"/proc/{pid}/stat").read_text()
        except OSError:
            break
        pid = int(stat.rsplit(")", 1)[1].split()[1])  # the field after the command name is ppid
    return found


def other_snakemake_pids(workdir: Path) -> list[int]:
    """Processes other than this one and its ancestors that run Snakemake in ``workdir``."""
    workdir = workdir.resolve()
    mine = _ancestors(os.getpid())
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) in mine:
            continue
        try:
            argv = (entry / "cmdline").read_bytes().split(b"\0")
            cwd = Path(os.readlink(entry / "cwd"))
        except OSError:
            continue  # gone, or not ours to read
        if cwd == workdir and any(b"snakemake" in part for part in argv):
            found.append(int(entry.name))
    return found


def remove_stale_locks(workdir: Path | str) -> list[Path]:
    """Remove ``workdir``'s Snakemake lock files if no other Snakemake runs there; the removed files."""
    workdir = Path(workdir)
    locks = workdir / ".snakemake" / "locks"
    if not Path("/proc/self").exists() or not locks.is_dir():
        return []
    files = sorted(p for p in locks.iterdir() if p.is_file())
    if not files or other_snakemake_pids(workdir):
        return []
    for path in files:
        path.unlink(missing_ok=True)
    return files
