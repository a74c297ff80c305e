"""A bad pipeline config stops Snakemake before any job runs, with a message that names the key:
config/config.schema.yaml checks each key, and the Fig. 10 labels are checked against the models
(rules/common.smk)."""

from __future__ import annotations

import pytest
from conftest import REPO
from repo_copy import snakemake

BAD_CONFIGS = {
    "solver": ("solvers: {rig: fast, vehicle: compiled}\n", ["'fast' is not one of", "solvers", "rig"]),
    "window": ("fig9: {window: flat}\n", ["'flat' is not one of", "fig9", "window"]),
    "fig10 label": ("fig10: {figure_models: [quasi_linear, fluid_stiff]}\n", ["config fig10", "'fluid_stiff'"]),
}


@pytest.mark.slow
@pytest.mark.parametrize("override, expected", BAD_CONFIGS.values(), ids=BAD_CONFIGS)
def test_bad_config_names_the_key(tmp_path, override, expected):
    config = tmp_path / "bad.yaml"
    config.write_text(override)
    run = snakemake(REPO, "--dry-run", "--quiet", "--configfile", str(config))
    message = run.stdout + run.stderr
    assert run.returncode != 0
    assert all(text in message for text in expected), message[-3000:]
