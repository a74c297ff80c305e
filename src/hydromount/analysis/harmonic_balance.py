"""Harmonic balance (alternating frequency-time) for the smooth mount models: the fluid model with its
decoupler fixed, and the vacuum stage and the turbulent track loss as they are.

Each state is a truncated Fourier series z_j(t) = c_0 + sum_k (a_k cos k w t + b_k sin k w t),
k = 1..H. The residual of z' = f(t, z) is formed in the frequency domain, the derivative exactly
(multiplication by k w), f in the time domain at N >= 4 H + 4 samples per period and transformed
back (AFT). Newton's Jacobian is the same AFT applied to the time-domain Jacobian of f, built by
finite differences of f in each state at every sample at once; in a sweep each frequency starts
from its neighbour's coefficients (continuation).

The clearance (the free decoupler, the approximate model) is not here, on purpose: a penalty that
keeps the plate's penetration below a per cent of its 0.5 mm gap puts the contact's own frequency
near 10 kHz, a thousand harmonics of 10 Hz, where the balance is no longer a fast method
(paper_notes.md, A20). Shooting (:mod:`hydromount.analysis.shooting`) handles the clearance exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydromount.analysis.blas_threads import one_blas_thread
from hydromount.mounts.fluid import FluidMountModel


@dataclass(frozen=True)
class HarmonicSolution:
    freq_hz: float
    amplitude_pp_m: float
    harmonics: int
    coefficients: np.ndarray
    """(n_states, 2 H + 1): c_0, a_1, b_1, ..., a_H, b_H."""
    dynamic_stiffness: complex
    newton_iterations: int
    residual: float


def _basis(harmonics: int, samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(E, P, D): time samples = coefficients @ E; coefficients = values @ P; d/d(wt) of a series."""
    theta = 2 * np.pi * np.arange(samples) / samples
    rows = [np.ones(samples)]
    for k in range(1, harmonics + 1):
        rows += [np.cos(k * theta), np.sin(k * theta)]
    e = np.array(rows)  # (2H + 1, N)
    p = e.T * (2.0 / samples)
    p[:, 0] /= 2.0
    d = np.zeros((2 * harmonics + 1, 2 * harmonics + 1))
    for k in range(1, harmonics + 1):
        d[2 * k - 1, 2 * k] = k  # d/dtheta (a cos + b sin) = k b cos - k a sin
        d[2 * k, 2 * k - 1] = -k
    return e, p, d


