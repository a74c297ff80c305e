"""Fig. 10: every claim of the text about it, read off a fresh run of the Fig. 10 models, against the
paper (data/paper_results.yaml); the explanations of the rows that do not replicate; convergence.

The two 20 s records (quasi-linear, fluid with fixed decoupler) are computed once per module, on one
xdist worker (the ``fig10`` group)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from conftest import PARAMS, QUASI_LINEAR_FILE, VEHICLE_FILE

from hydromount.analysis.modal import complex_modes
from hydromount.analysis.spectra import amplitude_spectrum
from hydromount.analysis.transient import HarmonicForce, steady_state_response
from hydromount.model import load_network
from hydromount.studies.claims import spectral_slope_db_per_decade, vehicle_claim_value
from hydromount.studies.modal_tables import labelled_modes
from hydromount.studies.responses import SpectrumSettings
from hydromount.studies.vehicle_spectra import MountVariant, linearised_vehicle, vehicle_tables

pytestmark = pytest.mark.xdist_group("fig10")

FLUID_FILE = PARAMS / "mount_D_fluid.yaml"
FORCE = HarmonicForce("engine", 1000.0, 10.0)
SETTINGS = SpectrumSettings()  # Fig. 9's record: 20 s at 200 Hz, end taper
FIXED = MountVariant(decoupler="fixed")


def _run(label, mount_file, variant=None, rtol=1e-8):
    variant = variant or MountVariant()
    _, spectra, harmonics = vehicle_tables(label, VEHICLE_FILE, mount_file, FORCE, SETTINGS, variant, rtol=rtol)
    return spectra[spectra["quantity"] == "acceleration"], harmonics


@pytest.fixture(scope="module")
def fig10():
    runs = [_run("quasi_linear", QUASI_LINEAR_FILE), _run("fluid_fixed", FLUID_FILE, FIXED)]
    return pd.concat([r[0] for r in runs], ignore_index=True), pd.concat([r[1] for r in runs], ignore_index=True)


def _claims(paper, kind):
    return [c for c in paper["fig10_acceleration_spectra"]["claims"] if c["kind"] == kind]


def test_resonance_claims_look_where_each_mode_moves_most(paper, quasi_linear_network):
    """Each resonance claim reads the vehicle mass with the largest amplitude in that Table 4 mode."""
    modal, labels = labelled_modes(quasi_linear_network)
    modes = dict(zip(labels, modal.modes, strict=True))
    vehicle = [k for k, node in enumerate(quasi_linear_network.nodes) if node.owner == "vehicle"]
    for claim in _claims(paper, "resonance_peak_frequency"):
        shape = np.abs(modes[claim["mode"]].shape[vehicle])
        assert quasi_linear_network.dof_names[vehicle[int(np.argmax(shape))]] == claim["select"]["dof"]
        assert modes[claim["mode"]].zeta < 0.10  # lightly damped: a peak of its own is expected


def test_super_harmonics_appear_only_in_the_non_linear_model(paper, fig10):
    """Replicated: the 20 and 30 Hz lines stand tens of dB above the quasi-linear spectrum at every
    mass, and the quasi-linear steady state has no harmonic above 1e-3 of its fundamental."""
    spectra, harmonics = fig10
    for claim in _claims(paper, "level_above_reference_min"):
        assert vehicle_claim_value(claim, spectra, harmonics) >= claim["threshold"]
    for claim in _claims(paper, "steady_harmonic_max"):
        assert vehicle_claim_value(claim, spectra, harmonics) <= claim["threshold"]


def test_slopes_agree_below_the_second_harmonic_but_not_over_the_whole_band(paper, fig10):
    """Not replicated over 1-50 Hz (the row): above 20 Hz the fluid model's floor between the lines is
    raised by intermodulation of the start-up transient with the harmonics. Below the 2nd harmonic
    (1-18 Hz) the slopes agree within 3.5 dB/decade at every mass."""
    spectra, harmonics = fig10
    (claim,) = _claims(paper, "slope_difference_max")
    assert vehicle_claim_value(claim, spectra, harmonics) > claim["threshold"]
    low = {**claim, "band_hz": [1.0, 18.0]}
    assert vehicle_claim_value(low, spectra, harmonics) < 3.5
    # Below 20 Hz both models share the same levels too (the same forced line and transient).
    for dof, curve in spectra[spectra["model"] == "quasi_linear"].groupby("dof"):
        other = spectra[(spectra["model"] == "fluid_fixed") & (spectra["dof"] == dof)]
        assert abs(spectral_slope_db_per_decade(curve, low) - spectral_slope_db_per_decade(other, low)) < 3.5


def test_resonances_of_table_4_in_the_spectra(paper, fig10):
    """Replicated for the quasi-linear model where a resonance can show at all; for the fluid model
    the vehicle bounce and body bending are there, the out-of-phase coupled mode is not."""
    spectra, harmonics = fig10
    found = {}
    for claim in _claims(paper, "resonance_peak_frequency"):
        found[(claim["select"]["model"], claim["mode"])] = vehicle_claim_value(claim, spectra, harmonics)
        value = found[(claim["select"]["model"], claim["mode"])]
        if not np.isnan(value):
            assert abs(value - claim["paper"]) <= claim["tolerance"], claim["quantity"]
    for model in ("quasi_linear", "fluid_fixed"):
        assert abs(found[(model, "Vehicle bounce")] - 1.1) < 0.1
        assert abs(found[(model, "Body bending")] - 24.1) < 1.0
        # Both wheel hops sit within 1.3 Hz of the 10 Hz forced line: no peak of their own (next test).
        assert np.isnan(found[(model, "Rear wheel hop")]) and np.isnan(found[(model, "Front wheel hop")])
    assert abs(found[("quasi_linear", "Coupled mode II (out of phase)")] - 16.6) < 0.5
    assert np.isnan(found[("fluid_fixed", "Coupled mode II (out of phase)")])


def test_wheel_hops_are_in_the_transient_but_under_the_forced_line(quasi_linear_network):
    """Explanation of the two wheel-hop rows: the transient alone (the response minus its steady
    state) peaks at the wheel hops; in the record the 10 Hz forced line's leakage covers them."""
    from hydromount.analysis.transient import exact_response

    t_s = SETTINGS.times_s()
    total = exact_response(quasi_linear_network, FORCE, t_s)
    transient = total.displacement_m - steady_state_response(quasi_linear_network, FORCE, t_s).displacement_m
    freq_hz, amplitude = amplitude_spectrum(transient, SETTINGS.sample_rate_hz, SETTINGS.window)
    for dof, fn_hz in (("rear_wheel", 8.73), ("front_wheel", 11.18)):
        k = quasi_linear_network.index(dof)
        band = (freq_hz > fn_hz - 1) & (freq_hz < fn_hz + 1)
        assert abs(freq_hz[band][np.argmax(amplitude[band, k])] - fn_hz) < 0.15


