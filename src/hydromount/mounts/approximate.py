"""The approximate clearance model of the hydraulic mount, Eqs. (7)-(12), Fig. 6, on a blocked base.

Effective parameters come from the fluid model's physical ones through Table 5 (never typed
twice): m_ie = A_r^2 I_i, m_de = A_r^2 I_d, b_ie = A_r^2 R_i, b_de = A_r^2 R_d, k_1 = A_r^2 / C_1,
k_2 = A_r^2 / C_2, l_ge = l_g A_d / A_r. The model is linear in each state: its resistances and
compliances are constants, evaluated for the nominal excitation (the paper: "all non-linear
parameters are modeled as a function of the nominal excitation amplitude X"; paper_notes.md, A13).

States: x_ie, v_ie (absolute displacement and velocity of m_ie), x_de, v_de (displacement and
velocity of m_de relative to m_ie, 0 <= x_de <= l_ge), W, D (input work and dissipation).

    decoupled (8b):  m_de (x_de'' + x_ie'') + b_de x_de' = F_1 - F_2
              (9b):  m_ie x_ie'' + b_ie x_ie' = b_de x_de'
    coupled  (10b):  (m_ie + m_de) x_ie'' + b_ie x_ie' = F_1 - F_2,  x_de = 0 or l_ge
    F_1 = k_1 (x - x_ie - x_de),  F_2 = k_2 (x_ie + x_de),  F_T = k_r x + b_r x' + F_1   (11)

F_1 and F_2 use x_ie + x_de in both states, as Eqs. (8)-(9) and (11) do; Eq. (10b) as printed
uses x_ie alone, which at the upper stop would shift both springs by l_ge (paper_notes.md, A12).
The top chamber keeps the fluid model's two stages: F_1 is integrated as a state,
dF_1/dt = k_1(F_1) (x' - x_ie' - x_de'), with k_1 divided by the vacuum ratio below A_r p_v; a constant
k_1 cannot follow the fluid model where the vacuum stage is reached (paper_notes.md, A16).

Contact force. In the coupled state m_de rides on m_ie; the force N that m_de exerts on m_ie
(positive upward, i.e. in +x_de) follows from the m_ie equation with x_de' = 0:

    N = m_ie x_ie'' + b_ie x_ie' = [m_ie (F_1 - F_2) + m_de b_ie x_ie'] / (m_ie + m_de).

At the upper stop N >= 0 keeps the contact, at the lower N <= 0. This is Eq. (12a) evaluated with
the acceleration of the coupled equations, and it is exactly the sign of the relative acceleration
that the free equations (8b)-(9b) would give at x_de' = 0: released when N changes sign, m_de
always moves away from the stop. Eq. (12b) drops the m_de term, and with it that guarantee.

Impact: plastic, momentum conserved: v_ie+ = v_ie + m_de v_de / (m_ie + m_de), v_de+ = 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hydromount.analysis.hybrid import FREE, LOWER, UPPER, ClearanceModel
from hydromount.mounts.fluid import _STAGE_BLEND_PA, stage_energy_integral, vacuum_stage_weight
from hydromount.params import FluidMountSpec


@dataclass(frozen=True)
class EffectiveParameters:
    """Table 5's effective parameters (SI) of a fluid mount, at a flow amplitude for R_i(q)."""

    k_r: float
    b_r: float
    k_1: float
    k_2: float
    m_ie: float
    m_de: float
    b_ie: float
    b_de: float
    l_ge: float
    f1_vacuum: float = -np.inf
    """F_1 = A_r p_v [N] below which the top chamber is in its vacuum stage (-inf: none)."""
    vacuum_ratio: float = 1.0
    """k_1 is divided by this in the vacuum stage (the fluid model's compliance ratio)."""
    f1_blend: float = 1.0
    """Width [N] of the smooth blend between the stages (A_r times the fluid model's 5 kPa)."""
    b_ie_per_speed: float = 0.0
    """With a flow-dependent track: b_ie = b_ie + b_ie_per_speed |x_ie'| [N s^2/m^2] (0: constant)."""


def effective_parameters(
    fluid: FluidMountSpec, track_flow_amplitude: float = 0.0, decoupler_flow_amplitude: float = 0.0
) -> EffectiveParameters:
    """Table 5. A turbulent resistance R_0 + R_1 |q| enters at its describing-function value
    R_0 + 8/(3 pi) R_1 Q for a harmonic flow of amplitude Q [m^3/s] (0: the laminar value)."""
    area_sq = fluid.piston_area**2
    r_i = fluid.track_resistance + 8 / (3 * np.pi) * fluid.track_turbulent_resistance * track_flow_amplitude
    r_d = fluid.decoupler_resistance + 8 / (3 * np.pi) * fluid.decoupler_turbulent_resistance * decoupler_flow_amplitude
    return EffectiveParameters(
        k_r=fluid.k_r,
        b_r=fluid.b_r,
        k_1=area_sq / fluid.top_compliance,
        k_2=area_sq / fluid.bottom_compliance,
        m_ie=area_sq * fluid.track_inertance,
        m_de=area_sq * fluid.decoupler_inertance,
        b_ie=area_sq * r_i,
        b_de=area_sq * r_d,
        l_ge=fluid.decoupler_gap * fluid.decoupler_area / fluid.piston_area,
        f1_vacuum=fluid.piston_area * fluid.vacuum_pressure,
        vacuum_ratio=fluid.vacuum_compliance_ratio,
        f1_blend=fluid.piston_area * _STAGE_BLEND_PA,
    )


