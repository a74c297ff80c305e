"""The ``hydromount`` command. Every Snakefile rule calls one of its subcommands.

Exit codes: 0 success; 2 bad input (a parameter file, an option, a missing result file), with one
line per problem on stderr naming the file, the key and what is wrong, and no output written.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hydromount.params import ParameterErrors

EXIT_BAD_INPUT = 2


class UsageError(Exception):
    """A problem with the command's own inputs other than a parameter file."""


def _key_value(text: str) -> tuple[str, str]:
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"expected NAME=PATH, got {text!r}")
    name, path = text.split("=", 1)
    return name, path


def _read_csv(path: str):
    import pandas as pd

    if not Path(path).is_file():
        raise UsageError(f"{path}: no such result file")
    return pd.read_csv(path)


# ---- subcommands ----------------------------------------------------------------------------------


def cmd_modal(args) -> None:
    from hydromount.io import write_csv
    from hydromount.model import load_network
    from hydromount.studies.modal_tables import modal_table, mode_shape_table

    network = load_network(args.vehicle, args.mount)
    table = modal_table(network)
    shapes = mode_shape_table(network) if args.shapes else None
    write_csv(table, args.out)
    if shapes is not None:
        write_csv(shapes, args.shapes)


def cmd_check(args) -> None:
    from hydromount.model import load_network

    network = load_network(args.vehicle, args.mount)
    print(f"ok: {network.name}: {network.n_dof} DOF ({', '.join(network.dof_names)})")


def cmd_table1(args) -> None:
    from hydromount.io import write_csv
    from hydromount.paper import paper_study
    from hydromount.studies.table1 import table1_models

    table = table1_models(paper_study("table1_models", args.paper)["rows"], args.vehicle, dict(args.mount))
    write_csv(table, args.out)


def cmd_rubber_damping(args) -> None:
    from hydromount.io import write_csv
    from hydromount.paper import paper_study
    from hydromount.params import load_mount, load_vehicle
    from hydromount.studies.rubber_damping import infer_rubber_damping

    paper = paper_study("table3_modes_rubber", args.paper)
    mount = load_mount(args.mount)
    if mount.type != "rubber":
        raise UsageError(f"{args.mount}: type: expected a rubber mount, got {mount.type!r}")
    table = infer_rubber_damping(load_vehicle(args.vehicle), mount, paper["modes"], paper["tolerance"]["zeta_pct"])
    write_csv(table, args.out)


def cmd_modeshape_figure(args) -> None:
    from hydromount.model import load_network
    from hydromount.plots import mode_shape_figure, save_figure
    from hydromount.studies.modal_tables import element_table

    network = load_network(args.vehicle, args.mount)
    shapes = _read_csv(args.shapes)
    try:
        fig = mode_shape_figure(shapes, element_table(network), args.mode, args.title)
    except KeyError as exc:
        raise UsageError(f"{args.shapes}: {exc.args[0]}") from None
    save_figure(fig, args.out)


def cmd_replicate(args) -> None:
    from hydromount.io import write_csv
    from hydromount.paper import paper_results
    from hydromount.replication import build_replication

    results = {name: _read_csv(path) for name, path in args.result}
    write_csv(build_replication(paper_results(args.paper), results), args.out)


# ---- parser ---------------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    from hydromount.paper import PAPER_RESULTS_FILE

    parser = argparse.ArgumentParser(
        prog="hydromount",
        description="Half-vehicle with rubber and hydraulic engine mounts (He & Singh, SAE 2007).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def model_options(p):
        p.add_argument("--vehicle", required=True, help="vehicle parameter file (YAML, Table 2 layout)")
        p.add_argument("--mount", required=True, help="mount parameter file (YAML; its 'type' selects the model)")

    p = sub.add_parser(
        "modal",
        help="damped modes of a vehicle with a mount (Tables 3, 4)",
        description="Natural frequencies, damping ratios and labels of the damped modes, "
        "from the state-space eigenproblem. One row per mode.",
    )
    model_options(p)
    p.add_argument("--out", required=True, help="CSV: index,mode,fn_hz,zeta_pct,... one row per mode")
    p.add_argument("--shapes", help="also write the complex mode shapes, one row per (mode, DOF), to this CSV")
    p.set_defaults(run=cmd_modal)

    p = sub.add_parser(
        "check",
        help="validate a vehicle and a mount file and print the DOFs",
        description="Validate both parameter files; print the assembled model's DOFs.",
    )
    model_options(p)
    p.set_defaults(run=cmd_check)

    p = sub.add_parser(
        "table1",
        help="Table 1: model types with DOF counts from the assembled models",
        description="Table 1 of the paper, with each DOF count computed from the assembled network.",
    )
    p.add_argument("--vehicle", required=True, help="vehicle parameter file")
    p.add_argument(
        "--mount",
        action="append",
        type=_key_value,
        default=[],
        metavar="KIND=FILE",
        help="a mount file per model kind (rubber, quasi_linear, fluid, approximate); repeatable",
    )
    p.add_argument("--paper", default=str(PAPER_RESULTS_FILE), help="paper results file (default: %(default)s)")
    p.add_argument("--out", required=True, help="CSV output")
    p.set_defaults(run=cmd_table1)

    p = sub.add_parser(
        "rubber-damping",
        help="infer the rubber damping b_r from Table 3",
        description="The interval of b_r that reproduces Table 3's damping ratios to the "
        "printed precision, per mode and for all modes at once.",
    )
    model_options(p)
    p.add_argument("--paper", default=str(PAPER_RESULTS_FILE), help="paper results file (default: %(default)s)")
    p.add_argument("--out", required=True, help="CSV output")
    p.set_defaults(run=cmd_rubber_damping)

    p = sub.add_parser(
        "modeshape-figure",
        help="draw mode shapes on a sketch of the vehicle (Figs. 2, 3)",
        description="Draw the named modes from a mode-shape CSV (written by 'modal --shapes').",
    )
    model_options(p)
    p.add_argument("--shapes", required=True, help="mode-shape CSV from 'hydromount modal --shapes'")
    p.add_argument("--mode", action="append", required=True, help="mode label to draw; repeat for panels")
    p.add_argument("--title", default="", help="figure title")
    p.add_argument("--out", required=True, help="image file (PNG, PDF or SVG by extension)")
    p.set_defaults(run=cmd_modeshape_figure)

    p = sub.add_parser(
        "replicate",
        help="paper vs replication table",
        description="Compare every printed number with the replicated one.",
    )
    p.add_argument("--paper", default=str(PAPER_RESULTS_FILE), help="paper results file (default: %(default)s)")
    p.add_argument(
        "--result",
        action="append",
        type=_key_value,
        default=[],
        metavar="STUDY=CSV",
        help="a result table, by study name (e.g. table3_modes_rubber=results/...csv); repeatable",
    )
    p.add_argument("--out", required=True, help="CSV output")
    p.set_defaults(run=cmd_replicate)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        args.run(args)
    except ParameterErrors as exc:
        for error in exc.errors:
            print(f"error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0
