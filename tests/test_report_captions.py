"""Every report caption is valid reStructuredText on its own (Snakemake's report renders each with
docutils; an error there is printed, not raised, and the caption shows as an error block). The
pipeline test checks the built report too; this one names the file in seconds."""

from __future__ import annotations

import io
from pathlib import Path

import docutils.core
import pytest

REPORT = Path(__file__).resolve().parents[1] / "report"


@pytest.mark.parametrize("caption", sorted(REPORT.glob("*.rst")), ids=lambda p: p.name)
def test_caption_is_valid_restructured_text(caption):
    warnings = io.StringIO()
    docutils.core.publish_string(
        caption.read_text(), writer="null", settings_overrides={"warning_stream": warnings, "report_level": 2}
    )
    assert warnings.getvalue() == "", f"{caption.name}: {warnings.getvalue()}"
