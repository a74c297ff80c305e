"""Write notebooks/modal_results.ipynb (run it after editing this file; the notebook is committed)."""

from pathlib import Path

import nbformat as nbf

nb = nbf.v4.new_notebook()
md, code = nbf.v4.new_markdown_cell, nbf.v4.new_code_cell
nb.cells = [
    md("""# Modal study: Tables 3 and 4, Figs. 2 and 3

He & Singh (2007), half-vehicle with the rubber mount (6 DOF) and with the quasi-linear hydraulic
mount D (7 DOF). This notebook reads what `make all` (Snakemake) wrote to `results/` and
`figures/`, sets it beside the paper's printed values (`data/paper_results.yaml`), and shows how to
use the library on a changed vehicle. Run `make all` first."""),
    code("""import os
from pathlib import Path

import pandas as pd
from IPython.display import Image, display

from hydromount.paper import paper_results

RESULTS = Path(os.environ.get("HYDROMOUNT_RESULTS", "../results"))
FIGURES = Path(os.environ.get("HYDROMOUNT_FIGURES", "../figures"))
PARAMS = Path(os.environ.get("HYDROMOUNT_PARAMS", "../params"))
paper = paper_results()"""),
    md(
        "## Table 3: rubber mount (6 DOF)\n"
        "Replicated natural frequency and damping ratio beside the printed ones; modes are matched by label."
    ),
    code("""def side_by_side(result_file, study):
    replicated = pd.read_csv(RESULTS / result_file)
    printed = pd.DataFrame(paper[study]["modes"])
    merged = printed.merge(replicated[["mode", "fn_hz", "zeta_pct"]], on="mode", suffixes=("_paper", ""))
    merged["d_fn_hz"] = merged["fn_hz"] - merged["fn_hz_paper"]
    merged["d_zeta_pct"] = merged["zeta_pct"] - merged["zeta_pct_paper"]
    return merged.round(3)

side_by_side("table3_modes_rubber.csv", "table3_modes_rubber")"""),
    md("## Table 4: quasi-linear hydraulic mount D (7 DOF)"),
    code("""side_by_side("table4_modes_quasilinear.csv", "table4_modes_quasilinear")"""),
    md(
        "## The inferred rubber damping b_r\n"
        "Table 2 omits b_r; this is the interval of b_r that reproduces Table 3's damping ratios."
    ),
    code("""pd.read_csv(RESULTS / "rubber_damping_inference.csv").round(2)"""),
    md("## Figs. 2 and 3: mode shapes"),
    code("""display(Image(filename=str(FIGURES / "fig2_engine_bounce_mode.png")))
display(Image(filename=str(FIGURES / "fig3_coupled_modes.png")))"""),
    md("## Paper vs replication"),
    code("""replication = pd.read_csv(RESULTS / "replication.csv")
evaluated = replication[replication["within_tolerance"].notna()]
print(f"{int(evaluated['within_tolerance'].astype(bool).sum())} of {len(evaluated)} evaluated rows within tolerance; "
      f"{len(replication) - len(evaluated)} rows belong to models not built yet")
replication"""),
    md("""## Using the library on your own vehicle

The same functions the pipeline uses work on any parameter file. Here the engine is made 40 % heavier
in memory (a copy of the validated spec); the engine bounce mode follows it and keeps its label."""),
    code("""from hydromount.mounts import mount_from_spec
from hydromount.network import assemble
from hydromount.params import load_mount, load_vehicle
from hydromount.studies.modal_tables import modal_table

vehicle = load_vehicle(PARAMS / "vehicle_half.yaml")
heavy_engine = vehicle.masses["engine"].model_copy(update={"mass": 1.4 * vehicle.masses["engine"].mass})
heavier = vehicle.model_copy(update={"masses": {**vehicle.masses, "engine": heavy_engine}})
mount = mount_from_spec(load_mount(PARAMS / "mount_rubber.yaml"))
modal_table(assemble(heavier, mount))[["index", "mode", "fn_hz", "zeta_pct", "dominant_dof"]].round(3)"""),
]
nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
nbf.write(nb, Path(__file__).resolve().parents[1] / "notebooks" / "modal_results.ipynb")
