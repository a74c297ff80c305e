"""Assemble a vehicle and a mount sub-system into one mechanical network: M, C, K.

The vehicle is a list of lumped masses (nodes) and Voigt connections (a spring and a dashpot in
parallel) between two nodes or between a node and the rigid ``ground``, as in finite-element and
multibody codes: no matrix is written by hand. A mount sub-system contributes its own internal
nodes (the quasi-linear mount's inertia-track mass m_ie) and elements; the 6- and 7-DOF models of
Table 1 are then the same vehicle with a different mount plugged into the same slot, and their
DOF counts are computed here, not typed.

The equations of motion of the assembled network are M x'' + C x' + K x = f, x upward [m], SI.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from hydromount.params import GROUND, VehicleSpec


@dataclass(frozen=True)
class Node:
    """A lumped mass with one vertical DOF. ``role`` is engine, body, wheel or mount_fluid."""

    name: str
    label: str
    role: str
    mass_kg: float
    position_m: float
    owner: str = "vehicle"


@dataclass(frozen=True)
class VoigtElement:
    """Spring k [N/m] and dashpot c [N-s/m] in parallel between nodes ``a`` and ``b``, and
    optionally an inerter of inertance [kg] (force = inertance * relative acceleration).

    ``b`` may be :data:`~hydromount.params.GROUND`. Any coefficient may be zero (b_ie of the
    quasi-linear mount is a pure dashpot, k_1 a pure spring). The inerter models a fluid mass whose
    inertia acts on its motion relative to the mount housing (paper_notes.md, A4).
    """

    name: str
    symbol: str
    a: str
    b: str
    stiffness_N_per_m: float
    damping_Ns_per_m: float
    owner: str = "vehicle"
    inertance_kg: float = 0.0


@dataclass(frozen=True)
class ComplexStiffnessElement:
    """A massless two-terminal element given by its complex dynamic stiffness K*(f) [N/m].

    This is how the direct-inversion method brings a measured mount into the vehicle: the same
    force ``K*(f) (x_a - x_b)`` acts on both ends (the paper's F_T ~= F). ``stiffness`` maps an
    array of frequencies [Hz] to complex stiffnesses [N/m]. Such an element exists only in the
    frequency domain: a network that has one has no modes and no time response.
    """

    name: str
    symbol: str
    a: str
    b: str
    stiffness: Callable[[np.ndarray], np.ndarray]
    valid_range_hz: tuple[float, float] = (0.0, float("inf"))
    """Frequencies [Hz] where ``stiffness`` is defined (a table's range: no extrapolation)."""
    owner: str = "mount"


@dataclass(frozen=True)
class ClearanceElement:
    """A non-linear two-terminal mount element with internal states (fluid pressures and flows, or
    the approximate model's m_ie and m_de), between the engine ``a`` and the body ``b``.

    ``model`` is a :class:`~hydromount.mounts.clearance.ClearanceModel` written for the blocked-base
    rig; in the vehicle its piston displacement is the mount's compression x = x_b - x_a [m] (the
    engine moving down onto the body), and its transmitted force F_T [N] pushes the engine up and
    the body down (Eqs. 13-16; paper_notes.md, A17). ``internal_dof`` is the number of DOFs of its
    linearisation (the inertia-track and decoupler fluid columns, Table 1's "+2")."""

    name: str
    symbol: str
    a: str
    b: str
    model: object
    internal_dof: int
    owner: str = "mount"


@dataclass(frozen=True)
class MountContribution:
    """What a mount sub-system adds to the network: internal nodes and elements."""

    nodes: tuple[Node, ...] = ()
    elements: tuple[VoigtElement, ...] = ()
    complex_elements: tuple[ComplexStiffnessElement, ...] = ()
    clearance_elements: tuple[ClearanceElement, ...] = ()


@dataclass(frozen=True)
class Network:
    """Nodes and elements of an assembled model, with its matrices in SI.

    ``dof_names`` orders the rows of M, C and K: the vehicle's masses in file order, then the
    mount's internal nodes. Nothing downstream depends on that order (see the renumbering test).
    """

    name: str
    nodes: tuple[Node, ...]
    elements: tuple[VoigtElement, ...]
    mount_kind: str = ""
    mount_name: str = ""
    complex_elements: tuple[ComplexStiffnessElement, ...] = ()
    clearance_elements: tuple[ClearanceElement, ...] = ()
    mass_matrix: np.ndarray = field(init=False, repr=False)
    damping_matrix: np.ndarray = field(init=False, repr=False)
    stiffness_matrix: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        names = [n.name for n in self.nodes]
        if len(set(names)) != len(names):
            raise ValueError(f"duplicate node names in network {self.name!r}: {names}")
        index = {name: i for i, name in enumerate(names)}
        n = len(names)
        mass = np.diag([node.mass_kg for node in self.nodes]).astype(float)
        damping = np.zeros((n, n))
        stiffness = np.zeros((n, n))
        for element in (*self.elements, *self.complex_elements, *self.clearance_elements):
            for node in (element.a, element.b):
                if node != GROUND and node not in index:
                    raise ValueError(f"element {element.name!r} names unknown node {node!r}")
        for element in self.elements:
            ends = self.element_ends(element)
            stamp_two_terminal(stiffness, ends, element.stiffness_N_per_m)
            stamp_two_terminal(damping, ends, element.damping_Ns_per_m)
            stamp_two_terminal(mass, ends, element.inertance_kg)
        object.__setattr__(self, "mass_matrix", mass)
        object.__setattr__(self, "damping_matrix", damping)
        object.__setattr__(self, "stiffness_matrix", stiffness)

    def element_ends(self, element) -> list[int]:
        """Matrix rows of an element's ends (one row for an element to ground)."""
        return [self.index(node) for node in (element.a, element.b) if node != GROUND]

    @property
    def dof_names(self) -> tuple[str, ...]:
        return tuple(node.name for node in self.nodes)

    @property
    def n_dof(self) -> int:
        """Number of mechanical DOFs of M, C, K (one per node)."""
        return len(self.nodes)

    @property
    def model_dof(self) -> int:
        """DOFs of the whole model: the nodes plus the internal DOFs of non-linear mount elements."""
        return self.n_dof + sum(element.internal_dof for element in self.clearance_elements)

    def require_linear(self, analysis: str) -> None:
        """Refuse ``analysis`` (modes, FRFs, exact responses) on a model with a non-linear mount,
        whose force M, C and K do not contain."""
        if self.clearance_elements:
            names = ", ".join(element.name for element in self.clearance_elements)
            raise ValueError(
                f"{analysis} needs a linear model, but {self.name!r} has the non-linear mount element(s) "
                f"{names}; use its time response (hydromount vehicle) or its linearisation"
            )

    def index(self, name: str) -> int:
        """Row of node ``name`` in the matrices."""
        try:
            return self.dof_names.index(name)
        except ValueError:
            raise KeyError(f"no DOF named {name!r}; DOFs are: {', '.join(self.dof_names)}") from None

    def node(self, name: str) -> Node:
        return self.nodes[self.index(name)]


def stamp_two_terminal(matrix: np.ndarray, ends: list[int], value) -> None:
    """Add a two-terminal element's [[1, -1], [-1, 1]] * value (or [value] to ground) in place.

    ``matrix`` may carry leading batch axes (one matrix per frequency) with ``value`` broadcast
    over them."""
    for i in ends:
        matrix[..., i, i] += value
    if len(ends) == 2:
        i, j = ends
        matrix[..., i, j] -= value
        matrix[..., j, i] -= value


def vehicle_nodes(vehicle: VehicleSpec) -> tuple[Node, ...]:
    return tuple(Node(name, spec.label, spec.role, spec.mass, spec.position) for name, spec in vehicle.masses.items())


def vehicle_elements(vehicle: VehicleSpec) -> tuple[VoigtElement, ...]:
    return tuple(
        VoigtElement(name, spec.symbol, spec.between[0], spec.between[1], spec.stiffness, spec.damping)
        for name, spec in vehicle.connections.items()
    )


def assemble(vehicle: VehicleSpec, mount) -> Network:
    """Plug a mount sub-system into the vehicle's mount slot: the network of Fig. 1(a).

    Parameters
    ----------
    vehicle : VehicleSpec
        From :func:`hydromount.load_vehicle`.
    mount : MountSubsystem
        From :func:`hydromount.mount_from_spec` (rubber: Fig. 1(b), quasi-linear: Fig. 1(c), or a
        non-linear mount whose Eqs. (13)-(16) the time integrators solve).

    Returns
    -------
    Network
        Nodes and elements with M, C, K in SI (``mass_matrix``, ``damping_matrix``,
        ``stiffness_matrix``) ordered by ``dof_names``.
    """
    nodes = vehicle_nodes(vehicle)
    by_name = {node.name: node for node in nodes}
    contribution = mount.contribution(by_name[vehicle.mount_slot.engine], by_name[vehicle.mount_slot.body])
    return Network(
        name=f"{vehicle.name} + {mount.name}",
        nodes=nodes + contribution.nodes,
        elements=vehicle_elements(vehicle) + contribution.elements,
        mount_kind=mount.kind,
        mount_name=mount.name,
        complex_elements=contribution.complex_elements,
        clearance_elements=contribution.clearance_elements,
    )
