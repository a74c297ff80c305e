"""Tables 3 and 4 (and the same table for any vehicle and mount): one row per damped mode."""

from __future__ import annotations

import numpy as np
import pandas as pd

from hydromount.analysis.modal import complex_modes, kinetic_energy_fractions
from hydromount.analysis.mode_labels import label_modes
from hydromount.network import Network

# Drawing levels of the half-vehicle sketch (Figs. 2-3), by role: engine on top, wheels below
# the body, the mount's fluid mass beside the engine, between engine and body.
LEVEL_BY_ROLE = {"engine": 3.0, "mount_fluid": 2.2, "body": 1.4, "wheel": 0.0}


def modal_table(network: Network) -> pd.DataFrame:
    """Columns: index, mode, fn_hz, zeta_pct, damped_fn_hz, eigenvalue_re, eigenvalue_im
    [1/s], dominant_dof (largest kinetic-energy share) and ke_share_dominant [-]."""
    modal = complex_modes(network)
    labels = label_modes(network, modal)
    rows = []
    for index, (mode, label) in enumerate(zip(modal.modes, labels, strict=True), start=1):
        shares = kinetic_energy_fractions(network, mode)
        dominant = int(np.argmax(shares))
        rows.append(
            {
                "index": index,
                "mode": label,
                "fn_hz": mode.freq_hz,
                "zeta_pct": mode.zeta_pct,
                "damped_fn_hz": mode.damped_freq_hz,
                "eigenvalue_re": mode.eigenvalue.real,
                "eigenvalue_im": mode.eigenvalue.imag,
                "dominant_dof": network.dof_names[dominant],
                "ke_share_dominant": shares[dominant],
            }
        )
    for pole in modal.real_poles:
        rows.append(
            {
                "index": len(rows) + 1,
                "mode": "Overdamped (real pole)",
                "fn_hz": abs(pole) / (2 * np.pi),
                "zeta_pct": 100.0,
                "damped_fn_hz": 0.0,
                "eigenvalue_re": pole,
                "eigenvalue_im": 0.0,
                "dominant_dof": "",
                "ke_share_dominant": np.nan,
            }
        )
    return pd.DataFrame(rows)


def mode_shape_table(network: Network) -> pd.DataFrame:
    """Tidy complex mode shapes: one row per (mode, DOF), with what a sketch needs.

    Shapes are scaled so that the largest component of each mode is 1 + 0j; ``re``/``im`` are
    that complex amplitude, ``phase_deg`` its phase relative to the largest component.
    """
    modal = complex_modes(network)
    labels = label_modes(network, modal)
    rows = []
    for index, (mode, label) in enumerate(zip(modal.modes, labels, strict=True), start=1):
        shares = kinetic_energy_fractions(network, mode)
        for k, node in enumerate(network.nodes):
            value = complex(mode.shape[k])
            rows.append(
                {
                    "index": index,
                    "mode": label,
                    "fn_hz": mode.freq_hz,
                    "zeta_pct": mode.zeta_pct,
                    "dof": node.name,
                    "label": node.label,
                    "role": node.role,
                    "position_m": node.position_m,
                    "level": LEVEL_BY_ROLE.get(node.role, 1.0),
                    "re": value.real,
                    "im": value.imag,
                    "magnitude": abs(value),
                    "phase_deg": float(np.degrees(np.angle(value))),
                    "ke_share": shares[k],
                }
            )
    return pd.DataFrame(rows)


def element_table(network: Network) -> pd.DataFrame:
    """The network's connections (for drawing): name, symbol, a, b (``ground`` allowed)."""
    return pd.DataFrame(
        [
            {
                "name": e.name,
                "symbol": e.symbol,
                "a": e.a,
                "b": e.b,
                "stiffness_N_per_m": e.stiffness_N_per_m,
                "damping_Ns_per_m": e.damping_Ns_per_m,
            }
            for e in network.elements
        ]
    )
