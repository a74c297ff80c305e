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

from hydromount.study import MOUNT_TYPES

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
    figures = re.findall(r'(?:\*\*)?\bfigure\(\s*"([^"]+)",\s*"report/([^"]+)"', rules)
    assert len(figures) >= 12
    for stem, caption in figures:
        expected = Path(stem).name.replace("{sweep}", "decoupler_design") + ".pdf"
        assert expected in FILE_LINK.findall(rendered(REPORT / caption)), f"{caption} does not link {expected}"


# A study that is not the paper's (config/study_suv.yaml) gets the captions of report/study/, which
# name the study's files from the config: rendered here with every mount given and every key set.
STUDY_CONFIG = {
    "vehicle": "params/suv_half.yaml",
    "mounts": {key: f"params/own_{key}.yaml" for key in MOUNT_TYPES},
    "study_names": {"vehicle": "Own car", **{key: f"Own {key} mount" for key in MOUNT_TYPES}},
    "direct_inversion_amplitude_pp_mm": 2.0,
    "fig4": {"freq_min_hz": 1.0, "freq_max_hz": 50.0},
    "fig7": {"freq_hz": 5.0, "amplitude_pp_mm": 1.0},
    "fig8": {"amplitudes_pp_mm": [0.5, 2.0], "freq_min_hz": 2.0, "freq_max_hz": 50.0},
    "fig9": {
        "force_amplitude_n": 800.0,
        "force_freq_hz": 12.0,
        "duration_s": 6.0,
        "sample_rate_hz": 200.0,
        "window": "hann",
    },
}
STUDY_PARAMS = SimpleNamespace(figure_models="quasi_linear,fluid_fixed", other_models="fluid_free", force_models="x,y")


def rendered_study(caption: Path) -> str:
    snakemake = SimpleNamespace(config=STUDY_CONFIG, params=STUDY_PARAMS)
    text = jinja2.Template(caption.read_text(), undefined=jinja2.StrictUndefined).render(snakemake=snakemake)
    targets = sorted(set(FILE_LINK.findall(text)))
    return text + "\n\n" + "\n".join(f".. _{name}: #{name}" for name in targets) + "\n"


@pytest.mark.parametrize("caption", sorted((REPORT / "study").glob("*.rst")), ids=lambda p: p.name)
def test_study_caption_is_valid_and_names_the_files_not_the_paper(caption):
    assert (REPORT / caption.name).is_file(), f"report/study/{caption.name} replaces no caption of report/"
    text = rendered_study(caption)
    warnings = io.StringIO()
    docutils.core.publish_string(
        text, writer="null", settings_overrides={"warning_stream": warnings, "report_level": 2}
    )
    assert warnings.getvalue() == "", f"{caption.name}: {warnings.getvalue()}"
    assert "Own " in text or "suv_half.yaml" in text, caption.name
    assert "mount D" not in text and "1000 N" not in text and "Table 2" not in text, caption.name


def test_every_study_figure_caption_links_its_pdf():
    rules = "".join(path.read_text() for path in sorted((REPORT.parent / "rules").glob("*.smk")))
    figures = re.findall(r'(?:\*\*)?\bfigure\(\s*"([^"]+)",\s*"report/([^"]+)"', rules)
    for stem, caption in figures:
        if (REPORT / "study" / caption).is_file():
            expected = Path(stem).name + ".pdf"
            assert expected in FILE_LINK.findall(rendered_study(REPORT / "study" / caption)), caption
