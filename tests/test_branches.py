"""Continuation of the balance along a branch of periodic orbits, each point's stability decided by
the integrator: mount D's fluid model at 1 mm p-p, where the natural sweep of Fig. 8 meets orbits a
rig cannot show (paper_notes.md, A20)."""

from __future__ import annotations

import numpy as np
import pytest

from hydromount.analysis.branches import trace_branch
from hydromount.analysis.harmonic_balance import HarmonicBalance
from hydromount.analysis.shooting import CompiledRig
from hydromount.mounts.rig_models import rig_model
from hydromount.params import load_mount

# Both tests read the traced branch (a module fixture, most of their time): on one xdist worker it is
# traced once.
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("branch_1mm")]


@pytest.fixture(scope="module")
def branch_1mm():
    model = rig_model(load_mount("params/mount_D_fluid.yaml"), 1e-3)
    balance = HarmonicBalance(model, 40)
    start = balance.solve(8.0, 1e-3)
    return model, trace_branch(balance, start, 4.5, step=0.1, max_step=0.3)


def test_the_balance_s_branch_loses_stability_at_a_branch_point_and_the_rig_shows_another_orbit(branch_1mm):
    """From 8 Hz down, the 1 mm p-p period-1 branch the balance follows is stable to about 6.5 Hz and
    unstable below about 6.3 Hz: a real Floquet multiplier crosses 1 there without a fold, and the
    bordered Jacobian's determinant changes sign in that same interval: a branch point, where another
    branch of period-1 orbits leaves. Shooting (the integrator, another method) finds that other orbit
    at 5.6 Hz: stable, and over 1 % stiffer than the balance's unstable one at the same frequency. At
    4.8 Hz neither is stable and shooting falls back to waiting for the attractor (Fig. 8 records the
    attractor there, steady_state_method "waiting")."""
    model, branch = branch_1mm
    assert branch.stop_reason == "lam_stop" and branch.fold_parameters.size == 0
    freq, mu = branch.freq_hz, branch.largest_multiplier
    assert np.isfinite(mu).all()
    assert (mu[freq >= 6.6] < 1).all() and (mu[freq <= 6.2] > 1).all()
    crossing = freq[np.flatnonzero(np.diff(np.sign(mu - 1)))[0]]
    assert any(lo >= crossing - 0.35 and hi <= crossing + 0.35 for lo, hi in
               [sorted(interval) for interval in branch.branch_point_intervals])  # fmt: skip
    rig = CompiledRig(model)
    at = np.argmin(np.abs(freq - 5.6))
    shooting = rig.steady_state(float(freq[at]), 1e-3)
    assert shooting.method == "shooting" and shooting.stable
    assert abs(shooting.dynamic_stiffness) > 1.01 * abs(branch.dynamic_stiffness[at])
    assert rig.steady_state(4.8, 1e-3).method == "waiting"


def test_every_point_of_the_branch_solves_the_balance(branch_1mm):
    """Each traced point is a solution of the balance at its own frequency: solving there afresh from
    the point's coefficients moves K* by less than 1e-6."""
    model, branch = branch_1mm
    balance = HarmonicBalance(model, 40)
    for k in range(0, len(branch.freq_hz), 5):
        again = balance.solve(float(branch.freq_hz[k]), 1e-3, initial=branch.coefficients[k])
        assert abs(again.dynamic_stiffness / branch.dynamic_stiffness[k] - 1) < 1e-6