class ApproximateMountModel(ClearanceModel):
    state_names = ("x_ie_m", "v_ie_m_per_s", "x_de_m", "v_de_m_per_s", "F1_N", "work_J", "dissipated_J")

    def __init__(self, parameters: EffectiveParameters):
        self.p = parameters
        self.gap_length = parameters.l_ge

    def initial_state(self) -> tuple[np.ndarray, str]:
        """At rest and in equilibrium, like the fluid model: the plate mid-gap and F_1 = F_2 = 0, so
        x_ie = -l_ge / 2 (x_ie's origin is where k_2 is relaxed with x_de = 0; paper_notes.md, A17)."""
        return np.array([-0.5 * self.gap_length, 0.0, 0.5 * self.gap_length, 0.0, 0.0, 0.0, 0.0]), FREE

    def top_stiffness(self, f1: float) -> float:
        """k_1(F_1) [N/m]: the two-stage top chamber of the fluid model, k_1 / ratio in the vacuum stage."""
        p = self.p
        weight = vacuum_stage_weight(f1, p.f1_vacuum, p.f1_blend)
        return p.k_1 / (1.0 + (p.vacuum_ratio - 1.0) * weight)

    def track_damping(self, v_ie: float) -> float:
        """b_ie [N-s/m]: constant, or the fluid model's R_i(q) law in effective form."""
        return self.p.b_ie + self.p.b_ie_per_speed * abs(v_ie)

    def elastic_forces(self, y, x) -> tuple[float, float]:
        """F_1 (a state: dF_1/dt = k_1(F_1) (x' - x_ie' - x_de')) and F_2 = k_2 (x_ie + x_de) [N]."""
        return y[4], self.p.k_2 * (y[0] + y[2])

    def derivative(self, t, y, mode, x, v):
        p = self.p
        v_ie, v_de = y[1], y[3]
        b_ie = self.track_damping(v_ie)
        f1, f2 = self.elastic_forces(y, x)
        force_t = p.k_r * x + p.b_r * v + f1
        if mode == FREE:
            a_ie = (p.b_de * v_de - b_ie * v_ie) / p.m_ie
            a_de = (f1 - f2 - p.b_de * v_de) / p.m_de - a_ie
            dissipated = b_ie * v_ie**2 + p.b_de * v_de**2
            df1 = self.top_stiffness(f1) * (v - v_ie - v_de)
            return np.array([v_ie, a_ie, v_de, a_de, df1, force_t * v, dissipated + p.b_r * v**2])
        a_ie = (f1 - f2 - b_ie * v_ie) / (p.m_ie + p.m_de)
        df1 = self.top_stiffness(f1) * (v - v_ie)
        return np.array([v_ie, a_ie, 0.0, 0.0, df1, force_t * v, b_ie * v_ie**2 + p.b_r * v**2])

    def contact_force(self, y, x) -> float:
        """N, the force m_de exerts on m_ie in the coupled state [N] (module docstring)."""
        p = self.p
        f1, f2 = self.elastic_forces(y, x)
        return (p.m_ie * (f1 - f2) + p.m_de * self.track_damping(y[1]) * y[1]) / (p.m_ie + p.m_de)

    def gap(self, y):
        return y[2]

    def pressing_force(self, t, y, mode, x, v):
        n = self.contact_force(y, x)
        return n if mode == UPPER else -n

    def impact(self, y, stop):
        p = self.p
        total = p.m_ie + p.m_de
        after = y.copy()
        after[1] = y[1] + p.m_de * y[3] / total
        after[3] = 0.0
        lost = 0.5 * p.m_ie * p.m_de / total * y[3] ** 2
        return after, lost

    def at_stop(self, y, stop):
        y = y.copy()
        y[2] = self.gap_length if stop == UPPER else 0.0
        if stop in (UPPER, LOWER):
            y[3] = 0.0
        return y

    def transmitted_force(self, t, y, x, v):
        return self.p.k_r * x + self.p.b_r * v + y[4]

    @property
    def rubber_stiffness_N_per_m(self) -> float:
        """k_r, the rubber path's stiffness [N/m]."""
        return self.p.k_r

    def stored_energy(self, y: np.ndarray, x: float) -> float:
        """Energy [J] held by the mount at state ``y`` and compression ``x`` [m]: k_r, the top chamber
        (the integral of F_1 dF_1 / k_1(F_1)), k_2 and the kinetic energy of m_ie and m_de (whose
        velocity is x_ie' + x_de', Eq. 8b)."""
        p = self.p
        top = float(stage_energy_integral(y[4], 1.0 / p.k_1, p.vacuum_ratio, p.f1_vacuum, p.f1_blend))
        return (
            0.5 * p.k_r * x**2
            + top
            + 0.5 * p.k_2 * (y[0] + y[2]) ** 2
            + 0.5 * p.m_ie * y[1] ** 2
            + 0.5 * p.m_de * (y[1] + y[3]) ** 2
        )

    def state_scale(self, amplitude_m: float) -> np.ndarray:
        energy = (self.p.k_r + self.p.k_1) * amplitude_m**2
        speed = amplitude_m * 2 * np.pi * 50.0
        return np.array([amplitude_m, speed, amplitude_m, speed, self.p.k_1 * amplitude_m, energy, energy])
