"""The non-linear fluid model of the hydraulic mount, Eqs. (1)-(6), Fig. 5, on a blocked base.

States (SI): p_1, p_2 [Pa] chamber pressures; q_i, q_d [m^3/s] flows through the inertia track
and the decoupler; V_d [m^3] the volume the decoupler plate has swept (its gap coordinate is
V_d / A_d in [0, l_g]); W, D [J] the input work and the dissipated energy (quadratures).

    C_1(p_1) p_1' = A_r x' - q_i - q_d                    (2)
    C_2      p_2' = q_i + q_d                             (3)
    I_d q_d' = p_1 - p_2 - R_d(q_d) q_d   (free)          (4)
    I_i q_i' = p_1 - p_2 - R_i(q_i) q_i                   (5)
    F_T = k_r x + b_r x' + A_r p_1                        (6)

With the plate at a stop, q_d = 0 and V_d is frozen; the plate is pressed into the stop by
(p_1 - p_2) A_d (upper stop; the opposite at the lower), which is Eq. (4) itself at q_d = 0, so
releasing it when that force changes sign is consistent with the free dynamics. Hitting a stop
stops the decoupler flow (plastic impact): the kinetic energy I_d q_d^2 / 2 is lost. A fixed
decoupler is a plate that never leaves its closed position.

The compliance of the top chamber has two stages (vacuum-induced asymmetry): C_1 above the
stage pressure p_v, ratio * C_1 below it, blended smoothly over +-5 kPa so that the integrator
sees a continuous right-hand side. R(q) = R_0 + R_1 |q| (laminar plus turbulent loss).
"""

from __future__ import annotations

import numpy as np

from hydromount.analysis.hybrid import FREE, LOWER, UPPER, ClearanceModel
from hydromount.params import FluidMountSpec

_STAGE_BLEND_PA = 5e3


def vacuum_stage_weight(value: float, threshold: float, blend: float) -> float:
    """0 above ``threshold``, 1 below, blended smoothly over about +-``blend`` (same units): how far
    the top chamber is in its vacuum stage. Shared by the fluid and the approximate model."""
    return 0.5 * (1.0 - np.tanh((value - threshold) / blend))


def _log_cosh(u):
    """ln cosh u, without overflow."""
    u = np.abs(u)
    return u + np.log1p(np.exp(-2.0 * u)) - np.log(2.0)


def stage_integral(value, compliance: float, ratio: float, threshold: float, blend: float):
    """The integral from 0 to ``value`` of c(s) ds, c(s) = compliance (1 + (ratio - 1) w(s)) with w
    the stage weight of :func:`vacuum_stage_weight`: the top chamber's volume change [m^3] (fluid
    model, s = p_1) or the approximate model's G(F_1) [m] (s = F_1, c = 1 / k_1); the integral of w
    is (s - b ln cosh((s - a) / b)) / 2 plus a constant."""
    if ratio == 1.0 or threshold == -np.inf:  # no vacuum stage
        return compliance * value
    weight_integral = 0.5 * (value - blend * (_log_cosh((value - threshold) / blend) - _log_cosh(-threshold / blend)))
    return compliance * (value + (ratio - 1.0) * weight_integral)


def _log_cosh_integral(u):
    """The integral of ln cosh s from 0 to u: for u >= 0, u^2/2 - u ln 2 + (Li2(-e^{-2u}) + pi^2/12)/2,
    since d/du Li2(-e^{-2u}) = 2 ln(1 + e^{-2u}); odd in u. (scipy's spence(z) is Li2(1 - z).)"""
    from scipy.special import spence

    a = np.abs(u)
    return np.sign(u) * (0.5 * a**2 - a * np.log(2.0) + 0.5 * (spence(1.0 + np.exp(-2.0 * a)) + np.pi**2 / 12))


def stage_energy_integral(value, compliance: float, ratio: float, threshold: float, blend: float):
    """The integral of s c(s) ds from 0 to ``value``, c(s) = compliance (1 + (ratio - 1) w(s)) with w
    the stage weight of :func:`vacuum_stage_weight`: the energy stored in a two-stage chamber [J]
    (the fluid model: s = p_1, c = C_1(p_1); the approximate model: s = F_1, c = 1 / k_1(F_1)).

    In closed form, since w = (1 - tanh u) / 2 with u = (s - a) / b and, with L = ln cosh,
    the integral of s tanh((s - a) / b) ds is a b L(u) + b^2 (u L(u) - int_0^u L) (by parts).
    Vectorised over ``value``; tests/test_nonlinear_mounts.py holds it to quadrature. The terms at
    ``value`` and at 0 cancel where both lie far on one side of the knee, so the absolute error is
    about 1e-15 compliance (|a| + |value|)^2 (mount D: below 2e-17 J), not a relative one: far
    below any energy the balance is measured against, but not small against the energy of a
    pressure of a few pascals."""
    value = np.asarray(value, dtype=float)
    quadratic = 0.5 * value**2
    if ratio == 1.0 or threshold == -np.inf:  # no vacuum stage
        return compliance * quadratic

    def tanh_antiderivative(s):
        u = (s - threshold) / blend
        log_cosh = _log_cosh(u)
        return threshold * blend * log_cosh + blend**2 * (u * log_cosh - _log_cosh_integral(u))

    tanh_part = tanh_antiderivative(value) - tanh_antiderivative(0.0)
    return compliance * (quadratic + (ratio - 1.0) * (0.5 * quadratic - 0.5 * tanh_part))


