"""The top chamber's law, the one statement of it for both models: two compliance stages
(vacuum-induced asymmetry) and the free gas that bounds the pressure above the vapour pressure.

The chamber's compliance c(s) has three parts (the fluid model: s = p_1 gauge [Pa], c = C_1(p_1)
[m^5/N]; the approximate model states the same law in effective form, s = F_1 = A_r p_1 [N] and
c = 1 / k_1(F_1) [m/N]):

    c(s) = compliance (1 + (ratio - 1) w(s)) + gas offset / (s + offset)^2
    w(s) = (1 - tanh((s - threshold) / blend)) / 2 = 1 / (1 + exp(2 (s - threshold) / blend)).

- Two stages: the walls' compliance, ``ratio`` times softer below the stage pressure p_v (the paper's
  multi-staged C_1(p_1)), blended smoothly over about +-5 kPa (``STAGE_BLEND_PA``) so that an
  integrator sees a continuous right-hand side.
- Cavitation: a little free gas in the chamber, ``gas`` [m^3] at gauge 0 (the approximate model:
  gas / A_r [m]), isothermal, in bubbles that also hold the fluid's vapour. Its partial pressure is
  the absolute pressure less the vapour pressure, s + ``offset`` with offset = p_ambient - p_vapour
  (A_r times that in F_1), so by Boyle its volume is gas offset / (s + offset) and its compliance
  the term above. The volume it can give grows without bound as p_1 falls to the vapour pressure, so
  no finite stroke pulls the chamber to it: the absolute pressure stays above p_vapour > 0
  (paper_notes.md, A24). gas = 0 is the law without the bound.

:func:`vacuum_stage_weight` (w), :func:`stage_factor` and :func:`chamber_compliance` (c) are plain
Python on scalars or numpy arrays (:func:`chamber_stiffness`, 1 / c in one division, on scalars) and,
through numba's ``register_jitable``, the same source inside the compiled law kernels: one statement
for every path. :func:`chamber_volume` and
:func:`chamber_energy` are its integrals in closed form (the chamber's volume change and its stored
energy), for the conserved quantities and the energy balance. :class:`TopChamber` holds one
chamber's six numbers for the Python side.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba.extending import register_jitable

STAGE_BLEND_PA = 5e3
"""Half-width of the blend between the stages [Pa] (paper_notes.md, A16)."""
PARTIAL_PRESSURE_FLOOR = 1e-9
"""The gas's partial pressure is floored at this share of ``offset`` where a state (a Newton trial, a
balance's sample) puts the chamber at or below its vapour pressure, which no trajectory reaches:
the compliance there stays finite and positive instead of dividing by zero."""


GAS_ERROR_WEIGHT_CAP = 1e7
"""The largest weight of :func:`gas_error_weight`. Near the partial pressure's floor (a Newton trial
or a warm-up state beyond the vapour pressure, which no trajectory reaches) the weight would reach
1e15 and ask the chamber's state for an error below its own round-off: the step size underflowed
(a forced ``make all``, the paper's reading at 26.6 mm p-p, 8 Hz). At 1e7 the effective tolerance
of p_1, rtol times its scale over the weight, is still some 200 times its round-off at rtol 1e-8
(mount D: 4.5e-9 Pa against 2e-11 Pa at 26.6 mm p-p), and it lies above every state the pipeline's
trajectories reach (the deepest, Fig. 10's laminar-track run, 6 Pa of partial pressure: 8e5)."""


@register_jitable
def vacuum_stage_weight(value, threshold: float, blend: float):
    """0 above ``threshold``, 1 below, blended smoothly over about +-``blend`` (same units): how far
    the top chamber is in its vacuum stage (scalars or numpy arrays).

    Computed as the logistic 1 / (1 + e^(2u)), u = (s - threshold) / blend, which equals
    (1 - tanh u) / 2: one exp instead of tanh (whose expm1 took a third of the compiled integrator's
    time on the fluid model), and no cancellation where w is small, as 1 - tanh u has above the
    stage. The exponent is capped at 700 (e^700 is finite) so that arrays raise no overflow warning:
    far above the stage w is then below 1e-304 instead of 0."""
    return 1.0 / (1.0 + np.exp(np.minimum(2.0 * (value - threshold) / blend, 700.0)))


@register_jitable
def stage_factor(value, compliance_ratio: float, threshold: float, blend: float):
    """1 + (ratio - 1) w(s) (scalars or numpy arrays): the walls' compliance over its upper stage's."""
    return 1.0 + (compliance_ratio - 1.0) * vacuum_stage_weight(value, threshold, blend)


@register_jitable
def gas_partial_pressure(value, offset: float):
    """s + offset, the free gas's partial pressure (absolute pressure less the vapour pressure, in the
    units of s), floored at ``PARTIAL_PRESSURE_FLOOR`` offset (scalars or numpy arrays)."""
    return np.maximum(value + offset, PARTIAL_PRESSURE_FLOOR * offset)


@register_jitable
def chamber_compliance(value, compliance: float, ratio: float, threshold: float, blend: float, gas: float,
                       offset: float):  # fmt: skip
    """c(s) (module docstring): C_1(p_1) [m^5/N], or 1 / k_1(F_1) [m/N] (scalars or numpy arrays)."""
    partial = gas_partial_pressure(value, offset)
    return compliance * stage_factor(value, ratio, threshold, blend) + gas * offset / (partial * partial)


@register_jitable
def chamber_stiffness(value, compliance: float, ratio: float, threshold: float, blend: float, gas: float,
                      offset: float):  # fmt: skip
    """1 / c(s) of :func:`chamber_compliance`, with one division instead of its three (scalars; the
    rates of the compiled laws divide by c at every stage). With e = exp(-2 |u|) <= 1, the walls'
    factor 1 + (ratio - 1) w is (1 + ratio e) / (1 + e) above the stage (u > 0, w = e / (1 + e)) and
    (ratio + e) / (1 + e) below it (w = 1 / (1 + e)); with P the gas's partial pressure,
    1 / c = (1 + e) P^2 / (compliance (walls' numerator) P^2 + gas offset (1 + e))."""
    u = (value - threshold) / blend
    partial = gas_partial_pressure(value, offset)
    if u > 0.0:
        e = np.exp(-2.0 * u)
        walls = 1.0 + ratio * e
    else:
        e = np.exp(2.0 * u)
        walls = ratio + e
    if partial > 1e150:  # P^2 would overflow (a wild trial state); the gas's part is nil there
        return (1.0 + e) / (compliance * walls)
    partial_sq = partial * partial
    return (1.0 + e) * partial_sq / (compliance * walls * partial_sq + gas * offset * (1.0 + e))


@register_jitable
def chamber_compliance_with_slope(value, compliance: float, ratio: float, threshold: float, blend: float,
                                  gas: float, offset: float):  # fmt: skip
    """(c(s), dc/ds) of :func:`chamber_compliance` (scalars, one w for both), for the laws'
    Jacobians: the walls' stage blend contributes (ratio - 1) C dw/ds = -2 (ratio - 1) C w (1 - w) /
    blend (that is, -(ratio - 1) C (1 - tanh^2 u) / (2 blend)), the gas -2 V_g P / (s + P)^3 (0 where
    the partial pressure is floored)."""
    w = vacuum_stage_weight(value, threshold, blend)
    walls = compliance * (1.0 + (ratio - 1.0) * w)
    walls_slope = -2.0 * compliance * (ratio - 1.0) * w * (1.0 - w) / blend
    partial = value + offset
    floor = PARTIAL_PRESSURE_FLOOR * offset
    if partial <= floor:
        return walls + gas * offset / (floor * floor), walls_slope
    return walls + gas * offset / (partial * partial), walls_slope - 2.0 * gas * offset / (partial * partial * partial)


@register_jitable
def gas_error_weight(value_a, value_b, compliance: float, ratio: float, threshold: float, gas: float,
                     offset: float):  # fmt: skip
    """c(s) / c_walls(s) at the lower of two values of s (an integration step's ends): how much more
    volume [m^3, or the approximate model's m] one unit of error in s is worth where the free gas is
    compliant than where only the walls are, 1 + gas offset / (P^2 c_walls), P the gas's partial
    pressure (floored as in :func:`gas_partial_pressure`), c_walls the walls' compliance of the stage
    s lies in (the stage's blend left out: the weight only scales the error control).

    The compiled integrator multiplies the chamber state's error estimate by it, so that the step
    control bounds the chamber's volume error, not its pressure error (paper_notes.md, A24): near the
    vapour pressure the gas's volume gas offset / P changes by a huge amount per pascal, and an error
    that the pressure's own scale lets pass became the volume balance's (the conserved quantity's)
    error; at 26.8 mm p-p (the vehicle's nominal amplitude before this weight), where P falls to about
    14 Pa, K* at rtol 1e-8 was 1.8 % from its converged value. 1 without gas; at most ``GAS_ERROR_WEIGHT_CAP``."""
    low = min(value_a, value_b)
    partial = max(low + offset, PARTIAL_PRESSURE_FLOOR * offset)
    walls = compliance * (ratio if low < threshold else 1.0)
    return min(1.0 + gas * offset / (partial * partial * walls), GAS_ERROR_WEIGHT_CAP)


def _log_cosh(u):
    """ln cosh u, without overflow."""
    u = np.abs(u)
    return u + np.log1p(np.exp(-2.0 * u)) - np.log(2.0)


def _log_cosh_integral(u):
    """The integral of ln cosh s from 0 to u: for u >= 0, u^2/2 - u ln 2 + (Li2(-e^{-2u}) + pi^2/12)/2,
    since d/du Li2(-e^{-2u}) = 2 ln(1 + e^{-2u}); odd in u. (scipy's spence(z) is Li2(1 - z).)"""
    from scipy.special import spence

    a = np.abs(u)
    return np.sign(u) * (0.5 * a**2 - a * np.log(2.0) + 0.5 * (spence(1.0 + np.exp(-2.0 * a)) + np.pi**2 / 12))


def chamber_volume(value, compliance: float, ratio: float, threshold: float, blend: float, gas: float = 0.0,
                   offset: float = 1.0):  # fmt: skip
    """The integral from 0 to ``value`` of c(s) ds: the top chamber's volume change [m^3] (fluid
    model, s = p_1) or the approximate model's G(F_1) [m] (s = F_1, c = 1 / k_1). The walls' part:
    the integral of w is (s - b ln cosh((s - a) / b)) / 2 plus a constant; the gas's:
    gas s / (s + offset), which falls without bound as s nears -offset."""
    value = np.asarray(value, dtype=float)
    gas_part = gas * value / gas_partial_pressure(value, offset)
    if ratio == 1.0 or threshold == -np.inf:  # no vacuum stage
        return compliance * value + gas_part
    weight_integral = 0.5 * (value - blend * (_log_cosh((value - threshold) / blend) - _log_cosh(-threshold / blend)))
    return compliance * (value + (ratio - 1.0) * weight_integral) + gas_part


def chamber_energy(value, compliance: float, ratio: float, threshold: float, blend: float, gas: float = 0.0,
                   offset: float = 1.0):  # fmt: skip
    """The integral of s c(s) ds from 0 to ``value``: the energy stored in the top chamber [J] (the
    fluid model: s = p_1, c = C_1(p_1); the approximate model: s = F_1, c = 1 / k_1(F_1)).

    In closed form. The walls' part: since w = (1 - tanh u) / 2 with u = (s - a) / b and, with
    L = ln cosh, the integral of s tanh((s - a) / b) ds is a b L(u) + b^2 (u L(u) - int_0^u L) (by
    parts). The gas's part: gas offset (ln(P / offset) + offset / P - 1) with P = s + offset, the
    work of Boyle's gas expanding from gauge 0. Vectorised over ``value``; tests/test_nonlinear_mounts.py
    holds it to quadrature. The walls' terms at ``value`` and at 0 cancel where both lie far on one
    side of the knee, so their absolute error is about 1e-15 compliance (|a| + |value|)^2 (mount D:
    below 2e-17 J), not a relative one: far below any energy the balance is measured against, but
    not small against the energy of a pressure of a few pascals."""
    value = np.asarray(value, dtype=float)
    partial = gas_partial_pressure(value, offset)
    gas_part = gas * offset * (np.log(partial / offset) + offset / partial - 1.0) if gas else 0.0 * value
    quadratic = 0.5 * value**2
    if ratio == 1.0 or threshold == -np.inf:  # no vacuum stage
        return compliance * quadratic + gas_part

    def tanh_antiderivative(s):
        u = (s - threshold) / blend
        log_cosh = _log_cosh(u)
        return threshold * blend * log_cosh + blend**2 * (u * log_cosh - _log_cosh_integral(u))

    tanh_part = tanh_antiderivative(value) - tanh_antiderivative(0.0)
    return compliance * (quadratic + (ratio - 1.0) * (0.5 * quadratic - 0.5 * tanh_part)) + gas_part


@dataclass(frozen=True)
class TopChamber:
    """One top chamber's law in the units of its model (module docstring): the walls' upper-stage
    ``compliance``, the stage ``ratio``, ``threshold`` and ``blend``, the free ``gas`` at gauge 0 and
    the gas's pressure ``offset`` (ambient less vapour pressure)."""

    compliance: float
    ratio: float
    threshold: float
    blend: float
    gas: float
    offset: float

    @property
    def _law(self) -> tuple[float, ...]:
        return (self.compliance, self.ratio, self.threshold, self.blend, self.gas, self.offset)

    def compliance_at(self, value):
        """c(s)."""
        return chamber_compliance(value, *self._law)

    def volume(self, value):
        """The integral of c from 0 to ``value``."""
        return chamber_volume(value, *self._law)

    def energy(self, value):
        """The integral of s c(s) from 0 to ``value``."""
        return chamber_energy(value, *self._law)

    def value_of_volume(self, volume, iterations: int = 80):
        """The inverse of :meth:`volume`: s with volume(s) = ``volume`` (numpy arrays; the units of
        ``gas`` or of the walls' volume), by Newton. The volume is increasing and concave in s (c > 0
        and falling: the stage softens and the gas grows below), so Newton from the left of the root
        climbs to it monotonically; both starts, volume / compliance and the gas's own inverse
        volume offset / (gas - volume), lie left of the root for a volume below 0 (the walls' and the
        gas's parts are each negative there), and from volume / compliance right of it for a volume
        above 0 the first step lands left of it. Iterates are kept inside the gas's domain (at its
        floor, :data:`PARTIAL_PRESSURE_FLOOR`); a volume beyond the floor's gives the floor."""
        volume = np.asarray(volume, dtype=float)
        value = volume / self.compliance
        if self.gas > 0:
            below = volume < 0
            gas_only = np.where(below, volume * self.offset / (self.gas - np.minimum(volume, 0.0)), -np.inf)
            value = np.where(below, np.maximum(value, gas_only), value)
            edge = -self.offset * (1.0 - PARTIAL_PRESSURE_FLOOR)
        else:
            edge = -np.inf
        value = np.maximum(value, edge)
        scale = np.abs(volume) + self.compliance * self.offset * 1e-12
        for _ in range(iterations):
            miss = self.volume(value) - volume
            if np.all(np.abs(miss) <= 1e-14 * scale):
                break
            value = np.maximum(value - miss / self.compliance_at(value), edge)
        return value

    def gas_volume(self, value):
        """The free gas's volume at ``value`` by Boyle, gas offset / (s + offset) (the units of ``gas``;
        0 without gas): the cavity the chamber holds there (A24; the law has no chamber volume, so
        nothing caps it)."""
        return self.gas * self.offset / gas_partial_pressure(np.asarray(value, dtype=float), self.offset)
