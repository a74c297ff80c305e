"""Harmonic balance with the decoupler's clearance: alternating frequency-time (AFT) with a dynamic
Lagrangian contact (DLFT, Nacivet et al. 2003) for the plate between its two stops.

Both clearance models are written with the plate's gap coordinate u as an unknown series with a
second-order equation, the only one the stops' reaction lambda enters:

    fluid (free decoupler), u = V_d:     I_d u'' + R_d(u') u' - (p_1 - p_2) = lambda
    approximate, u = x_de:    m_de (u'' + x_ie'') + b_de u' - (F_1 - F_2) = lambda

(the fluid model's other unknowns p_1, p_2, q_i with Eqs. 2, 3, 5 and q_d = u'; the approximate
model's x_ie, F_1 with the sum of Eqs. 8b and 9b, which lambda leaves, and dF_1/dt = k_1(F_1)
(x' - x_ie' - u')). lambda is the stops' force on the plate in +u: <= 0 at the upper stop u = U, >= 0
at the lower u = 0, zero in between. In the coupled state of the approximate model it is minus the
contact force N of :meth:`ApproximateMountModel.contact_force`.

DLFT. From the current series, lambda_X(t) = (left side) is the force the plate's equation needs at
each sample; the contact law is applied to the prediction lambda_X - eps g(t), g the penetration:

    upper contact where lambda_X - eps (u - U) < 0:   lambda = lambda_X - eps (u - U)
    lower contact where lambda_X - eps u > 0:          lambda = lambda_X - eps u
    free elsewhere:                                    lambda = 0

and the plate's residual is the projection of lambda_X - lambda: eps (u - U) or eps u at samples in
contact, lambda_X at free ones. A solution has the plate on its stop (no penetration, no velocity)
where the prediction presses it there and the free equation elsewhere: the stop's force is a Lagrange
multiplier, not a spring, so eps (the "penalty-like" coefficient, relative to the top chamber's
stiffness 1 / C_1 or k_1) only steers Newton; the converged K* depends on it only through the
truncation (tested). Newton is semismooth (the active set follows the samples); the time-domain
Jacobian of the smooth terms is by finite differences at every sample at once, as in
:mod:`hydromount.analysis.harmonic_balance`.

Means. The chambers' conserved quantity (V_1(p_1) + C_2 p_2 - A_r x; G(F_1) + x_ie + x_de - x) is
held at its value at rest, 0, by an equation replacing the mean of Eq. 3 (of the F_1 equation), as in
:class:`~hydromount.analysis.harmonic_balance.FixedDecouplerBalance`. While the plate never reaches a
stop its mean position is undetermined (paper_notes.md, A14); Newton's steps are least-squares steps
with that direction cut off, so it stays where the start (mid-gap) put it.

Impacts. The event-driven models make the plate's impact plastic (the decoupler flow stops, its
kinetic energy is lost). A band-limited series cannot jump; the balance has no impact law, only the
non-penetration and zero velocity in contact. The energy the event-driven impacts take is 6e-5 to 4e-3
of the work per cycle for mount D (measured at four points, paper_notes.md, A20), and the two
descriptions give the same K* to within the truncation error (tested).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from hydromount.analysis.blas_threads import one_blas_thread
from hydromount.analysis.harmonic_balance import _basis
from hydromount.mounts.approximate import ApproximateMountModel
from hydromount.mounts.fluid import _STAGE_BLEND_PA, FluidMountModel, stage_integral, vacuum_stage_weight

DEFAULT_HARMONICS = 60
DEFAULT_EPSILON = 1.0
SMOOTHING_STEP = 0.5
"""Decades of the smoothing per stage of the start (halved on failure)."""
SMOOTHING_TRY = 1e-3
"""DLFT is tried from every smoothed stage at or below this."""
SMOOTHING_FLOOR = 1e-10
LSTSQ_RCOND = 1e-10
NONMONOTONE_MEMORY = 1


@dataclass(frozen=True)
class ContactHarmonicSolution:
    freq_hz: float
    amplitude_pp_m: float
    harmonics: int
    epsilon: float
    coefficients: np.ndarray
    """(n_unknowns, 2 H + 1): c_0, a_1, b_1, ..., a_H, b_H of each unknown series."""
    dynamic_stiffness: complex
    newton_iterations: int
    residual: float
    contact_fraction: float
    """Share of the samples with the plate at a stop (DLFT's active set)."""
    max_penetration: float
    """Largest excursion of the plate's series beyond a stop, over the gap length (on 8x the samples)."""
    switches_per_period: float
    """Changes of the active set (free <-> at a stop) over the samples of one period."""
    smoothing: float = 0.0
    """0: the exact DLFT contact. Else DLFT's Newton did not settle (its active set cycling at a sample
    that grazes a stop) and this is the smoothed balance with the least smoothing mu reached (relative
    to the plate equation's scale); ``residual`` is then the exact DLFT residual of that solution."""

    @property
    def open_fraction(self) -> float:
        return 1.0 - self.contact_fraction


class _FluidSystem:
    """The fluid model with a free decoupler: unknowns p_1, p_2, q_i, u = V_d; equations 2, 3, 5, plate."""

    names = ("p1", "p2", "q_i", "V_d")
    plate = 3
    replaced = 1  # the mean of Eq. 3 is replaced by the volume balance

    def __init__(self, model: FluidMountModel):
        if model.fixed:
            raise ValueError("the fixed decoupler has no clearance: use FixedDecouplerBalance")
        self.s = model.spec
        s = self.s
        self.stop = s.decoupler_gap * s.decoupler_area
        self.contact_stiffness = 1.0 / s.top_compliance  # Pa per m^3 of plate volume

    def start(self, width):
        c = np.zeros((4, width))
        c[3, 0] = 0.5 * self.stop
        return c

    def unknown_scale(self, amplitude, omega):
        s = self.s
        pressure = s.piston_area * amplitude / s.top_compliance
        return np.array([pressure, pressure, s.piston_area * amplitude * omega, s.piston_area * amplitude])

    def equation_scale(self, amplitude, omega):
        pressure = self.s.piston_area * amplitude / self.s.top_compliance
        flow = self.s.piston_area * amplitude * omega
        return np.array([pressure * omega, pressure * omega, flow * omega, pressure])

    def _c1(self, p1):
        s = self.s
        weight = vacuum_stage_weight(p1, s.vacuum_pressure, _STAGE_BLEND_PA)
        return s.top_compliance * (1.0 + (s.vacuum_compliance_ratio - 1.0) * weight)

    def residuals(self, z, dz, ddz, x, v):
        """Time-domain residuals (4, N); the last is lambda_X, the plate's equation without lambda."""
        s = self.s
        p1, p2, q_i = z[0], z[1], z[2]
        q_d, dq_d = dz[3], ddz[3]
        r_i = s.track_resistance + s.track_turbulent_resistance * np.abs(q_i)
        r_d = s.decoupler_resistance + s.decoupler_turbulent_resistance * np.abs(q_d)
        return np.array(
            [
                dz[0] - (s.piston_area * v - q_i - q_d) / self._c1(p1),
                dz[1] - (q_i + q_d) / s.bottom_compliance,
                dz[2] - (p1 - p2 - r_i * q_i) / s.track_inertance,
                s.decoupler_inertance * dq_d + r_d * q_d - (p1 - p2),
            ]
        )

    def conserved(self, z, x):
        """The volume balance over C_2 [Pa] at each sample, and its derivative in each unknown."""
        s = self.s
        value = (
            stage_integral(z[0], s.top_compliance, s.vacuum_compliance_ratio, s.vacuum_pressure, _STAGE_BLEND_PA)
            + s.bottom_compliance * z[1]
            - s.piston_area * x
        ) / s.bottom_compliance
        gradient = np.zeros_like(z)
        gradient[0] = self._c1(z[0]) / s.bottom_compliance
        gradient[1] = 1.0
        return value, gradient

    def transmitted_force(self, z, x, v):
        s = self.s
        return s.k_r * x + s.b_r * v + s.piston_area * z[0]


class _ApproximateSystem:
    """The approximate model: unknowns x_ie, u = x_de, F_1; equations 8b + 9b, the plate (8b), F_1's."""

    names = ("x_ie", "x_de", "F1")
    plate = 1
    replaced = 2  # the mean of the F_1 equation is replaced by the conserved G(F_1) + x_ie + x_de - x

    def __init__(self, model: ApproximateMountModel):
        self.p = model.p
        self.model = model
        self.stop = model.gap_length
        self.contact_stiffness = self.p.k_1  # N per m of plate travel

    def start(self, width):
        c = np.zeros((3, width))
        c[0, 0] = -0.5 * self.stop
        c[1, 0] = 0.5 * self.stop
        return c

    def unknown_scale(self, amplitude, omega):
        return np.array([amplitude, amplitude, self.p.k_1 * amplitude])

    def equation_scale(self, amplitude, omega):
        force = self.p.k_1 * amplitude
        return np.array([force, force, force * omega])

    def _k1(self, f1):
        p = self.p
        weight = vacuum_stage_weight(f1, p.f1_vacuum, p.f1_blend)
        return p.k_1 / (1.0 + (p.vacuum_ratio - 1.0) * weight)

    def residuals(self, z, dz, ddz, x, v):
        p = self.p
        x_ie, x_de, f1 = z
        v_ie, v_de = dz[0], dz[1]
        f2 = p.k_2 * (x_ie + x_de)
        b_ie = p.b_ie + p.b_ie_per_speed * np.abs(v_ie)
        return np.array(
            [
                (p.m_ie + p.m_de) * ddz[0] + p.m_de * ddz[1] + b_ie * v_ie - (f1 - f2),
                p.m_de * (ddz[1] + ddz[0]) + p.b_de * v_de - (f1 - f2),
                dz[2] - self._k1(f1) * (v - v_ie - v_de),
            ]
        )

    def conserved(self, z, x):
        p = self.p
        k1 = p.k_1
        value = k1 * (stage_integral(z[2], 1.0 / k1, p.vacuum_ratio, p.f1_vacuum, p.f1_blend) + z[0] + z[1] - x)
        gradient = np.zeros_like(z)
        gradient[0] = k1
        gradient[1] = k1
        gradient[2] = k1 / self._k1(z[2])
        return value, gradient

    def transmitted_force(self, z, x, v):
        return self.p.k_r * x + self.p.b_r * v + z[2]


def contact_system(model):
    if isinstance(model, FluidMountModel):
        return _FluidSystem(model)
    if isinstance(model, ApproximateMountModel):
        return _ApproximateSystem(model)
    raise TypeError(f"no clearance balance for {type(model).__name__}")


class ClearanceBalance:
    """AFT harmonic balance with DLFT contact for a clearance model on the rig (x = X/2 sin wt).

    ``harmonics``: H, the series' order; ``epsilon``: DLFT's coefficient relative to the top
    chamber's stiffness; ``samples``: time samples per period (default 8 H, at least 256)."""

    def __init__(self, model, harmonics: int = DEFAULT_HARMONICS, epsilon: float = DEFAULT_EPSILON, samples=None):
        self.model = model
        self.system = contact_system(model)
        self.harmonics, self.epsilon = harmonics, epsilon
        self.samples = max(256, 8 * harmonics) if samples is None else samples
        self.e, self.p, self.d = _basis(harmonics, self.samples)
        self.width = 2 * harmonics + 1
        self.n = len(self.system.names)
        theta = 2 * np.pi * np.arange(self.samples) / self.samples
        self._sin, self._cos = np.sin(theta), np.cos(theta)
        self._smoothing = 0.0

    # -- the residual --------------------------------------------------------------------------------

    def _series(self, c, omega):
        """Samples of the unknowns and of their first two time derivatives: (n, N) each."""
        dc = omega * c @ self.d.T
        return c @ self.e, dc @ self.e, (omega * dc @ self.d.T) @ self.e

    def _time_residual(self, c, omega, amplitude):
        sys = self.system
        z, dz, ddz = self._series(c, omega)
        x, v = amplitude * self._sin, amplitude * omega * self._cos
        r = sys.residuals(z, dz, ddz, x, v)
        u = z[sys.plate]
        lam_x = r[sys.plate]
        eps = self.epsilon * sys.contact_stiffness
        predicted_upper = lam_x - eps * (u - sys.stop)  # contact where < 0
        predicted_lower = lam_x - eps * u  # contact where > 0
        upper, lower = predicted_upper < 0, predicted_lower > 0
        if self._smoothing:
            # lambda = -max_mu(-y_1) + max_mu(y_2), max_mu(y) = (y + sqrt(y^2 + 4 mu^2)) / 2
            mu = self._smoothing * sys.equation_scale(amplitude, omega)[sys.plate]
            root_1 = np.sqrt(predicted_upper**2 + 4 * mu**2)
            root_2 = np.sqrt(predicted_lower**2 + 4 * mu**2)
            lam = 0.5 * (predicted_upper - root_1) + 0.5 * (predicted_lower + root_2)
            weight = 0.5 * (1 - predicted_upper / root_1) + 0.5 * (1 + predicted_lower / root_2)
            r[sys.plate] = lam_x - lam
        else:
            weight = (upper | lower).astype(float)
            r[sys.plate] = np.where(upper, eps * (u - sys.stop), np.where(lower, eps * u, lam_x))
        return r, (z, dz, ddz, x, v, upper, lower, weight)

    def _residual(self, c, omega, amplitude):
        r, state = self._time_residual(c, omega, amplitude)
        residual = r @ self.p
        z, x = state[0], state[3]
        conserved, _ = self.system.conserved(z, x)
        residual[self.system.replaced, 0] = conserved.mean() * omega
        return residual, r, state

    def _jacobian(self, c, omega, amplitude, r, state):
        sys = self.system
        n, w = self.n, self.width
        z, dz, ddz, x, v, upper, lower, weight = state
        unk_scale = sys.unknown_scale(amplitude, omega)
        e0 = self.e
        e1 = omega * self.d.T @ self.e
        e2 = omega * self.d.T @ e1
        bases = (e0, e1, e2)
        gains = np.zeros((n, n, 3, self.samples))  # d r_i / d (z_j^(m)) at every sample
        base = sys.residuals(z, dz, ddz, x, v)
        for j in range(n):
            for m, series in enumerate((z, dz, ddz)):
                step = 1e-7 * unk_scale[j] * omega**m
                shifted = [z, dz, ddz]
                shifted[m] = series.copy()
                shifted[m][j] += step
                gains[:, j, m] = (sys.residuals(*shifted, x, v) - base) / step
        # d r_plate = (1 - w) d lambda_X + w eps du (w = 1 at contact, 0 free; smooth in between)
        gains[sys.plate] *= 1.0 - weight
        gains[sys.plate, sys.plate, 0] += weight * self.epsilon * sys.contact_stiffness
        jacobian = np.zeros((n * w, n * w))
        for i in range(n):
            for j in range(n):
                block = np.zeros((w, w))
                for m in range(3):
                    g = gains[i, j, m]
                    if not np.any(g):
                        continue
                    if np.ptp(g) <= 1e-12 * np.abs(g).max():
                        block += g[0] * (bases[m] @ self.p)
                    else:
                        block += (bases[m] * g) @ self.p
                if np.any(block):
                    jacobian[i * w : (i + 1) * w, j * w : (j + 1) * w] = block.T
        _, gradient = sys.conserved(z, x)
        row = sys.replaced * w
        jacobian[row, :] = 0.0
        for j in range(n):
            if np.any(gradient[j]):
                jacobian[row, j * w : (j + 1) * w] = (e0 * gradient[j]).mean(axis=1) * omega
        return jacobian

    # -- Newton --------------------------------------------------------------------------------------

    @one_blas_thread
    def solve(self, freq_hz: float, amplitude_pp_m: float, initial=None, tolerance: float = 1e-8,
              max_iterations: int = 40) -> ContactHarmonicSolution:  # fmt: skip
        """The periodic steady state at (f, X p-p), from ``initial`` coefficients (a neighbour's) or rest.

        From rest, or when Newton from the neighbour stalls (it can: a local minimum of the residual
        with too little contact), the contact law is first smoothed and the smoothing lowered
        (:meth:`_homotopy`), DLFT trying from each stage below ``SMOOTHING_TRY``."""
        sys = self.system
        omega = 2 * np.pi * freq_hz
        amplitude = 0.5 * amplitude_pp_m
        start = sys.start(self.width) if initial is None else _resize(np.asarray(initial, dtype=float), self.width)
        iterations, smoothing = 0, 0.0
        found = None
        if initial is not None:
            found = self._newton(start, omega, amplitude, tolerance, max_iterations)
            iterations += found[3] if found[0] is not None else max_iterations
            found = found if found[0] is not None else None
        if found is None:
            found, used, smoothing = self._homotopy(start, omega, amplitude, tolerance, max_iterations)
            iterations += used
            if found[0] is None:
                raise RuntimeError(
                    f"clearance harmonic balance did not converge at {freq_hz:g} Hz, "
                    f"X = {amplitude_pp_m * 1e3:g} mm p-p (residual {found[2]:.1e})"
                )
        c, state, norm, _, _ = found
        z, dz, ddz, x, v, upper, lower, _ = state
        mode = upper.astype(int) - lower.astype(int)
        force = sys.transmitted_force(z, x, v)
        first = 2.0 * np.mean(force * self._sin) + 2j * np.mean(force * self._cos)
        return ContactHarmonicSolution(
            freq_hz=freq_hz,
            amplitude_pp_m=amplitude_pp_m,
            harmonics=self.harmonics,
            epsilon=self.epsilon,
            coefficients=c,
            dynamic_stiffness=complex(first / amplitude),
            newton_iterations=iterations,
            residual=norm,
            contact_fraction=float(np.mean(upper | lower)),
            max_penetration=self.penetration(c),
            switches_per_period=float(np.count_nonzero(np.diff(mode, append=mode[:1]))),
            smoothing=smoothing,
        )

    def _homotopy(self, c, omega, amplitude, tolerance, max_iterations):
        """The balance with the contact law smoothed (``_smoothing`` mu > 0, in units of the plate
        equation's scale), mu lowered from 1 on a log scale, each stage from the last (a stage that
        fails is retried with half the step); from each stage at or below ``SMOOTHING_TRY`` the exact
        DLFT is tried, and the first that converges is the answer. Returns (Newton's result,
        iterations)."""
        iterations, log_mu, step, previous = 0, 0.0, SMOOTHING_STEP, 0.0
        found, smoothed = None, None
        while log_mu >= np.log10(SMOOTHING_FLOOR):
            self._smoothing = 10.0**log_mu
            try:
                result = self._newton(c, omega, amplitude, 1e-7, max_iterations)
            finally:
                self._smoothing = 0.0
            iterations += result[3]
            if result[0] is not None:
                c = result[0]
                smoothed = (c, 10.0**log_mu)
                if log_mu <= np.log10(SMOOTHING_TRY):
                    found = self._newton(c, omega, amplitude, tolerance, max_iterations // 2)
                    iterations += found[3]
                    if found[0] is not None:
                        return found, iterations, 0.0
                previous, log_mu = log_mu, log_mu - step
            elif log_mu == 0.0 or step < SMOOTHING_STEP / 16:
                break
            else:
                step *= 0.5
                log_mu = previous - step
        if found is None:
            found = self._newton(c, omega, amplitude, tolerance, max_iterations)
            iterations += found[3]
            if found[0] is not None:
                return found, iterations, 0.0
        if smoothed is not None and smoothed[1] <= SMOOTHING_TRY:
            # DLFT's active set cycles (a sample grazing a stop): the least smoothed balance it is
            c, mu = smoothed
            self._smoothing = mu
            try:
                _, _, state = self._residual(c, omega, amplitude)
            finally:
                self._smoothing = 0.0
            residual = self._residual(c, omega, amplitude)[0]
            eq_scale = np.repeat(self.system.equation_scale(amplitude, omega), self.width).reshape(self.n, -1)
            return (c, state, float(np.abs(residual / eq_scale).max()), 0, c), iterations, mu
        return found, iterations, 0.0

    def _newton(self, c, omega, amplitude, tolerance, max_iterations):
        """Damped semismooth Newton (least-squares steps, backtracking on the residual's 2-norm).
        Returns (coefficients or None if not converged, state, max-norm, iterations, last iterate)."""
        sys = self.system
        n, w = self.n, self.width
        eq_scale = np.repeat(sys.equation_scale(amplitude, omega), w).reshape(n, w)
        unk_scale = np.repeat(sys.unknown_scale(amplitude, omega), w)

        def merit(residual):
            return float(np.linalg.norm(residual / eq_scale))

        residual, r, state = self._residual(c, omega, amplitude)
        norm = float(np.abs(residual / eq_scale).max())
        iterations, history = 0, []
        while norm >= tolerance:
            if iterations >= max_iterations:
                return None, state, norm, iterations, c
            jacobian = self._jacobian(c, omega, amplitude, r, state)
            scaled = jacobian / eq_scale.reshape(-1)[:, None] * unk_scale[None, :]
            delta, *_ = scipy.linalg.lstsq(
                scaled, -(residual / eq_scale).reshape(-1), cond=LSTSQ_RCOND, lapack_driver="gelsy", check_finite=False
            )
            step = (delta * unk_scale).reshape(n, w)
            damping, current = 1.0, merit(residual)
            history.append(current)
            reference = max(history[-NONMONOTONE_MEMORY:])
            for _ in range(12):
                trial = c + damping * step
                trial_residual, trial_r, trial_state = self._residual(trial, omega, amplitude)
                if merit(trial_residual) < (reference if damping == 1.0 else current):
                    break
                damping *= 0.5
            c, residual, r, state = trial, trial_residual, trial_r, trial_state
            norm = float(np.abs(residual / eq_scale).max())
            iterations += 1
        return c, state, norm, iterations, c

    def contact_at(self, solution: ContactHarmonicSolution, section_periods: float) -> str:
        """DLFT's active set at the sample nearest ``section_periods`` of the period: "free",
        "upper" or "lower" (the exact contact law, whatever smoothing the solution came from)."""
        omega, amplitude = 2 * np.pi * solution.freq_hz, 0.5 * solution.amplitude_pp_m
        _, state = self._time_residual(_resize(solution.coefficients, self.width), omega, amplitude)
        upper, lower = state[5], state[6]
        i = int(round(section_periods * self.samples)) % self.samples
        return "upper" if upper[i] else "lower" if lower[i] else "free"

    def penetration(self, c) -> float:
        """Largest excursion of the plate's series beyond either stop, over the gap, on a fine grid."""
        sys = self.system
        fine = 8 * self.samples
        theta = 2 * np.pi * np.arange(fine) / fine
        u = np.full(fine, c[sys.plate, 0])
        for k in range(1, self.harmonics + 1):
            u += c[sys.plate, 2 * k - 1] * np.cos(k * theta) + c[sys.plate, 2 * k] * np.sin(k * theta)
        return float(max(u.max() - sys.stop, -u.min(), 0.0) / sys.stop)

    def sweep(self, freq_hz, amplitude_pp_m: float, **solve_options) -> list[ContactHarmonicSolution]:
        """Solutions along ``freq_hz``, each from its neighbour's coefficients (continuation)."""
        solutions, previous = [], None
        for freq in freq_hz:
            solution = self.solve(float(freq), float(amplitude_pp_m), initial=previous, **solve_options)
            previous = solution.coefficients
            solutions.append(solution)
        return solutions


def _resize(c: np.ndarray, width: int) -> np.ndarray:
    """Coefficients truncated or padded with zeros to ``width`` (another number of harmonics)."""
    out = np.zeros((c.shape[0], width))
    keep = min(width, c.shape[1])
    out[:, :keep] = c[:, :keep]
    return out