class FluidMountModel(ClearanceModel):
    state_names = ("p1_Pa", "p2_Pa", "q_i_m3_per_s", "q_d_m3_per_s", "V_d_m3", "work_J", "dissipated_J")

    def __init__(self, spec: FluidMountSpec):
        self.spec = spec
        self.gap_length = spec.decoupler_gap
        self.fixed = spec.decoupler == "fixed"

    # -- constitutive laws -------------------------------------------------------------------------

    def top_compliance(self, p1: float) -> float:
        """C_1(p_1) [m^5/N]: the vacuum stage softens the top chamber below p_v."""
        s = self.spec
        weight = vacuum_stage_weight(p1, s.vacuum_pressure, _STAGE_BLEND_PA)
        return s.top_compliance * (1.0 + (s.vacuum_compliance_ratio - 1.0) * weight)

    def track_resistance(self, q: float) -> float:
        return self.spec.track_resistance + self.spec.track_turbulent_resistance * abs(q)

    def decoupler_resistance(self, q: float) -> float:
        return self.spec.decoupler_resistance + self.spec.decoupler_turbulent_resistance * abs(q)

    # -- ClearanceModel ----------------------------------------------------------------------------

    def initial_state(self) -> tuple[np.ndarray, str]:
        """At rest, the plate mid-gap (free decoupler) or closed at its lower stop (fixed)."""
        volume = 0.0 if self.fixed else 0.5 * self.gap_length * self.spec.decoupler_area
        return np.array([0.0, 0.0, 0.0, 0.0, volume, 0.0, 0.0]), (LOWER if self.fixed else FREE)

    def derivative(self, t, y, mode, x, v):
        s = self.spec
        p1, p2, q_i, q_d = y[0], y[1], y[2], y[3]
        r_i = self.track_resistance(q_i)
        dq_i = (p1 - p2 - r_i * q_i) / s.track_inertance
        if mode == FREE:
            r_d = self.decoupler_resistance(q_d)
            dq_d = (p1 - p2 - r_d * q_d) / s.decoupler_inertance
            dissipated = r_i * q_i**2 + r_d * q_d**2
        else:
            q_d, dq_d = 0.0, 0.0
            dissipated = r_i * q_i**2
        dp1 = (s.piston_area * v - q_i - q_d) / self.top_compliance(p1)
        dp2 = (q_i + q_d) / s.bottom_compliance
        force = s.k_r * x + s.b_r * v + s.piston_area * p1
        return np.array([dp1, dp2, dq_i, dq_d, q_d, force * v, dissipated + s.b_r * v**2])

    def gap(self, y):
        return y[4] / self.spec.decoupler_area

    def pressing_force(self, t, y, mode, x, v):
        if self.fixed:
            return np.inf  # never released
        push = (y[0] - y[1]) * self.spec.decoupler_area
        return push if mode == UPPER else -push

    def impact(self, y, stop):
        lost = 0.5 * self.spec.decoupler_inertance * y[3] ** 2
        after = y.copy()
        after[3] = 0.0
        return after, lost

    def at_stop(self, y, stop):
        y = y.copy()
        y[4] = self.gap_length * self.spec.decoupler_area if stop == UPPER else 0.0
        if stop in (UPPER, LOWER):
            y[3] = 0.0
        return y

    def transmitted_force(self, t, y, x, v):
        s = self.spec
        return s.k_r * x + s.b_r * v + s.piston_area * y[0]

    def state_scale(self, amplitude_m: float) -> np.ndarray:
        """Typical magnitudes of the states at a piston amplitude [m] (tolerances, convergence)."""
        s = self.spec
        pressure = s.piston_area * amplitude_m / s.top_compliance
        flow = s.piston_area * amplitude_m * 2 * np.pi * 50.0
        volume = s.piston_area * amplitude_m
        energy = (s.k_r + s.piston_area**2 / s.top_compliance) * amplitude_m**2
        return np.array([pressure, pressure, flow, flow, volume, energy, energy])

    @property
    def rubber_stiffness_N_per_m(self) -> float:
        """k_r, the rubber path's stiffness [N/m]."""
        return self.spec.k_r

    def stored_energy(self, y: np.ndarray, x: float) -> float:
        """Energy [J] held by the mount at state ``y`` and compression ``x`` [m]: the rubber spring, the
        chambers (top: the integral of p C_1(p) dp, which the vacuum stage makes non-quadratic) and the
        fluid columns' kinetic energy."""
        s = self.spec
        top = float(stage_energy_integral(y[0], s.top_compliance, s.vacuum_compliance_ratio, s.vacuum_pressure,
                                          _STAGE_BLEND_PA))  # fmt: skip
        return (
            0.5 * s.k_r * x**2
            + top
            + 0.5 * s.bottom_compliance * y[1] ** 2
            + 0.5 * s.track_inertance * y[2] ** 2
            + 0.5 * s.decoupler_inertance * y[3] ** 2
        )

    def chamber_pressures(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return y[..., 0], y[..., 1]
