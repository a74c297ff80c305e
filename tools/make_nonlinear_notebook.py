"""Write notebooks/nonlinear_mounts.ipynb (run it after editing this file; the notebook is committed)."""

from pathlib import Path

import nbformat as nbf

nb = nbf.v4.new_notebook()
md, code = nbf.v4.new_markdown_cell, nbf.v4.new_code_cell
nb.cells = [
    md(
        """# Non-linear hydraulic mount: Fig. 7 (rig waveforms) and Fig. 8 (dynamic stiffness)

The fluid model (Eqs. 1-6) and the approximate clearance model (Eqs. 7-12) of mount D on the virtual
test rig, and the quasi-linear parameters estimated from them. The fluid parameters are built for
this replication (paper_notes.md, A11). Run `make all` first."""
    ),
    code(
        """import os
from pathlib import Path

import pandas as pd
from IPython.display import Image, display

RESULTS = Path(os.environ.get("HYDROMOUNT_RESULTS", "../results"))
FIGURES = Path(os.environ.get("HYDROMOUNT_FIGURES", "../figures"))
replication = pd.read_csv(RESULTS / "replication.csv")"""
    ),
    md("## Fig. 7: waveforms at 5 Hz, X = 1 mm (p-p)"),
    code("""display(Image(filename=str(FIGURES / "fig7_waveforms.png")))"""),
    md("## Fig. 8: dynamic stiffness, and the difference between the two models"),
    code(
        """display(Image(filename=str(FIGURES / "fig8_dynamic_stiffness.png")))
display(Image(filename=str(FIGURES / "fig8_model_difference.png")))"""
    ),
    md("Points where the rig found no periodic steady state (their K* is a 40-period average):"),
    code(
        """stiffness = pd.read_csv(RESULTS / "fig8_dynamic_stiffness.csv")
stiffness.loc[~stiffness["periodic"], ["model", "amplitude_pp_mm", "freq_hz", "magnitude_N_per_m"]]"""
    ),
    md(
        "## Quasi-linear parameters vs amplitude\n\n"
        "`identifiability` (smallest over largest singular value of the fit's Jacobian) near 0 means the "
        "data do not fix every parameter: at 0.3 mm only k_r and b_r + b_ie are estimates "
        "(paper_notes.md, A13)."
    ),
    code(
        """estimates = pd.read_csv(RESULTS / "quasi_linear_estimates.csv")
estimates.round({c: 3 for c in estimates.columns if c != "identifiability"})"""
    ),
    md("## The text's claims about Figs. 7 and 8"),
    code(
        """studies = ["fig7_waveforms", "fig8_dynamic_stiffness", "quasi_linear_estimates"]
replication[replication["study"].isin(studies)][["quantity", "paper", "replicated", "within_tolerance", "note"]]"""
    ),
]
nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
nbf.write(nb, Path(__file__).resolve().parents[1] / "notebooks" / "nonlinear_mounts.ipynb")