def test_the_fluid_vehicle_has_no_mode_near_16_6_hz():
    """Explanation of the coupled-mode-II row: the fluid-mount vehicle's own modes (its linearisation:
    the fluid's inertia acts relative to the body, and its laminar track resistance) have none within
    1 Hz of Table 4's 16.6 Hz, where the quasi-linear vehicle's m_ie mode is (paper_notes.md, A17)."""
    modes = complex_modes(linearised_vehicle(VEHICLE_FILE, FLUID_FILE, FIXED)).modes
    assert min(abs(m.freq_hz - 16.6) for m in modes) > 1.0
    table4 = complex_modes(load_network(VEHICLE_FILE, QUASI_LINEAR_FILE)).modes
    assert min(abs(m.freq_hz - 16.6) for m in table4) < 0.05


def test_dominant_peak_is_the_forced_line_and_for_the_fluid_model_its_second_harmonic_at_the_body(paper, fig10):
    """The quasi-linear spectra peak at 10 Hz, the forced response, amplified by the front wheel hop
    (11.2 Hz) next to it: within the 1 Hz of "around 11 Hz". In the fluid model the 2nd harmonic
    exceeds the fundamental at the front and centre body, so there the 20 Hz line dominates."""
    spectra, harmonics = fig10
    values = {c["model"]: vehicle_claim_value(c, spectra, harmonics) for c in _claims(paper, "dominant_peak_frequency")}
    assert values["quasi_linear"] == pytest.approx(10.0)
    assert values["fluid_fixed"] == pytest.approx(20.0)
    second = harmonics[(harmonics["model"] == "fluid_fixed") & (harmonics["order"] == 2)].set_index("dof")
    assert second.loc["front_body", "relative_to_fundamental"] > 1.0
    assert second.loc["engine", "relative_to_fundamental"] < 1.0


def test_time_integration_is_converged_at_the_peaks_and_the_harmonics(fig10):
    """Halving the integration tolerance changes the Fig. 10 spectra by less than 0.1 dB at the
    peaks (the forced line and the resonance peaks found) and at 20 and 30 Hz."""
    spectra, _ = fig10
    reference = spectra[spectra["model"] == "fluid_fixed"]
    halved, _ = _run("fluid_fixed", FLUID_FILE, FIXED, rtol=0.5e-8)
    for dof, curve in reference.groupby("dof"):
        other = halved[halved["dof"] == dof].set_index("freq_hz")["mag_db"]
        curve = curve.set_index("freq_hz")["mag_db"]
        checked = [10.0, 20.0, 30.0, 1.1]
        band = curve[(curve.index > 22.0) & (curve.index < 26.0)]
        checked.append(float(band.idxmax()))  # the body-bending peak
        for freq in checked:
            assert abs(other.loc[freq] - curve.loc[freq]) < 0.1, (dof, freq)
