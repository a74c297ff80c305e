"""Name each damped mode from its shape and energy, never from its index.

Two steps, so that the names stay right when a user changes the parameters:

1. Classify the modes of the *conservative* network (C = 0). Their shapes are real, so the kinetic
   energy shares and sign patterns are unambiguous:

   * kinetic energy mostly in one wheel         -> "<Front|Rear> wheel hop" (by wheel position);
   * mostly in the body masses                  -> by the sign pattern of the body masses ordered
     front to rear: all one sign "Vehicle bounce", ends opposite "Vehicle pitch", the middle
     opposite both ends "Body bending";
   * mostly in the engine and the mount's fluid -> "Engine bounce", unless the fluid mass m_ie
     carries a quarter or more of that energy: then "Coupled mode I (in phase)" or "Coupled mode II
     (out of phase)" from the sign of m_ie relative to m_1 (the paper's Fig. 3).

   "Mostly" means the group (engine unit, body, one wheel) with the largest share.

2. Turn the damping on, C(alpha) = alpha C for alpha from 0 to 1, and follow every eigenvalue
   continuously; each damped mode inherits the name of the conservative mode it grew from. If the
   path cannot be followed (nearly coincident eigenvalues), each damped shape is classified directly
   and its name says "(shape-based)".

Step 2 matters. With the quasi-linear mount the vehicle pitch and the out-of-phase coupled mode lie
1 Hz apart and are strongly mixed by b_ie: no single energy or phase rule on the damped shapes
separates them (the damped 15.6 Hz mode even carries less body energy than the 16.6 Hz one), but
the continuation from the undamped modes does, and it gives the paper's labels. That is a choice
of starting point: continuing from b_ie -> infinity instead gives the opposite names for that pair
(paper_notes.md, A6).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
from scipy.optimize import linear_sum_assignment

from hydromount.analysis.modal import ModalResult, kinetic_energy_by_node, state_matrix
from hydromount.network import Network

# An eigenvalue with |Im| below this fraction of its modulus is treated as real.
_REAL_AXIS_TOL = 1e-9

# Body masses with a smaller share of the largest body amplitude are ignored in sign patterns.
_SIGN_THRESHOLD = 0.1
# Share of the engine unit's (engine + mount fluid) kinetic energy the fluid must carry for a
# "coupled" mode; mount D's undamped coupled modes have 0.35 and 0.63.
_COUPLED_ENERGY_SHARE = 0.25


def _sign_pattern_label(values: np.ndarray) -> str:
    """Name a body-dominated shape from its body amplitudes ordered front to rear."""
    scale = np.max(np.abs(values))
    signs = [np.sign(v) for v in values if abs(v) > _SIGN_THRESHOLD * scale]
    front, rear = signs[0], signs[-1]
    if front != rear:
        return "Vehicle pitch"
    if any(s != front for s in signs[1:-1]):
        return "Body bending"
    return "Vehicle bounce"


def classify_conservative_mode(network: Network, shape: np.ndarray) -> str:
    """Name of one real mode shape of the undamped network (step 1 of the module docstring)."""
    kinetic = kinetic_energy_by_node(network, shape)
    roles = [node.role for node in network.nodes]
    groups: dict[str, float] = {}
    for i, node in enumerate(network.nodes):
        key = node.name if node.role == "wheel" else ("engine" if node.role in ("engine", "mount_fluid") else "body")
        groups[key] = groups.get(key, 0.0) + kinetic[i]
    dominant = max(groups, key=groups.get)
    if dominant == "body":
        body = sorted((node.position_m, i) for i, node in enumerate(network.nodes) if node.role == "body")
        return _sign_pattern_label(np.array([shape[i] for _, i in body]))
    if dominant == "engine":
        # Decide by energy, not amplitude: undamped, m_ie hangs on k_1 alone and always out-moves
        # the engine, even when it is so light that it carries no energy. The mount's fluid masses
        # must carry at least a quarter of the engine unit's kinetic energy for a coupled mode.
        fluid = [i for i, r in enumerate(roles) if r == "mount_fluid"]
        if not fluid or kinetic[fluid].sum() < _COUPLED_ENERGY_SHARE * groups["engine"]:
            return "Engine bounce"
        engine = roles.index("engine")
        largest = max(fluid, key=lambda i: abs(shape[i]))
        in_phase = shape[engine] * shape[largest] > 0
        return "Coupled mode I (in phase)" if in_phase else "Coupled mode II (out of phase)"
    wheels = sorted((node.position_m, node.name) for node in network.nodes if node.role == "wheel")
    if len(wheels) == 1:
        return "Wheel hop"
    return "Front wheel hop" if dominant == wheels[0][1] else "Rear wheel hop"


def _eigenvalues(a: np.ndarray, n: int, damping_scale: float) -> np.ndarray:
    """Eigenvalues of the state matrix ``a`` (of ``n`` DOFs) with its damping block scaled."""
    if damping_scale != 1.0:
        a = a.copy()
        a[n:, n:] *= damping_scale
    return scipy.linalg.eigvals(a)


def _continue_eigenvalues(network: Network, start: np.ndarray, max_steps: int = 20000) -> np.ndarray | None:
    """Follow the upper-half-plane eigenvalues ``start`` (those of alpha = 0) to alpha = 1.

    Returns them in the same order, NaN for a branch that reached the real axis on the way (it
    became an overdamped motion, which gets no name), or None if the path cannot be followed. A
    step is accepted when every branch moved less than a quarter of the distance from where it
    landed to the nearest other eigenvalue, so that no two branches can be swapped."""
    current = start.astype(complex).copy()
    a, n = state_matrix(network), network.n_dof  # once: only the damping block's scale changes
    # Start tiny and grow geometrically: a very large damper (b_ie -> infinity) changes the
    # eigenvalues completely already at alpha ~ 1e-9.
    alpha, step = 0.0, 1e-12
    for _ in range(max_steps):
        if alpha >= 1.0:
            return current
        active = np.flatnonzero(~np.isnan(current))
        trial_alpha = min(1.0, alpha + step)
        trial = _eigenvalues(a, n, trial_alpha)
        candidates = trial[trial.imag >= -_REAL_AXIS_TOL * np.abs(trial)]
        distance = np.abs(current[active][:, None] - candidates[None, :])
        rows, cols = linear_sum_assignment(distance)
        moved = distance[rows, cols]
        spacing = np.abs(candidates[:, None] - candidates[None, :]) + np.diag(np.full(len(candidates), np.inf))
        clearance = spacing[cols].min(axis=1)
        landed = candidates[cols]
        real = np.abs(landed.imag) <= _REAL_AXIS_TOL * np.abs(landed)
        # Near the point where a pair meets on the real axis and splits, a branch moves fast and its
        # nearest neighbour is its own sibling: which of the two it lands on does not matter, since
        # either way it has become an overdamped motion.
        reaches_axis = real & (np.abs(current[active[rows]].imag) <= 2 * moved)
        if np.all((moved <= 0.25 * clearance) | reaches_axis):
            current[active[rows]] = np.where(real, np.nan, landed)
            alpha = trial_alpha
            step = min(step * 2.0, 0.05)
        else:
            step /= 2
            if step < 1e-18:
                return None
    return None


def _shape_based_labels(network: Network, modal: ModalResult) -> list[str]:
    """Fallback when the continuation fails: classify each damped shape directly (its real part,
    with the largest component made real) and say so in the name."""
    return [f"{classify_conservative_mode(network, mode.shape.real)} (shape-based)" for mode in modal.modes]


def label_modes(network: Network, modal: ModalResult) -> list[str]:
    """Names for ``modal.modes`` (the damped modes of ``network``), in the same order."""
    omega_sq, shapes = scipy.linalg.eigh(network.stiffness_matrix, network.mass_matrix)
    omega = np.sqrt(np.clip(omega_sq, 0.0, None))
    names = [classify_conservative_mode(network, shapes[:, k]) for k in range(len(omega))]
    # Conservative eigenvalues are +/- i omega; the upper half plane carries one of each pair.
    final = _continue_eigenvalues(network, 1j * omega)
    if final is None:
        return _disambiguate(_shape_based_labels(network, modal))
    labels = []
    for mode in modal.modes:
        k = int(np.nanargmin(np.abs(final - mode.eigenvalue)))
        labels.append(names[k])
    return _disambiguate(labels)


def _disambiguate(labels: list[str]) -> list[str]:
    """Keep names unique: a second mode of the same kind becomes "<name> (2)"."""
    seen: dict[str, int] = {}
    result = []
    for label in labels:
        seen[label] = seen.get(label, 0) + 1
        result.append(label if seen[label] == 1 else f"{label} ({seen[label]})")
    return result
