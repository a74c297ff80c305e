"""Every report caption is valid reStructuredText on its own (Snakemake's report renders each with
docutils; an error there is printed, not raised, and the caption shows as an error block). The
pipeline test checks the built report too; this one names the file in seconds."""

from __future__ import annotations

import io
import re
from pathlib import Path
from types import SimpleNamespace

import docutils.core
import jinja2
import pytest

REPORT = Path(__file__).resolve().parents[1] / "report"
# A link to another file of the report, "fig4_accelerance.pdf_": Snakemake appends a target for
# every file in the report (tests/test_pipeline.py checks the built report has each).
FILE_LINK = re.compile(r"(?<![\w.-])([\w.-]+\.(?:pdf|png|csv|html))_(?![\w])")


def rendered(caption: Path) -> str:
    """The caption as Snakemake hands it to docutils: Jinja first (with a stand-in ``snakemake``
    object), then the link targets of the report's files appended."""
    snakemake = SimpleNamespace(wildcards=SimpleNamespace(sweep="decoupler_design"))
    text = jinja2.Template(caption.read_text(), undefined=jinja2.StrictUndefined).render(snakemake=snakemake)
    targets = sorted(set(FILE_LINK.findall(text)))
    return text + "\n\n" + "\n".join(f".. _{name}: #{name}" for name in targets) + "\n"


@pytest.mark.parametrize("caption", sorted(REPORT.glob("*.rst")), ids=lambda p: p.name)
def test_caption_is_valid_restructured_text(caption):
    warnings = io.StringIO()
    docutils.core.publish_string(
        rendered(caption), writer="null", settings_overrides={"warning_stream": warnings, "report_level": 2}
    )
    assert warnings.getvalue() == "", f"{caption.name}: {warnings.getvalue()}"


def test_every_figure_caption_links_its_pdf():
    """A PNG's caption links the vector PDF of the same figure (the report holds both)."""
    rules = "".join(path.read_text() for path in sorted((REPORT.parent / "rules").glob("*.smk")))
    figures = re.findall(r'\*\*figure\(\s*"([^"]+)",\s*"report/([^"]+)"', rules)
    assert len(figures) >= 12
    for stem, caption in figures:
        expected = Path(stem).name.replace("{sweep}", "decoupler_design") + ".pdf"
        assert expected in FILE_LINK.findall(rendered(REPORT / caption)), f"{caption} does not link {expected}"
