"""End to end: the second example study (config/study_suv.yaml: the example SUV with its rubber,
quasi-linear and fluid mounts, reduced grids) runs through the pipeline and its report, runs only the
studies those mounts allow, scores nothing against the paper, and names the SUV's files (issue 16)."""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest
import yaml
from repo_copy import build_once, dry_run_jobs, files, snakemake

pytestmark = [pytest.mark.pipeline, pytest.mark.slow, pytest.mark.xdist_group("own_study")]

STUDY = ("--configfile", "config/study_suv.yaml")


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> Path:
    """The SUV study built once per run, for both workers (:func:`repo_copy.build_once`)."""

    def build(workdir: Path) -> str:
        run = snakemake(workdir, "--cores", "2", *STUDY, timeout_s=900)
        if run.returncode != 0:
            return run.stderr[-4000:]
        report = snakemake(workdir, "--cores", "1", "--report", "results/report.html", *STUDY)
        if report.returncode != 0 or "ERROR/" in report.stderr:
            return report.stderr[-4000:]
        return ""

    return build_once(tmp_path_factory, "own_study", build)


@pytest.fixture(scope="module")
def jobs(study):
    return dry_run_jobs(study, *STUDY)


@pytest.fixture(scope="module")
def names(study):
    config = yaml.safe_load((study / "config" / "study_suv.yaml").read_text())
    return {
        key: yaml.safe_load((study / path).read_text())["name"]
        for key, path in {"vehicle": config["vehicle"], **config["mounts"]}.items()
    }


def test_it_runs_without_a_traceback(study):
    logs = sorted((study / "logs").glob("**/*.log"))
    assert logs
    assert not [log.name for log in logs if "Traceback" in log.read_text()]


def test_only_the_allowed_studies_are_built(study, jobs):
    (everything,) = [job for job in jobs if job["rule"] == "all"]
    targets = set(files(everything, "input"))
    assert targets and all((study / target).is_file() for target in targets)
    # every file in results/ and figures/ is an output of a job of the study's DAG
    outputs = {path for job in jobs for path in files(job, "output")}
    built = {
        str(path.relative_to(study))
        for folder in ("results", "figures")
        for path in (study / folder).rglob("*")
        if path.is_file() and path.name != "report.html"
    }
    assert built <= outputs, built - outputs
    # the studies that need a mount the SUV study does not give, or the paper's inputs, are skipped
    skipped = {
        "results/replication.csv",  # the paper's inputs only
        "results/rubber_damping_inference.csv",  # infers b_r from the paper's Table 3
        "results/fig7_waveforms.csv",  # needs the approximate mount
        "figures/fig8_model_difference.png",  # approximate minus fluid
        "results/mount_D_dynamic_stiffness.csv",  # no direct-inversion mount
    }
    assert not [path for path in skipped if (study / path).exists()]
    assert not (study / "results" / "sweeps").exists()
    assert {job["rule"] for job in jobs} >= {"modal_rubber", "modal_quasilinear", "fig8_sweep", "vehicle_response"}
    table1 = pd.read_csv(study / "results" / "table1_models.csv").set_index("mount_kind")
    assert table1.loc["approximate", "status"] == "no mount given"
    assert (table1.drop(index="approximate")["status"] == "built").all()


def test_nothing_is_scored_against_the_paper(study):
    html = (study / "results" / "report.html").read_text(errors="replace")
    assert "Paper vs replication" not in html
    assert "mount D" not in html


def test_captions_and_titles_name_the_suv_files(study, jobs, names):
    html = (study / "results" / "report.html").read_text(errors="replace")
    for name in names.values():
        assert name in html, name
    assert "params/suv_half.yaml" in html and "params/suv_mount_fluid.yaml" in html
    titles = [title for job in jobs for title in re.findall(r"--title '([^']*)'", job.get("shell", ""))]
    assert len(titles) >= 8
    assert all(names["vehicle"] in title or "Rig dynamic stiffness" in title for title in titles), titles
    assert not [title for title in titles if "Fig. " in title or "mount D" in title]
