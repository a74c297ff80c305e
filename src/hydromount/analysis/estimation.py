"""Quasi-linear parameters from dynamic stiffness spectra (the method of the paper's ref. [3],
reconstructed): fit the quasi-linear model's K* to K*(f) measured at one excitation amplitude.

The quasi-linear model (Fig. 1(c), blocked base, with ref. [3]'s F_T ~= F) has

    K*(w) = k_r + i w b_r + k_1 (i w b_ie - w^2 m_ie) / (k_1 - w^2 m_ie + i w b_ie).

The five parameters are found by least squares on the complex misfit relative to |K*_measured|
at every frequency (so that magnitude and loss angle weigh alike across the band), in log
parameters (all stay positive), from several starting points built from the data's asymptotes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

PARAMETERS = ("k_r", "b_r", "k_1", "b_ie", "m_ie")
UNITS = {"k_r": "N/m", "b_r": "N*s/m", "k_1": "N/m", "b_ie": "N*s/m", "m_ie": "kg"}


def quasi_linear_stiffness(freq_hz, k_r, b_r, k_1, b_ie, m_ie) -> np.ndarray:
    """K*(f) [N/m] of the quasi-linear model (module docstring)."""
    omega = 2 * np.pi * np.asarray(freq_hz, dtype=float)
    track = 1j * omega * b_ie - omega**2 * m_ie
    return k_r + 1j * omega * b_r + k_1 * track / (k_1 + track)


@dataclass(frozen=True)
class QuasiLinearFit:
    """Fitted parameters (SI) and the fit's rms relative misfit [-]."""

    k_r: float
    b_r: float
    k_1: float
    b_ie: float
    m_ie: float
    rms_relative_misfit: float

    def as_dict(self) -> dict[str, float]:
        return {name: getattr(self, name) for name in PARAMETERS}


def fit_quasi_linear(freq_hz, stiffness_N_per_m) -> QuasiLinearFit:
    """Fit the five quasi-linear parameters to a complex dynamic stiffness spectrum."""
    freq_hz = np.asarray(freq_hz, dtype=float)
    measured = np.asarray(stiffness_N_per_m, dtype=complex)
    if len(freq_hz) < 5:
        raise ValueError(f"need at least 5 frequencies to fit 5 parameters, got {len(freq_hz)}")
    weight = 1.0 / np.abs(measured)

    def residual(log_parameters):
        model = quasi_linear_stiffness(freq_hz, *np.exp(log_parameters))
        misfit = (model - measured) * weight
        return np.concatenate([misfit.real, misfit.imag])

    # Starting points from the asymptotes: K*(0) = k_r, K*(inf) = k_r + k_1; the loss-angle peak
    # sits near the track resonance sqrt(k_1 / m_ie).
    k_r0 = max(measured.real[0], 1.0)
    k_10 = max(measured.real.max() - k_r0, 0.1 * k_r0)
    omega_peak = 2 * np.pi * freq_hz[np.argmax(np.angle(measured))]
    m_ie0 = k_10 / omega_peak**2
    b_r0 = max(measured.imag[0] / (2 * np.pi * freq_hz[0]), 1.0)
    best = None
    for zeta in (0.1, 0.3, 1.0):
        b_ie0 = 2 * zeta * np.sqrt(k_10 * m_ie0)
        start = np.log([k_r0, b_r0, k_10, b_ie0, m_ie0])
        solution = least_squares(residual, start, method="lm", xtol=1e-12, ftol=1e-12, max_nfev=20000)
        if best is None or solution.cost < best.cost:
            best = solution
    values = np.exp(best.x)
    rms = float(np.sqrt(2 * best.cost / len(freq_hz)))
    return QuasiLinearFit(*values, rms_relative_misfit=rms)
