"""The clearance model of a non-linear mount's parameter file: what the rig and the vehicle integrate.

An approximate mount (Eqs. 7-12) takes its effective constants from its fluid model in one of three
readings (``track_resistance``; paper_notes.md, A13, A18, A27):

- ``quasi_linear_estimate``, the paper's: k_1, b_ie and m_ie at the nominal amplitude X are those of
  the quasi-linear estimate of the fluid model's virtual measurement at X. The estimate runs the rig
  (steady-state shooting), which lives above this layer: the caller hands it in as ``estimator``
  (:mod:`hydromount.analysis.approximate_estimate` does, and builds the models with it);
- ``describing_function``: Table 5, b_ie the describing function of R_i(q) at :func:`nominal_track_flow`;
- ``flow_dependent``: Table 5 with the fluid model's R_i(q) law itself.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Protocol

import numpy as np

from hydromount.mounts.approximate import (
    ApproximateMountModel,
    EffectiveParameters,
    effective_parameters,
    nominal_track_flow,
)
from hydromount.mounts.bushing import HydraulicBushingModel
from hydromount.mounts.fluid import FluidMountModel
from hydromount.params import ApproximateMountSpec, FluidMountSpec, HydraulicBushingSpec

RIG_MODEL_SPECS = (FluidMountSpec, ApproximateMountSpec, HydraulicBushingSpec)
"""The specs :func:`rig_model` builds a clearance model of (the non-linear mounts)."""

ESTIMATED_CONSTANTS = ("k_1", "b_ie", "m_ie")
"""The effective constants the quasi-linear-estimate reading takes from the fit (paper_notes.md, A27)."""


class QuasiLinearConstants(Protocol):
    """What an estimator returns: the fitted quasi-linear constants [SI] (a
    :class:`hydromount.analysis.estimation.QuasiLinearFit` is one)."""

    k_1: float
    b_ie: float
    m_ie: float


class FluidEstimator(Protocol):
    """The quasi-linear estimate of a fluid model's rig K* at one amplitude [m, p-p]."""

    def __call__(self, fluid: FluidMountSpec, amplitude_pp_m: float) -> QuasiLinearConstants: ...


class EstimatorMissingError(ValueError):
    """An approximate mount of the quasi-linear-estimate reading was built without an estimator."""


def has_rig_model(spec) -> bool:
    """Whether ``spec`` is a non-linear mount that :func:`rig_model` builds (the rig's and the vehicle's
    time-domain solvers take it), rather than a linear one."""
    return isinstance(spec, RIG_MODEL_SPECS)


def estimated_parameters(fluid: FluidMountSpec, constants: QuasiLinearConstants) -> EffectiveParameters:
    """The quasi-linear-estimate reading's effective parameters (SI): Table 5 (laminar) with k_1, b_ie
    and m_ie the estimate's, and the top chamber one constant k_1: no vacuum stage and no free-gas
    bound, whose softening the estimate's k_1 already holds (paper_notes.md, A27). k_r, b_r, k_2 and
    the decoupler's m_de, b_de, l_ge stay Table 5's."""
    values = {name: float(getattr(constants, name)) for name in ESTIMATED_CONSTANTS}
    bad = {name: value for name, value in values.items() if not (np.isfinite(value) and value > 0.0)}
    if bad:
        raise ValueError(f"{fluid.name}: the quasi-linear estimate gave non-positive or non-finite {bad}")
    return replace(effective_parameters(fluid), **values, f1_vacuum=-np.inf, vacuum_ratio=1.0, gas_stroke=0.0)


def approximate_parameters(
    spec: ApproximateMountSpec, amplitude_pp_m: float, estimator: FluidEstimator | None = None
) -> EffectiveParameters:
    """The effective constants (SI) of an approximate mount at the nominal amplitude X [m, p-p], in the
    reading its file names (module docstring); b_de is scaled by ``b_de_scale``.

    X = 0 is the small-amplitude limit in every reading: Table 5 with the laminar resistances (the
    quasi-linear-estimate reading without its vacuum stage and gas, which X -> 0 never reaches), so
    the vehicle's linearisation needs no estimate. For X > 0 the quasi-linear-estimate reading needs
    ``estimator``; without one an :class:`EstimatorMissingError`."""
    fluid = spec.fluid
    if spec.track_resistance == "flow_dependent":
        # b_ie = A_r^2 (R_i0 + R_i1 |q_i|) with q_i = A_r x_ie': the fluid model's law itself.
        parameters = replace(
            effective_parameters(fluid), b_ie_per_speed=fluid.piston_area**3 * fluid.track_turbulent_resistance
        )
    elif spec.track_resistance == "describing_function":
        parameters = effective_parameters(fluid, nominal_track_flow(fluid, amplitude_pp_m))
    elif amplitude_pp_m == 0.0:
        parameters = replace(effective_parameters(fluid), f1_vacuum=-np.inf, vacuum_ratio=1.0, gas_stroke=0.0)
    elif estimator is None:
        raise EstimatorMissingError(
            f"{spec.name}: the quasi-linear-estimate reading's constants at X = {amplitude_pp_m * 1e3:g} mm p-p "
            "come from the fluid model's rig K*; build the model with hydromount.analysis.approximate_estimate "
            "(rig_model, mount_from_spec), which runs the estimate"
        )
    else:
        parameters = estimated_parameters(fluid, estimator(fluid, float(amplitude_pp_m)))
    if spec.b_de_scale != 1.0:
        parameters = replace(parameters, b_de=parameters.b_de * spec.b_de_scale)
    return parameters


def rig_model(spec, amplitude_pp_m: float, estimator: FluidEstimator | None = None):
    """The clearance model of a non-linear mount on the rig: :func:`hydromount.rig_model` (whose
    docstring gives ``spec``, ``amplitude_pp_m`` and what it returns) with the fluid model's
    quasi-linear estimate handed in as ``estimator`` ((fluid spec, X [m p-p]) -> fit), which the
    paper's reading of an approximate mount needs at X > 0 (:func:`approximate_parameters`); the
    mounts layer cannot run the rig itself."""
    if isinstance(spec, FluidMountSpec):
        return FluidMountModel(spec)
    if isinstance(spec, HydraulicBushingSpec):
        return HydraulicBushingModel(spec)
    if isinstance(spec, ApproximateMountSpec):
        return ApproximateMountModel(approximate_parameters(spec, amplitude_pp_m, estimator))
    raise TypeError(f"mount type {spec.type!r} has no rig model; use a fluid, approximate or bushing mount")
