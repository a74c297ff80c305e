"""Issue 16, "Your own vehicle": every mount on a car that is not the paper's (params/suv_half.yaml).

The nominal amplitude of the approximate mount when the deflection grows with it, records that
do not hold whole periods at the sample rate, and the non-linear mounts in the linear commands
through their quasi-linear estimate."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from conftest import PARAMS, QUASI_LINEAR_FILE, RUBBER_FILE, VEHICLE_FILE

from hydromount.analysis.transient import HarmonicForce
from hydromount.cli import EXIT_BAD_INPUT, main
from hydromount.params import load_mount, load_vehicle

SUV = PARAMS / "suv_half.yaml"
SUV_MOUNTS = {kind: PARAMS / f"suv_mount_{kind}.yaml" for kind in ("rubber", "quasilinear", "fluid", "approximate")}


def _deflection_pp_m(vehicle, spec, force, amplitude_pp_m):
    """G(X) of the nominal-amplitude fixed point, computed here from the coupled linear network."""
    from hydromount.analysis.frf import receptance
    from hydromount.mounts import mount_from_spec
    from hydromount.mounts.nonlinear import LinearisedMount
    from hydromount.network import assemble

    network = assemble(vehicle, LinearisedMount(mount_from_spec(spec), coupled=True, amplitude_pp_m=amplitude_pp_m))
    h = receptance(network, [force.freq_hz], excitation=force.dof)[0, :, 0]
    slot = vehicle.mount_slot
    return 2 * force.amplitude_N * abs(h[network.index(slot.body)] - h[network.index(slot.engine)])


@pytest.mark.slow
def test_nominal_amplitude_is_found_where_the_deflection_grows_with_it():
    """On the SUV the powertrain is heavy for its mount: more b_ie, more deflection at 10 Hz (the
    bracket [0, G(0)] of the paper's vehicle holds no root there)."""
    from hydromount.studies.vehicle_spectra import nominal_mount_amplitude_pp_m

    vehicle, spec = load_vehicle(SUV), load_mount(SUV_MOUNTS["approximate"])
    force = HarmonicForce("engine", 1000.0, 10.0)
    nominal = nominal_mount_amplitude_pp_m(vehicle, spec, force)
    at_rest = _deflection_pp_m(vehicle, spec, force, 0.0)
    assert nominal > at_rest  # outside the old bracket
    assert nominal == pytest.approx(_deflection_pp_m(vehicle, spec, force, nominal), rel=1e-9)


def test_nominal_amplitude_on_the_paper_vehicle_is_still_the_fixed_point():
    from hydromount.studies.vehicle_spectra import nominal_mount_amplitude_pp_m

    vehicle, spec = load_vehicle(VEHICLE_FILE), load_mount(PARAMS / "mount_D_approximate.yaml")
    force = HarmonicForce("engine", 1000.0, 10.0)
    nominal = nominal_mount_amplitude_pp_m(vehicle, spec, force)
    assert nominal < _deflection_pp_m(vehicle, spec, force, 0.0)
    assert nominal == pytest.approx(_deflection_pp_m(vehicle, spec, force, nominal), rel=1e-9)


def test_no_nominal_amplitude_is_a_one_line_error(tmp_path, capsys, monkeypatch):
    import hydromount.studies.vehicle_spectra as vehicle_spectra

    monkeypatch.setattr(vehicle_spectra, "_NOMINAL_SEARCH_LIMIT_M", 1e-6)
    out = tmp_path / "s.csv"
    code = main(
        [
            "vehicle",
            "--vehicle",
            str(SUV),
            "--mount",
            str(SUV_MOUNTS["approximate"]),
            "--quiet",
            "--spectra-out",
            str(out),
        ]
    )
    err = capsys.readouterr().err.strip()
    assert code == EXIT_BAD_INPUT and not out.exists()
    assert len(err.splitlines()) == 1 and "no nominal amplitude" in err and "--nominal-amplitude-pp-mm" in err


@pytest.mark.parametrize(
    ("sample_rate_hz", "freq_hz", "periods", "expected"),
    [
        (200.0, 10.0, 20, (20, 400)),
        (1000.0, 30.0, 20, (21, 700)),
        (155.0, 10.0, 20, (20, 310)),
        (1000.0, 7.0, 5, (7, 1000)),
    ],
)
def test_harmonic_window_holds_whole_periods_and_whole_samples(sample_rate_hz, freq_hz, periods, expected):
    from hydromount.studies.vehicle_spectra import harmonic_window

    assert harmonic_window(sample_rate_hz, freq_hz, periods) == expected


@pytest.mark.slow
def test_vehicle_at_30_hz_sampled_at_1000_hz_reads_the_linear_steady_state(tmp_path):
    """A rubber mount is linear: the fundamental in the harmonics table is |A(f)| F exactly."""
    from hydromount.analysis.frf import frf
    from hydromount.model import load_network

    harmonics = tmp_path / "h.csv"
    arguments = ["vehicle", "--vehicle", str(VEHICLE_FILE), "--mount", str(RUBBER_FILE), "--quiet"]
    arguments += ["--force-freq-hz", "30", "--sample-rate-hz", "1000", "--spectra-out", str(tmp_path / "s.csv")]
    assert main([*arguments, "--harmonics-out", str(harmonics)]) == 0
    table = pd.read_csv(harmonics)
    row = table[(table["dof"] == "engine") & (table["quantity"] == "acceleration") & (table["order"] == 1)]
    accelerance = frf(load_network(VEHICLE_FILE, RUBBER_FILE), np.array([30.0]), "engine", "engine", "accelerance")
    assert float(row["amplitude"].iloc[0]) == pytest.approx(1000.0 * abs(accelerance[0]), rel=1e-3)


# ---- non-linear mounts in frf and spectra --------------------------------------------------------


def test_frf_of_a_non_linear_mount_needs_the_linearisation_option(tmp_path, capsys):
    out = tmp_path / "f.csv"
    code = main(
        ["frf", "--vehicle", str(VEHICLE_FILE), "--mount", f"f={PARAMS / 'mount_D_fluid.yaml'}", "--out", str(out)]
    )
    err = capsys.readouterr().err.strip()
    assert code == EXIT_BAD_INPUT and not out.exists()
    assert len(err.splitlines()) == 1 and "--linearise-at-pp-mm" in err and "mount_D_fluid.yaml" in err


def test_the_linearisation_option_without_a_non_linear_mount_is_an_error(tmp_path, capsys):
    out = tmp_path / "f.csv"
    arguments = ["frf", "--vehicle", str(VEHICLE_FILE), "--mount", f"q={QUASI_LINEAR_FILE}", "--out", str(out)]
    assert main([*arguments, "--linearise-at-pp-mm", "2"]) == EXIT_BAD_INPUT and not out.exists()
    assert "only for a fluid or approximate mount" in capsys.readouterr().err


@pytest.mark.slow
def test_frf_of_the_fluid_mount_at_2_mm_is_close_to_mount_d(tmp_path, capsys):
    """The fluid model was calibrated so that its estimate at 2 mm is mount D (A11): the FRF through
    the estimate must be near the quasi-linear mount D's, and the estimate is printed."""
    out = tmp_path / "f.csv"
    arguments = ["frf", "--vehicle", str(VEHICLE_FILE), "--mount", f"fluid={PARAMS / 'mount_D_fluid.yaml'}"]
    arguments += ["--mount", f"d={QUASI_LINEAR_FILE}", "--linearise-at-pp-mm", "2", "--out", str(out)]
    assert main(arguments) == 0
    printed = capsys.readouterr().out
    assert "fluid: quasi-linear estimate" in printed and "k_1 = 344" in printed
    table = pd.read_csv(out).pivot_table(index="freq_hz", columns="mount", values="mag_db")
    assert (table["fluid"] - table["d"]).abs().max() < 3.0
    assert (table["fluid"] - table["d"]).abs().max() > 0.0


# ---- the example SUV through every command ----------------------------------------------------


def _suv_commands(out):
    """Every command a user with their own car runs, in an order where each reads what it needs."""
    v = ["--vehicle", str(SUV)]
    m = {kind: str(path) for kind, path in SUV_MOUNTS.items()}
    short = ["--duration-s", "4", "--quiet"]
    commands = [["check", *v, "--mount", m[kind]] for kind in m]
    commands += [
        ["modal", *v, "--mount", m["rubber"], "--out", f"{out}/m_r.csv", "--shapes", f"{out}/s_r.csv"],
        ["modal", *v, "--mount", m["quasilinear"], "--out", f"{out}/m_q.csv"],
        [
            "table1",
            *v,
            *[f"--mount={k}={m[f]}" for k, f in (("rubber", "rubber"), ("quasi_linear", "quasilinear"))],
            f"--mount=fluid={m['fluid']}",
            f"--mount=approximate={m['approximate']}",
            "--out",
            f"{out}/t1.csv",
        ],
        ["rubber-damping", *v, "--mount", m["rubber"], "--out", f"{out}/rd.csv"],
        [
            "modeshape-figure",
            *v,
            "--mount",
            m["rubber"],
            "--shapes",
            f"{out}/s_r.csv",
            "--mode",
            "Engine bounce",
            "--out",
            f"{out}/ms.png",
        ],
        [
            "stiffness",
            "--mount",
            m["approximate"],
            "--amplitude-pp-mm",
            "2",
            "--freq-step-hz",
            "7",
            "--out",
            f"{out}/k_a.csv",
        ],
        ["stiffness", "--mount", m["quasilinear"], "--amplitude-pp-mm", "2", "--out", f"{out}/k_q.csv"],
        ["waveform", "--mount", m["fluid"], "--freq-hz", "10", "--amplitude-pp-mm", "2", "--out", f"{out}/w.csv"],
        ["estimate", "--stiffness", f"{out}/k_q.csv", "--out", f"{out}/e.csv"],
        ["plot-stiffness", "--stiffness", f"{out}/k_a.csv", "--out", f"{out}/k.png"],
        ["plot-waveforms", "--waveforms", f"{out}/w.csv", "--out", f"{out}/w.png"],
        [
            "frf",
            *v,
            "--mount",
            f"r={m['rubber']}",
            "--mount",
            f"q={m['quasilinear']}",
            "--mount",
            f"a={m['approximate']}",
            "--linearise-at-pp-mm",
            "2",
            "--freq-step-hz",
            "0.5",
            "--out",
            f"{out}/frf.csv",
        ],
        [
            "spectra",
            *v,
            "--mount",
            f"r={m['rubber']}",
            "--mount",
            f"q={m['quasilinear']}",
            "--duration-s",
            "4",
            "--out",
            f"{out}/sp.csv",
        ],
        ["plot-frf", "--frf", f"{out}/frf.csv", "--out", f"{out}/frf.png"],
        ["plot-spectra", "--spectra", f"{out}/sp.csv", "--out", f"{out}/sp.png"],
    ]
    for kind in m:
        commands.append(
            [
                "vehicle",
                *v,
                "--mount",
                m[kind],
                "--label",
                kind,
                *short,
                "--spectra-out",
                f"{out}/v_{kind}.csv",
                "--time-out",
                f"{out}/t_{kind}.csv",
            ]
        )
    commands += [
        ["concat", "--out", f"{out}/v.csv", *[f"{out}/v_{kind}.csv" for kind in m]],
        ["concat", "--out", f"{out}/t.csv", f"{out}/t_rubber.csv", f"{out}/t_approximate.csv"],
        ["plot-vehicle", "--spectra", f"{out}/v.csv", "--models", ",".join(m), "--out", f"{out}/v.png"],
        [
            "plot-transmitted-force",
            "--time",
            f"{out}/t.csv",
            "--spectra",
            f"{out}/v.csv",
            "--models",
            "rubber,approximate",
            "--out",
            f"{out}/tf.png",
        ],
    ]
    return commands


@pytest.mark.slow
def test_the_example_suv_runs_through_every_command(tmp_path, capsys):
    """No Traceback (main() would raise) and exit 0 for every command; the SUV's own modes are named."""
    for command in _suv_commands(tmp_path):
        assert main(command) == 0, (command, capsys.readouterr().err)
    modes = pd.read_csv(tmp_path / "m_q.csv")
    assert {"Coupled mode I (in phase)", "Coupled mode II (out of phase)", "Vehicle pitch"} <= set(modes["mode"])
    assert not modes["mode"].str.startswith("Mode ").any()
    # The design of params/suv_half.yaml: a powertrain soft on its mounts, bouncing near 7 Hz.
    rubber = pd.read_csv(tmp_path / "m_r.csv").set_index("mode")
    assert 6.5 < rubber.loc["Engine bounce", "fn_hz"] < 7.5


def test_the_suv_with_a_non_linear_mount_in_a_linear_command_is_a_one_line_error(tmp_path, capsys):
    out = tmp_path / "m.csv"
    assert main(["modal", "--vehicle", str(SUV), "--mount", str(SUV_MOUNTS["fluid"]), "--out", str(out)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1 and not out.exists()
