"""The clearance model of a non-linear mount's parameter file: what the rig and the vehicle integrate."""

from __future__ import annotations

from hydromount.mounts.approximate import ApproximateMountModel, effective_parameters, nominal_track_flow
from hydromount.mounts.bushing import HydraulicBushingModel
from hydromount.mounts.fluid import FluidMountModel
from hydromount.params import ApproximateMountSpec, FluidMountSpec, HydraulicBushingSpec

RIG_MODEL_SPECS = (FluidMountSpec, ApproximateMountSpec, HydraulicBushingSpec)
"""The specs :func:`rig_model` builds a clearance model of (the non-linear mounts)."""


def has_rig_model(spec) -> bool:
    """Whether ``spec`` is a non-linear mount that :func:`rig_model` builds (the rig's and the vehicle's
    time-domain solvers take it), rather than a linear one."""
    return isinstance(spec, RIG_MODEL_SPECS)


def rig_model(spec, amplitude_pp_m: float):
    """The clearance model of a non-linear mount on the rig.

    Parameters
    ----------
    spec : FluidMountSpec, ApproximateMountSpec or HydraulicBushingSpec
        From :func:`hydromount.load_mount`.
    amplitude_pp_m : float
        Nominal amplitude [m, peak-to-peak] at which an approximate model's describing-function
        b_ie (Eqs. 11-12) is evaluated; the fluid model ignores it.

    Returns
    -------
    ClearanceModel
        What :func:`hydromount.steady_state` and the integrators take.
    """
    if isinstance(spec, FluidMountSpec):
        return FluidMountModel(spec)
    if isinstance(spec, HydraulicBushingSpec):
        return HydraulicBushingModel(spec)
    if isinstance(spec, ApproximateMountSpec):
        if spec.track_resistance == "flow_dependent":
            # b_ie = A_r^2 (R_i0 + R_i1 |q_i|) with q_i = A_r x_ie': the fluid model's law itself.
            parameters = effective_parameters(spec.fluid)
            parameters = type(parameters)(
                **{
                    **parameters.__dict__,
                    "b_ie_per_speed": spec.fluid.piston_area**3 * spec.fluid.track_turbulent_resistance,
                }
            )
        else:
            parameters = effective_parameters(spec.fluid, nominal_track_flow(spec.fluid, amplitude_pp_m))
        if spec.b_de_scale != 1.0:
            parameters = type(parameters)(**{**parameters.__dict__, "b_de": parameters.b_de * spec.b_de_scale})
        return ApproximateMountModel(parameters)
    raise TypeError(f"mount type {spec.type!r} has no rig model; use a fluid, approximate or bushing mount")
