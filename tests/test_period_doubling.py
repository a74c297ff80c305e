"""Past a period doubling, shooting finds the doubled orbit a rig settles on: mount D's fluid model at
2 mm p-p, 30.5-36 Hz, where its period-1 orbit has a real multiplier below -1 (paper_notes.md, A20)."""

from __future__ import annotations

import numpy as np
import pytest

from hydromount.analysis import compiled as cc
from hydromount.analysis.rig import run_rig
from hydromount.analysis.shooting import CompiledRig
from hydromount.mounts.rig_models import rig_model
from hydromount.params import load_mount

AMPLITUDE_PP_M = 2e-3


@pytest.fixture(scope="module")
def model():
    return rig_model(load_mount("params/mount_D_fluid.yaml"), AMPLITUDE_PP_M)


def _loss_angle_deg(k: complex) -> float:
    return float(np.degrees(np.angle(k)))


@pytest.mark.slow
def test_shooting_finds_the_stable_doubled_orbit_that_the_reference_integrator_repeats(model):
    """At 33 Hz, from rest: Newton's period-1 orbit is unstable (its largest multiplier is real, below
    -1: a flip), so shooting looks along the flip's eigenvector for the 2-period orbit and finds a
    stable one. Checked by methods that share no Newton: the scipy reference integrator, started on
    it, finds it repeating after 2 periods (its own criterion) with the same K*; the compiled
    integrator waiting from rest (the reference's criterion) settles on the same orbit; and it is no
    period-1 orbit (one period on, the state is elsewhere)."""
    rig = CompiledRig(model)
    doubled = rig.steady_state(33.0, AMPLITUDE_PP_M)
    assert doubled.method == "shooting" and doubled.repeat_periods == 2 and doubled.periodic
    assert doubled.stable and doubled.largest_multiplier < 0.95
    assert doubled.rejected_multiplier > 1.0  # the period-1 orbit it doubled from

    scale = model.state_scale(0.5 * AMPLITUDE_PP_M)[: rig.n_periodic]
    start = np.concatenate([doubled.state, [0.0, 0.0]])
    one_period, *_ = rig.run(start, cc.MODE_CODES[doubled.mode], 33.0, 0.5 * AMPLITUDE_PP_M, 1)
    assert np.abs((one_period - start)[: rig.n_periodic] / scale).max() > 1e-2

    reference = run_rig(model, 33.0, AMPLITUDE_PP_M, initial=(doubled.state, doubled.mode))
    assert reference.periodic and reference.repeat_periods == 2
    k, k_ref = doubled.dynamic_stiffness, reference.dynamic_stiffness
    assert abs(abs(k) / abs(k_ref) - 1) < 1e-4
    assert abs(_loss_angle_deg(k) - _loss_angle_deg(k_ref)) < 0.01

    rest, rest_mode = model.initial_state()
    waited = rig._by_waiting(
        np.concatenate([rest[: rig.n_mount], [0.0, 0.0]]), cc.MODE_CODES[rest_mode], 33.0, AMPLITUDE_PP_M, 1, scale
    )
    assert waited.periodic and waited.repeat_periods == 2
    assert abs(abs(waited.dynamic_stiffness) / abs(k) - 1) < 1e-4
    assert abs(_loss_angle_deg(waited.dynamic_stiffness) - _loss_angle_deg(k)) < 0.01


def test_near_the_doubling_the_reference_s_150_periods_do_not_settle_and_a_longer_wait_does(model):
    """At 31 Hz, in a sweep from 30 Hz, the period-1 orbit's flip multiplier is only -1.02: from
    near it the doubled orbit (stable, multiplier 0.92) takes hundreds of periods to grow into. The
    reference's criterion (150 periods, else the average of 40 more) then averages a transient, 0.5 %
    and about 1 deg off the orbit shooting finds; the same criterion given 1000 periods settles on
    shooting's orbit (to 2e-4 and 0.05 deg: over 1000 periods the integration's error drifts the
    conserved volume, which shifts the mean pressure; shooting holds it exactly). So at these points Fig. 8 now
    records the orbit, and the reference there is not the steady state."""
    rig = CompiledRig(model)
    neighbour = rig.steady_state(30.0, AMPLITUDE_PP_M)
    assert neighbour.repeat_periods == 1 and neighbour.stable
    doubled = rig.steady_state(31.0, AMPLITUDE_PP_M, initial=(neighbour.state, neighbour.mode))
    assert doubled.method == "shooting" and doubled.repeat_periods == 2 and doubled.stable
    assert 1.0 < doubled.rejected_multiplier < 1.05
    scale = model.state_scale(0.5 * AMPLITUDE_PP_M)[: rig.n_periodic]
    start = np.concatenate([neighbour.state, [0.0, 0.0]])
    mode = cc.MODE_CODES[neighbour.mode]
    k = doubled.dynamic_stiffness
    short = rig._by_waiting(start.copy(), mode, 31.0, AMPLITUDE_PP_M, 1, scale)
    assert not short.periodic
    assert abs(abs(short.dynamic_stiffness) / abs(k) - 1) > 2e-3
    assert abs(_loss_angle_deg(short.dynamic_stiffness) - _loss_angle_deg(k)) > 0.5
    long = rig._by_waiting(start.copy(), mode, 31.0, AMPLITUDE_PP_M, 1, scale, max_periods=1000)
    assert long.periodic and long.repeat_periods == 2
    assert abs(abs(long.dynamic_stiffness) / abs(k) - 1) < 2e-4
    assert abs(_loss_angle_deg(long.dynamic_stiffness) - _loss_angle_deg(k)) < 0.05
