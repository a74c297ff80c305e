"""Name each damped mode from its shape and energy, never from its index.

Two steps, so that the names stay right when a user changes the parameters:

1. Classify the modes of the *conservative* network (C = 0). Their shapes are real, so the kinetic
   energy shares and sign patterns are unambiguous:

   * kinetic energy mostly in one wheel         -> "<Front|Rear> wheel hop" (by wheel position);
   * mostly in the body masses                  -> by the sign pattern of the body masses ordered
     front to rear: all one sign "Vehicle bounce", ends opposite "Vehicle pitch", the middle
     opposite both ends "Body bending";
   * mostly in the engine and the mount's fluid -> "Engine bounce" when the engine moves most;
     when the mount's fluid mass moves most, "Coupled mode I (in phase)" or "Coupled mode II (out
     of phase)" from the sign of m_ie relative to m_1 (the paper's Fig. 3).

2. Turn the damping on, C(alpha) = alpha C for alpha from 0 to 1, and follow every eigenvalue
   continuously; each damped mode inherits the name of the conservative mode it grew from.

Step 2 matters. With the quasi-linear mount the vehicle pitch and the out-of-phase coupled mode lie
1 Hz apart and are strongly mixed by b_ie: no single energy or phase rule on the damped shapes
separates them (the damped 15.6 Hz mode even carries less body energy than the 16.6 Hz one), but
the continuation does, and it gives the paper's labels (paper_notes.md, A6).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
from scipy.optimize import linear_sum_assignment

from hydromount.analysis.modal import ModalResult, state_matrix
from hydromount.network import Network

# Body masses with a smaller share of the largest body amplitude are ignored in sign patterns.
_SIGN_THRESHOLD = 0.1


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
    masses = np.diag(network.mass_matrix)
    kinetic = masses * shape**2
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
        largest = int(np.argmax(np.abs(shape) * np.isin(roles, ["engine", "mount_fluid"])))
        if roles[largest] != "mount_fluid":
            return "Engine bounce"
        engine = [i for i, r in enumerate(roles) if r == "engine"][0]
        in_phase = shape[engine] * shape[largest] > 0
        return "Coupled mode I (in phase)" if in_phase else "Coupled mode II (out of phase)"
    wheels = sorted((node.position_m, node.name) for node in network.nodes if node.role == "wheel")
    if len(wheels) == 1:
        return "Wheel hop"
    return "Front wheel hop" if dominant == wheels[0][1] else "Rear wheel hop"


def _eigenvalues(network: Network, damping_scale: float) -> np.ndarray:
    a = state_matrix(network)
    n = network.n_dof
    if damping_scale != 1.0:
        a = a.copy()
        a[n:, n:] *= damping_scale
    return scipy.linalg.eigvals(a)


def _continue_eigenvalues(network: Network, start: np.ndarray, max_steps: int = 20000) -> np.ndarray:
    """Follow the eigenvalues ``start`` (those of alpha = 0) to alpha = 1; returns them in the
    same order. Steps shrink until no eigenvalue moves more than a quarter of the smallest gap
    between eigenvalues, so that the nearest-neighbour assignment cannot swap two branches."""
    current = start.copy()
    alpha, step = 0.0, 0.02
    for _ in range(max_steps):
        if alpha >= 1.0:
            return current
        trial_alpha = min(1.0, alpha + step)
        trial = _eigenvalues(network, trial_alpha)
        distance = np.abs(current[:, None] - trial[None, :])
        rows, cols = linear_sum_assignment(distance)
        moved = distance[rows, cols].max()
        gaps = np.abs(current[:, None] - current[None, :]) + np.diag(np.full(len(current), np.inf))
        gap = gaps.min()
        # Repeated eigenvalues (gap ~ 0, e.g. symmetric user models) cannot be told apart by
        # continuity; accept the step there rather than shrink forever.
        if moved <= 0.25 * gap or step < 1e-6 or gap < 1e-9 * max(1.0, np.abs(current).max()):
            ordered = np.empty_like(trial)
            ordered[rows] = trial[cols]
            current, alpha = ordered, trial_alpha
            step = min(step * 1.5, 0.05)
        else:
            step /= 2
    raise RuntimeError(f"mode continuation did not reach alpha = 1 in {max_steps} steps")


def label_modes(network: Network, modal: ModalResult) -> list[str]:
    """Names for ``modal.modes`` (the damped modes of ``network``), in the same order."""
    omega_sq, shapes = scipy.linalg.eigh(network.stiffness_matrix, network.mass_matrix)
    omega = np.sqrt(np.clip(omega_sq, 0.0, None))
    names = [classify_conservative_mode(network, shapes[:, k]) for k in range(len(omega))]
    # Conservative eigenvalues are +/- i omega; track both halves of each pair.
    start = np.concatenate([1j * omega, -1j * omega])
    start_names = names + names
    final = _continue_eigenvalues(network, start)
    labels = []
    for mode in modal.modes:
        k = int(np.argmin(np.abs(final - mode.eigenvalue)))
        labels.append(start_names[k])
    return _disambiguate(labels)


def _disambiguate(labels: list[str]) -> list[str]:
    """Keep names unique: a second mode of the same kind becomes "<name> (2)"."""
    seen: dict[str, int] = {}
    result = []
    for label in labels:
        seen[label] = seen.get(label, 0) + 1
        result.append(label if seen[label] == 1 else f"{label} ({seen[label]})")
    return result
