"""Calibrate a fluid mount to a quasi-linear mount through the virtual measurement (paper_notes.md,
A11, A24, A28).

Five physical parameters of the fluid model (Eqs. 1-6) are each tied to the effective parameter of
the quasi-linear mount (Fig. 1(c), Table 5) that it mostly sets: C_1 -> k_1, R_i1 -> b_ie,
I_i -> m_ie, k_r -> k_r, b_r -> b_r. A multiplicative fixed-point iteration updates them from the
misfit of the quasi-linear estimate (:func:`~hydromount.studies.nonlinear_mounts.estimate_table`)
of the model's rig K*(f) at one peak-to-peak amplitude, until every estimate is within a relative
tolerance of its target. ``tools/calibrate_fluid_mount.py`` and the claims-robustness study
(:mod:`hydromount.sweeps.claims`) share it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hydromount.studies.nonlinear_mounts import estimate_table, stiffness_sweep

EFFECTIVE = ("k_r", "b_r", "k_1", "b_ie", "m_ie")
"""The quasi-linear parameters the calibration matches (SI: N/m, N s/m, N/m, N s/m, kg)."""

CALIBRATED = ("top_compliance", "track_turbulent_resistance", "track_inertance", "k_r", "b_r")
"""The fluid mount's parameters the calibration sets (SI), in the order of :data:`EFFECTIVE`'s ties."""

K_1_GAIN = 2.0
"""C_1 is divided by the k_1 misfit to this power: the estimate's k_1 follows C_1 less than in
proportion where the vacuum stage and the cavitation bound cap the top chamber's pressure swing."""
B_IE_GAIN = 1.5
"""R_i1 is multiplied by the b_ie misfit to this power (the estimate's b_ie grows less than in
proportion with R_i1: a larger loss also lowers the track flow it multiplies)."""

CALIBRATION_FREQ_HZ = tuple(float(f) for f in np.linspace(1.0, 50.0, 15))
"""The calibration's 15 frequencies [Hz] (A11)."""


@dataclass(frozen=True)
class Calibration:
    """The calibrated spec, its estimate (SI), the relative error of each estimate, the iteration
    whose estimate it is, and whether every error reached the tolerance; ``history``: the largest
    error of each iteration's trial (inf where it failed)."""

    spec: object
    estimate: dict
    relative_error: dict
    iterations: int
    converged: bool
    history: tuple = field(default=())

    @property
    def max_relative_error(self) -> float:
        return max(abs(v) for v in self.relative_error.values())


def target_from_quasi_linear(spec) -> dict:
    """The five effective values [SI] of a quasi-linear mount spec (:data:`EFFECTIVE`)."""
    return {name: float(getattr(spec, name)) for name in EFFECTIVE}


def quasi_linear_estimate(spec, amplitude_pp_m: float, freq_hz=CALIBRATION_FREQ_HZ, solver: str = "shooting") -> dict:
    """The quasi-linear estimate [SI] from the fluid model's rig K*(f) at ``amplitude_pp_m`` [m p-p]."""
    fit = estimate_table(stiffness_sweep(spec, np.asarray(freq_hz), [amplitude_pp_m], "fluid", solver)).iloc[0]
    return {name: float(fit[name]) for name in EFFECTIVE}


def calibration_step(spec, estimate: dict, target: dict, damping: float = 1.0):
    """One multiplicative fixed-point update of the five calibrated parameters (:data:`CALIBRATED`),
    each misfit ratio raised to its gain times ``damping`` (1: the full step; 1/2^k after k steps
    back, :func:`calibrate`)."""
    ratio = {name: target[name] / estimate[name] for name in EFFECTIVE}
    return spec.model_copy(
        update={
            "top_compliance": spec.top_compliance / ratio["k_1"] ** (K_1_GAIN * damping),
            "track_turbulent_resistance": spec.track_turbulent_resistance * ratio["b_ie"] ** (B_IE_GAIN * damping),
            "track_inertance": spec.track_inertance * ratio["m_ie"] ** damping,
            "k_r": spec.k_r * ratio["k_r"] ** damping,
            "b_r": spec.b_r * ratio["b_r"] ** damping,
        }
    )


def calibrate(
    spec,
    target: dict,
    amplitude_pp_m: float = 2e-3,
    tolerance: float = 0.05,
    max_iterations: int = 12,
    freq_hz=CALIBRATION_FREQ_HZ,
    solver: str = "shooting",
    log=None,
) -> Calibration:
    """Iterate :func:`calibration_step` from ``spec`` until every estimate is within ``tolerance``
    (relative) of ``target`` [SI, :data:`EFFECTIVE`] or ``max_iterations`` estimates after the first.

    Backtracking: a step whose estimate is worse than the best so far (its largest relative error
    larger, or the estimate not finite, or the rig solver failing on it) is undone, and the next step
    is taken from the best spec with half the damping; a step that improves resets the damping to 1.
    Near mount D's set the full step converges in a few iterations (A11, A24); far from it (another
    piston area, vacuum stage or gas volume) the full step can overshoot into a mount whose estimate
    diverges. The returned spec is the best one measured."""
    best = None
    history = []
    damping = 1.0
    trial = spec
    for iteration in range(max_iterations + 1):
        try:
            estimate = quasi_linear_estimate(trial, amplitude_pp_m, freq_hz, solver)
            error = {name: estimate[name] / target[name] - 1 for name in EFFECTIVE}
            worst = max(abs(v) for v in error.values())
        except (ArithmeticError, ValueError, RuntimeError, np.linalg.LinAlgError) as exc:
            if best is None:  # the start itself cannot be measured
                raise
            if log is not None:
                log(f"calibration iteration {iteration}: the estimate failed ({type(exc).__name__}: {exc})")
            worst = np.inf
        if not np.isfinite(worst):
            worst = np.inf
        history.append(worst)
        if log is not None:
            log(f"calibration iteration {iteration}: largest relative error {worst:.4f} (damping {damping:g})")
        if best is None or worst < best[3]:
            best = (trial, estimate, error, worst, iteration)
            damping = 1.0
        else:
            damping /= 2
        if best[3] <= tolerance or iteration == max_iterations:
            break
        trial = calibration_step(best[0], best[1], target, damping)
    spec, estimate, error, worst, iteration = best
    return Calibration(spec, estimate, error, iteration, bool(worst <= tolerance), tuple(history))
