"""Stability of a harmonic-balance solution on the rig, decided by the time integrator (issue 6, item 2).

A balance finds periodic solutions whether they are stable or not: continued in frequency it can stay
on a branch that a rig would never show (measured: the fluid model at 1 mm p-p, 6 Hz, where the
balance's orbit has a Floquet multiplier of 1.15 and the rig settles on another orbit, 1.4 % stiffer;
paper_notes.md, A20). The balance's series at a section t0 give the mount's state there; Newton
shooting on the compiled event-driven integrator (:class:`~hydromount.analysis.shooting.CompiledRig`),
started from that state, converges in a few iterations to the event-driven orbit the balance
approximates and gives its monodromy matrix, whose eigenvalues are the Floquet multipliers. The
orbit is accepted as the balance's only when its K* agrees with the balance's (``SAME_ORBIT``), so a
Newton that wanders to another orbit cannot lend it its stability.

States (the models' ``state_names``): the fluid model's p_1, p_2, q_i, q_d, V_d (q_d = dV_d/dt while the
plate is free, 0 at a stop; the fixed decoupler at its lower stop, V_d = 0) and the approximate
model's x_ie, v_ie, x_de, v_de, F_1, each followed by the work and dissipation quadratures (0).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydromount.analysis.shooting import CompiledRig, SteadyState
from hydromount.mounts.approximate import ApproximateMountModel
from hydromount.mounts.fluid import FluidMountModel

SAME_ORBIT = 5e-3
"""Largest relative difference of K* (magnitude and phase together) between the balance and the
shooting orbit for the two to be taken as one orbit: the issue's accuracy bar, above the balance's
truncation error with 40 harmonics (up to 1.6e-3 for the fixed decoupler at 3 mm, 15-20 Hz), below
the 1.4 % between the coexisting orbits at 1 mm, 6 Hz (A20). Near a fold two branches' K* merge, so
the states must agree too (``SAME_STATE``)."""
SAME_STATE = 0.05
"""Largest difference between the shooting orbit's state at the section and the balance's, in units
of each state's scale (``model.state_scale``): Newton moves a balance's state by at most ~4e-3 of it
(measured at 2 mm, 15 Hz, all three models), coexisting orbits differ by a fifth of the gap or more."""
SECTIONS = (0.0, 0.25, 0.5)
"""Sections tried, in periods: a plate switching right at one makes Newton's mode there ambiguous."""


@dataclass(frozen=True)
class BalanceStability:
    multipliers: np.ndarray
    """Floquet multipliers of the event-driven orbit (the conserved quantity removed; may include the
    neutral multiplier 1 of a free plate's undetermined mean position, A14)."""
    largest_multiplier: float
    """Largest modulus among the non-neutral multipliers (0 if all are neutral)."""
    stable: bool
    orbit_deviation: float
    """abs(K*_shooting / K*_balance - 1) of the orbit the multipliers belong to."""
    section_periods: float


def _series_at(coefficients: np.ndarray, theta: float, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """Each unknown's value and time derivative at phase ``theta`` [rad] from its Fourier series."""
    harmonics = (coefficients.shape[1] - 1) // 2
    k = np.arange(1, harmonics + 1)
    a, b = coefficients[:, 1::2], coefficients[:, 2::2]
    value = coefficients[:, 0] + a @ np.cos(k * theta) + b @ np.sin(k * theta)
    rate = omega * ((b * k) @ np.cos(k * theta) - (a * k) @ np.sin(k * theta))
    return value, rate


def rig_state(model, coefficients: np.ndarray, freq_hz: float, section_periods: float, contact: str):
    """The mount state (7) and mode at ``section_periods`` of the period from a balance's coefficients.

    ``contact``: "free", "upper" or "lower", the balance's active set at that instant (the series itself
    rings near a stop, so its value there does not decide the mode)."""
    omega = 2 * np.pi * freq_hz
    value, rate = _series_at(coefficients, 2 * np.pi * section_periods, omega)
    if isinstance(model, FluidMountModel):
        if model.fixed:  # unknowns p_1, p_2, q_i; the plate held at its lower stop
            return np.array([value[0], value[1], value[2], 0.0, 0.0, 0.0, 0.0]), "lower"
        stop = model.gap_length * model.spec.decoupler_area
        volume = {"upper": stop, "lower": 0.0}.get(contact, min(max(value[3], 0.0), stop))
        flow = rate[3] if contact == "free" else 0.0
        return np.array([value[0], value[1], value[2], flow, volume, 0.0, 0.0]), contact
    if isinstance(model, ApproximateMountModel):  # unknowns x_ie, x_de, F_1
        stop = model.gap_length
        x_de = {"upper": stop, "lower": 0.0}.get(contact, min(max(value[1], 0.0), stop))
        v_de = rate[1] if contact == "free" else 0.0
        return np.array([value[0], rate[0], x_de, v_de, value[2], 0.0, 0.0]), contact
    raise TypeError(f"no rig state for {type(model).__name__}")


def state_distance(model, state, other, amplitude_pp_m: float) -> float:
    """Largest difference of the mount states (the first five: the periodic ones) in units of each
    state's scale at the amplitude."""
    scale = model.state_scale(0.5 * amplitude_pp_m)[:5]
    return float(np.abs((np.asarray(state)[:5] - np.asarray(other)[:5]) / scale).max())


def balance_stability(model, balance, solution, rig: CompiledRig | None = None) -> BalanceStability | None:
    """The Floquet multipliers of the event-driven orbit a ``solution`` of ``balance`` approximates,
    or None when shooting from none of the ``SECTIONS`` reaches an orbit within ``SAME_ORBIT`` of it.

    A clearance balance's ``contact_at(solution, section_periods)`` gives the plate's mode at the
    section; the fixed decoupler's balance has none (the plate is at its lower stop)."""
    rig = CompiledRig(model) if rig is None else rig
    k_balance = solution.dynamic_stiffness
    contact_at = getattr(balance, "contact_at", None)
    for section in SECTIONS:
        contact = contact_at(solution, section) if contact_at is not None else "lower"
        y, mode = rig_state(model, solution.coefficients, solution.freq_hz, section, contact)
        orbit: SteadyState | None = rig.orbit_from(y, mode, solution.freq_hz, solution.amplitude_pp_m, section)
        if orbit is None:
            continue
        deviation = abs(orbit.dynamic_stiffness / k_balance - 1)
        if deviation <= SAME_ORBIT and state_distance(model, orbit.state, y, solution.amplitude_pp_m) <= SAME_STATE:
            return BalanceStability(
                multipliers=orbit.floquet_multipliers,
                largest_multiplier=orbit.largest_multiplier,
                stable=bool(orbit.stable),
                orbit_deviation=float(deviation),
                section_periods=section,
            )
    return None