class FixedDecouplerBalance:
    """Harmonic balance of the fluid model with its decoupler fixed, on the rig (x = X/2 sin wt).

    Unknowns: the series of p_1, p_2 and q_i. The chambers' volume balance V_1(p_1) + C_2 p_2 - A_r x
    is conserved by the equations, which leaves the mean pressures undetermined by the balance; its
    value is set to that of a start from rest (0) by an extra equation replacing the mean of p_2's
    balance."""

    def __init__(self, model: FluidMountModel, harmonics: int = 20):
        if not model.fixed:
            raise ValueError("harmonic balance covers the fluid model with a fixed decoupler (module docstring)")
        self.model, self.harmonics = model, harmonics
        self.samples = max(64, 8 * harmonics)
        self.e, self.p, self.d = _basis(harmonics, self.samples)
        self.width = 2 * harmonics + 1

    def _rates(self, z, x, v):
        """f of the three states at all samples: z (3, N)."""
        s = self.model.spec
        p1, p2, q = z
        c1 = _compliance(s, p1)
        r = s.track_resistance + s.track_turbulent_resistance * np.abs(q)
        return np.array([(s.piston_area * v - q) / c1, q / s.bottom_compliance, (p1 - p2 - r * q) / s.track_inertance])

    def _residual(self, coefficients, omega, amplitude, with_jacobian):
        n, w = 3, self.width
        z = coefficients.reshape(n, w) @ self.e
        theta = 2 * np.pi * np.arange(self.samples) / self.samples
        x, v = amplitude * np.sin(theta), amplitude * omega * np.cos(theta)
        f = self._rates(z, x, v)
        residual = (omega * coefficients.reshape(n, w) @ self.d.T) - f @ self.p
        scale = self._scale(amplitude, omega)
        # Volume balance: the mean of V_1(p_1) + C_2 p_2 (x has no mean) is that of rest, 0.
        volume = _top_volume(self.model.spec, z[0]) + self.model.spec.bottom_compliance * z[1]
        residual[1, 0] = volume.mean() / self.model.spec.bottom_compliance * omega  # a pressure rate, like the rest
        flat = residual.reshape(-1)
        if not with_jacobian:
            return flat, None
        jacobian = np.zeros((n * w, n * w))
        for j in range(n):
            step = 1e-7 * scale[j]
            shifted = z.copy()
            shifted[j] += step
            df = (self._rates(shifted, x, v) - f) / step  # (n, N): d f_i / d z_j at every sample
            for i in range(n):
                block = -(self.e * df[i]) @ self.p  # coefficient map of multiplying by df_i/dz_j
                jacobian[i * w : (i + 1) * w, j * w : (j + 1) * w] = block.T
        for i in range(n):
            jacobian[i * w : (i + 1) * w, i * w : (i + 1) * w] += omega * self.d
        # the replaced row: d mean(volume) / d coefficients
        c1 = _compliance(self.model.spec, z[0])
        jacobian[w, :] = 0.0
        jacobian[w, 0:w] = (self.e * c1).mean(axis=1) / self.model.spec.bottom_compliance * omega
        jacobian[w, w : 2 * w] = self.e.mean(axis=1) * omega
        return flat, jacobian

    def _scale(self, amplitude, omega):
        s = self.model.spec
        pressure = s.piston_area * amplitude / s.top_compliance
        return np.array([pressure, pressure, s.piston_area * amplitude * omega])

    @one_blas_thread
    def solve(self, freq_hz: float, amplitude_pp_m: float, initial=None, tolerance=1e-10, max_iterations=30):
        omega = 2 * np.pi * freq_hz
        amplitude = 0.5 * amplitude_pp_m
        coefficients = np.zeros(3 * self.width) if initial is None else np.array(initial, dtype=float).reshape(-1)
        scale = np.repeat(self._scale(amplitude, omega), self.width)
        iterations = 0
        for _ in range(max_iterations):
            residual, jacobian = self._residual(coefficients, omega, amplitude, True)
            norm = np.abs(residual / (scale * omega)).max()
            if norm < tolerance:
                break
            step = np.linalg.solve(jacobian, -residual)
            damping = 1.0
            for _ in range(8):
                trial = coefficients + damping * step
                trial_norm = np.abs(self._residual(trial, omega, amplitude, False)[0] / (scale * omega)).max()
                if trial_norm < norm:
                    break
                damping *= 0.5
            coefficients = trial
            iterations += 1
        else:
            raise RuntimeError(f"harmonic balance did not converge at {freq_hz:g} Hz (residual {norm:.1e})")
        s = self.model.spec
        p1 = coefficients[: self.width]
        # F_T = k_r x + b_r x' + A_r p_1; x = X_a sin: first harmonic of F_T over that of x (sin convention).
        # a cos + b sin is the phasor b + i a in the sine convention of x.
        first = s.piston_area * (p1[2] + 1j * p1[1]) + (s.k_r + 1j * omega * s.b_r) * amplitude
        return HarmonicSolution(
            freq_hz, amplitude_pp_m, self.harmonics, coefficients.reshape(3, self.width),
            complex(first / amplitude), iterations, float(norm),
        )  # fmt: skip


def _compliance(spec, p1):
    from hydromount.mounts.fluid import _STAGE_BLEND_PA, vacuum_stage_weight

    weight = vacuum_stage_weight(p1, spec.vacuum_pressure, _STAGE_BLEND_PA)
    return spec.top_compliance * (1.0 + (spec.vacuum_compliance_ratio - 1.0) * weight)


def _top_volume(spec, p1):
    from hydromount.mounts.fluid import _STAGE_BLEND_PA, stage_integral

    return np.array(
        [
            stage_integral(
                value, spec.top_compliance, spec.vacuum_compliance_ratio, spec.vacuum_pressure, _STAGE_BLEND_PA
            )
            for value in p1
        ]
    )
