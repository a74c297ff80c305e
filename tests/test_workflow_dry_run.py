"""The coarse pipeline smoke test of `make test-fast`: a dry run of the whole DAG in a copy of the
repository (no results) parses the Snakefile, validates config/config.yaml against its schema and
resolves every rule's inputs, without running a job. The pipeline itself runs in tests/test_pipeline.py
(marked `pipeline`, `make test` only)."""

from __future__ import annotations

import re

from repo_copy import copy_repo, snakemake

# Rules that `rule all` does not reach: targets of their own.
TARGET_ONLY = {"sweeps"}


def scheduled_rules(output: str) -> dict[str, int]:
    """The dry run's "Job stats" table: each rule's number of jobs."""
    table = output.split("Job stats:", 1)[1]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.MULTILINE) if m[1] != "total"}


def test_dry_run_schedules_every_rule(tmp_path):
    repo = copy_repo(tmp_path / "repo")
    run = snakemake(repo, "--cores", "1", "--dry-run", timeout_s=300)
    assert run.returncode == 0, run.stderr[-4000:]
    jobs = scheduled_rules(run.stdout + run.stderr)
    defined = {
        m[1]
        for source in [repo / "Snakefile", *sorted((repo / "rules").glob("*.smk"))]
        for m in re.finditer(r"^(?:rule|checkpoint)\s+(\w+)\s*:", source.read_text(), re.MULTILINE)
    }
    assert "all" in defined and TARGET_ONLY <= defined
    assert set(jobs) == defined - TARGET_ONLY
    assert jobs["all"] == 1
