"""The paper's approximate model: its effective constants at the nominal amplitude X from the
quasi-linear estimate of the fluid model's virtual measurement at X (paper_notes.md, A27).

The paper takes the approximate model's amplitude-dependent parameters from the quasi-linear model
[3], which is estimated from the rig's K* at one amplitude (Fig. 8 -> Table 4). Here that estimate
is made of the fluid model (Eqs. 1-6) itself: its steady states on the rig at :data:`ESTIMATE_FREQS_HZ`
and amplitude X (Newton shooting), fitted by :func:`hydromount.analysis.estimation.fit_quasi_linear`;
:func:`hydromount.mounts.rig_models.estimated_parameters` puts the fit's k_1, b_ie, m_ie into Table 5.

This is the model factory for every approximate reading: :func:`rig_model` (the rig) and
:func:`mount_from_spec` (the vehicle) are the mounts layer's, with the estimator handed in; the
estimate runs once per (fluid parameters, amplitude) in a process (an in-memory cache, nothing on
disk), so the vehicle's nominal-amplitude search and Fig. 8's amplitudes reuse it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from hydromount.analysis.estimation import QuasiLinearFit, fit_quasi_linear
from hydromount.analysis.steady_state import RigDrive, SteadyStateSolver
from hydromount.mounts import mount_from_spec as _mount_from_spec
from hydromount.mounts.fluid import FluidMountModel
from hydromount.mounts.rig_models import approximate_parameters as _approximate_parameters
from hydromount.mounts.rig_models import rig_model as _rig_model
from hydromount.params import FluidMountSpec

ESTIMATE_FREQS_HZ = tuple(float(f) for f in np.linspace(1.0, 50.0, 15))
"""The virtual measurement's frequencies [Hz]: the calibration's (tools/calibrate_fluid_mount.py),
15 from 1 to 50 Hz, the band of Fig. 8 and of the paper's Table 4 estimate."""

CACHE_SIZE = 256
"""Estimates kept in memory (a vehicle's nominal-amplitude search takes some 20-40)."""


def fluid_stiffness(fluid: FluidMountSpec, amplitude_pp_m: float, freq_hz=ESTIMATE_FREQS_HZ) -> np.ndarray:
    """The fluid model's rig K*(f) [N/m, complex] at X [m, p-p]: steady-state shooting, each frequency
    started from the previous one's orbit (as :func:`hydromount.studies.nonlinear_mounts.stiffness_sweep`)."""
    solver = SteadyStateSolver(FluidMountModel(fluid), "shooting")
    previous, values = None, []
    for freq in freq_hz:
        previous = solver.solve(RigDrive(float(freq), float(amplitude_pp_m)), initial=previous)
        values.append(previous.dynamic_stiffness)
    return np.asarray(values, dtype=complex)


@lru_cache(maxsize=CACHE_SIZE)
def fluid_estimate(fluid: FluidMountSpec, amplitude_pp_m: float) -> QuasiLinearFit:
    """The quasi-linear estimate (k_r, b_r, k_1, b_ie, m_ie [SI] and the misfit) of the fluid model's
    virtual measurement at X [m, p-p], at :data:`ESTIMATE_FREQS_HZ`. Cached per (spec, X): the frozen
    spec hashes by its values, so two files with the same fluid parameters share an estimate."""
    if not (np.isfinite(amplitude_pp_m) and amplitude_pp_m > 0.0):
        raise ValueError(f"the estimate's amplitude must be positive and finite [m p-p], got {amplitude_pp_m!r}")
    return fit_quasi_linear(ESTIMATE_FREQS_HZ, fluid_stiffness(fluid, amplitude_pp_m))


def approximate_parameters(spec, amplitude_pp_m: float):
    """An approximate mount's effective constants at X [m, p-p] in its file's reading
    (:func:`hydromount.mounts.rig_models.approximate_parameters`, with :func:`fluid_estimate`)."""
    return _approximate_parameters(spec, amplitude_pp_m, fluid_estimate)


def rig_model(spec, amplitude_pp_m: float):
    """The clearance model of a non-linear mount on the rig, any approximate reading included.

    Parameters
    ----------
    spec : FluidMountSpec, ApproximateMountSpec or HydraulicBushingSpec
        From :func:`hydromount.load_mount`.
    amplitude_pp_m : float
        Nominal amplitude X [m, peak-to-peak] at which an approximate model's constants are evaluated
        (the paper's reading runs :func:`fluid_estimate` there); the fluid model and the bushing ignore it.

    Returns
    -------
    ClearanceModel
        What :func:`hydromount.steady_state` and the integrators take
        (:func:`hydromount.mounts.rig_models.rig_model` with :func:`fluid_estimate`).
    """
    return _rig_model(spec, amplitude_pp_m, fluid_estimate)


def mount_from_spec(spec, nominal_amplitude_pp_m: float | None = None):
    """Build the mount sub-system that a validated mount spec describes, any approximate reading included.

    Parameters
    ----------
    spec : MountSpec
        From :func:`hydromount.load_mount`.
    nominal_amplitude_pp_m : float, optional
        Mount amplitude [m, peak-to-peak] at which an approximate model (Eqs. 7-12) evaluates its
        constants (the paper's reading runs :func:`fluid_estimate` there); ignored by the other mounts.

    Returns
    -------
    MountSubsystem
        What :func:`hydromount.assemble` plugs into the vehicle's mount slot
        (:func:`hydromount.mounts.mount_from_spec` with :func:`fluid_estimate`).
    """
    return _mount_from_spec(spec, nominal_amplitude_pp_m, fluid_estimate)
