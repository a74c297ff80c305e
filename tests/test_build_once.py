"""The shared build of the pipeline tests (:func:`repo_copy.build_once`): made once per run and
reused, a failure reported again without building twice."""

from __future__ import annotations

import pytest
from repo_copy import build_once


def test_a_build_is_made_once_and_a_failure_is_not_retried(tmp_path_factory, monkeypatch):
    import repo_copy

    monkeypatch.setattr(repo_copy, "copy_repo", lambda workdir: workdir.mkdir(parents=True))  # no real copy
    calls = []

    def build(workdir):
        calls.append(workdir)
        (workdir / "made").write_text("yes")
        return ""

    first = build_once(tmp_path_factory, "example_build", build)
    assert build_once(tmp_path_factory, "example_build", build) == first
    assert len(calls) == 1 and (first / "made").read_text() == "yes"

    def broken(workdir):
        calls.append(workdir)
        return "snakemake said no"

    with pytest.raises(pytest.fail.Exception, match="snakemake said no"):
        build_once(tmp_path_factory, "broken_build", broken)
    with pytest.raises(pytest.fail.Exception, match="failed \\(in another worker\\)"):
        build_once(tmp_path_factory, "broken_build", broken)
    assert len(calls) == 2
