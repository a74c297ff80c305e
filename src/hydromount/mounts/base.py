"""The interface every mount sub-system implements, and the factory from a validated spec."""

from __future__ import annotations

from abc import ABC, abstractmethod

from hydromount.network import MountContribution, Node


class MountSubsystem(ABC):
    """A mount between an engine node and a body node.

    A linear mount returns the nodes and Voigt elements it adds (:meth:`contribution`). The
    non-linear mounts (fluid model, Eqs. 1-6; approximate clearance model, Eqs. 7-12) will add
    first-order fluid states and event-driven forces through the same slot. DOF counts are read
    off the assembled network, never declared by the mount.
    """

    kind: str
    """Short machine name: ``rubber``, ``quasi_linear``, ..."""
    figure: str
    """The sub-figure of Fig. 1 that draws it."""
    name: str

    @abstractmethod
    def contribution(self, engine: Node, body: Node) -> MountContribution:
        """Nodes and elements this mount adds between ``engine`` and ``body``."""


def mount_from_spec(spec, nominal_amplitude_pp_m: float | None = None, estimator=None) -> MountSubsystem:
    """Build the mount sub-system that a validated mount spec describes: :func:`hydromount.mount_from_spec`
    (whose docstring gives ``spec``, ``nominal_amplitude_pp_m`` and what it returns) with the paper's
    reading's constants from the fluid model's quasi-linear estimate handed in as ``estimator``, which an
    approximate mount of that reading needs at a nominal amplitude
    (:func:`hydromount.mounts.rig_models.approximate_parameters`)."""
    from hydromount.mounts.nonlinear import ApproximateMount, FluidMount, HydraulicBushing
    from hydromount.mounts.quasi_linear import QuasiLinearMount
    from hydromount.mounts.rubber import RubberMount
    from hydromount.mounts.stiffness_table import StiffnessTableMount

    if spec.type == "approximate":
        return ApproximateMount(spec, nominal_amplitude_pp_m, estimator)
    builders = {
        "rubber": RubberMount,
        "quasi_linear": QuasiLinearMount,
        "dynamic_stiffness_table": StiffnessTableMount,
        "fluid": FluidMount,
        "hydraulic_bushing": HydraulicBushing,
    }
    return builders[spec.type](spec)
