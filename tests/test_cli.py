"""The command's surface: --help everywhere, clear errors for bad options and missing inputs."""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import QUASI_LINEAR_FILE, REPO, RUBBER_FILE, VEHICLE_FILE

from hydromount.cli import EXIT_BAD_INPUT, build_parser, main

SUBCOMMANDS = sorted(build_parser()._subparsers._group_actions[0].choices)


def test_subcommands_exist():
    assert {"modal", "check", "table1", "rubber-damping", "modeshape-figure", "replicate"} <= set(SUBCOMMANDS)


@pytest.mark.parametrize("command", [[], *([c] for c in SUBCOMMANDS)])
def test_help_on_every_subcommand(command, capsys):
    with pytest.raises(SystemExit) as exit_info:
        main([*command, "--help"])
    assert exit_info.value.code == 0
    assert "usage: hydromount" in capsys.readouterr().out


def test_installed_console_script_runs():
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "hydromount",
            "check",
            "--vehicle",
            str(VEHICLE_FILE),
            "--mount",
            str(QUASI_LINEAR_FILE),
        ],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert result.returncode == 0, result.stderr
    assert "7 DOF" in result.stdout and "inertia_track" in result.stdout


def test_unknown_mode_in_figure_is_a_clear_error(tmp_path, capsys):
    shapes = tmp_path / "shapes.csv"
    assert (
        main(
            [
                "modal",
                "--vehicle",
                str(VEHICLE_FILE),
                "--mount",
                str(RUBBER_FILE),
                "--out",
                str(tmp_path / "m.csv"),
                "--shapes",
                str(shapes),
            ]
        )
        == 0
    )
    out = tmp_path / "fig.png"
    code = main(
        [
            "modeshape-figure",
            "--vehicle",
            str(VEHICLE_FILE),
            "--mount",
            str(RUBBER_FILE),
            "--shapes",
            str(shapes),
            "--mode",
            "Coupled mode I (in phase)",
            "--out",
            str(out),
        ]
    )
    err = capsys.readouterr().err
    assert code == EXIT_BAD_INPUT and "Coupled mode I" in err and str(shapes) in err and not out.exists()


def test_missing_result_file_is_a_clear_error(tmp_path, capsys):
    out = tmp_path / "rep.csv"
    code = main(["replicate", "--result", f"table3_modes_rubber={tmp_path / 'none.csv'}", "--out", str(out)])
    assert code == EXIT_BAD_INPUT and "none.csv" in capsys.readouterr().err and not out.exists()


def test_rubber_damping_refuses_a_hydraulic_mount(tmp_path, capsys):
    out = tmp_path / "b.csv"
    code = main(
        ["rubber-damping", "--vehicle", str(VEHICLE_FILE), "--mount", str(QUASI_LINEAR_FILE), "--out", str(out)]
    )
    assert code == EXIT_BAD_INPUT and "rubber" in capsys.readouterr().err and not out.exists()
