"""The coarse pipeline smoke test of `make test-fast`: a dry run of the whole DAG in a copy of the
repository (no results) parses the Snakefile, validates config/config.yaml against its schema and
resolves every rule's inputs, without running a job. The pipeline itself runs in tests/test_pipeline.py
(marked `pipeline`, `make test` only)."""

from __future__ import annotations

import re

from repo_copy import copy_repo, dry_run_jobs

# Rules that `rule all` does not reach: targets of their own.
TARGET_ONLY = {"sweeps"}


def test_dry_run_schedules_every_rule(tmp_path):
    repo = copy_repo(tmp_path / "repo")
    scheduled = [job["rule"] for job in dry_run_jobs(repo, "--cores", "1")]
    defined = {
        m[1]
        for source in [repo / "Snakefile", *sorted((repo / "rules").glob("*.smk"))]
        for m in re.finditer(r"^\s*(?:rule|checkpoint)\s+(\w+)\s*:", source.read_text(), re.MULTILINE)
    }
    assert "all" in defined and TARGET_ONLY <= defined
    assert set(scheduled) == defined - TARGET_ONLY
    assert scheduled.count("all") == 1
