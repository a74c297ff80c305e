"""Compiled (numba) right-hand sides and an event-driven Dormand-Prince integrator for the clearance
models, on the rig and in the vehicle: the fast time-domain path.

The equations are those of :mod:`hydromount.mounts.fluid` and :mod:`hydromount.mounts.approximate`
(the Python classes stay the reference, the oracle of the tests); here they are written once more as
plain functions of a parameter vector so that numba can compile them, and the driver of
:mod:`hydromount.analysis.hybrid` (free flight, stops, plastic impacts, release when the contact force
changes sign) is repeated in one compiled loop:

* Dormand-Prince 5(4) with step-size control on the per-state tolerance ``atol + rtol |y|``;
* events (the gap reaching a stop in free flight, the contact force falling through zero at a stop)
  are found by bisection on the cubic Hermite interpolant of the step, and the step is cut there;
* the same impact maps and the same release test as the reference.

Why numba: the arithmetic per step is a few dozen floating-point operations on seven states; in Python
each step costs tens of microseconds of interpreter and solve_ivp overhead, compiled it costs well
under one. numba compiles the plain-Python source (no second language, the equations stay readable next
to the reference), caches the machine code on disk, and installs from PyPI as a wheel.

State layouts are the Python models' (``FluidMountModel.state_names``, ``ApproximateMountModel.
state_names``); the rig adds two quadratures, the integrals of F_T cos(wt) and F_T sin(wt) [N s], whose
values over a period are the first Fourier coefficients of F_T without sampling.
"""

from __future__ import annotations

import numba as nb
import numpy as np

FREE, UPPER, LOWER = 0, 1, 2
FLUID, APPROXIMATE = 0, 1
MODE_CODES = {"free": FREE, "upper": UPPER, "lower": LOWER}
MODE_NAMES = {code: name for name, code in MODE_CODES.items()}
N_MOUNT = 7
"""Mount states: the fluid model's p1, p2, q_i, q_d, V_d, W, D or the approximate model's x_ie, v_ie,
x_de, v_de, F1, W, D."""
N_PERIODIC = 5
"""The first five mount states are the ones a periodic steady state repeats (W, D grow)."""

# Parameter vectors (SI). Fluid: see FluidMountSpec; approximate: see EffectiveParameters.
FLUID_LAYOUT = (
    "k_r", "b_r", "A_r", "C1", "p_v", "vacuum_ratio", "blend", "C2", "I_i", "R_i0", "R_i1",
    "I_d", "R_d0", "R_d1", "A_d", "l_g", "fixed",
)  # fmt: skip
APPROXIMATE_LAYOUT = (
    "k_r", "b_r", "k_1", "k_2", "m_ie", "m_de", "b_ie", "b_de", "l_ge", "f1_vacuum", "vacuum_ratio",
    "f1_blend", "b_ie_per_speed",
)  # fmt: skip


def parameters_of(model) -> tuple[int, np.ndarray]:
    """(kind, parameter vector) of a reference model (FluidMountModel or ApproximateMountModel)."""
    from hydromount.mounts.approximate import ApproximateMountModel
    from hydromount.mounts.fluid import _STAGE_BLEND_PA, FluidMountModel

    if isinstance(model, FluidMountModel):
        s = model.spec
        values = (
            s.k_r, s.b_r, s.piston_area, s.top_compliance, s.vacuum_pressure, s.vacuum_compliance_ratio,
            _STAGE_BLEND_PA, s.bottom_compliance, s.track_inertance, s.track_resistance,
            s.track_turbulent_resistance, s.decoupler_inertance, s.decoupler_resistance,
            s.decoupler_turbulent_resistance, s.decoupler_area, s.decoupler_gap, 1.0 if model.fixed else 0.0,
        )  # fmt: skip
        return FLUID, np.array(values, dtype=float)
    if isinstance(model, ApproximateMountModel):
        p = model.p
        values = (
            p.k_r, p.b_r, p.k_1, p.k_2, p.m_ie, p.m_de, p.b_ie, p.b_de, p.l_ge,
            p.f1_vacuum if np.isfinite(p.f1_vacuum) else -1e300, p.vacuum_ratio, p.f1_blend, p.b_ie_per_speed,
        )  # fmt: skip
        return APPROXIMATE, np.array(values, dtype=float)
    raise TypeError(f"no compiled form of {type(model).__name__}")


# ---- the mount equations ----------------------------------------------------------------------------

_cache = {"cache": True, "fastmath": False}


@nb.njit(**_cache)
def _stage_weight(value, threshold, blend):
    return 0.5 * (1.0 - np.tanh((value - threshold) / blend))


@nb.njit(**_cache)
def mount_rhs(kind, p, y, mode, x, v, dy):
    """dy/dt of the mount states (7) at piston displacement x [m] and velocity v [m/s]."""
    if kind == FLUID:
        p1, p2, q_i, q_d = y[0], y[1], y[2], y[3]
        c1 = p[3] * (1.0 + (p[5] - 1.0) * _stage_weight(p1, p[4], p[6]))
        r_i = p[9] + p[10] * abs(q_i)
        dy[2] = (p1 - p2 - r_i * q_i) / p[8]
        dissipated = r_i * q_i * q_i
        if mode == FREE:
            r_d = p[12] + p[13] * abs(q_d)
            dy[3] = (p1 - p2 - r_d * q_d) / p[11]
            dissipated += r_d * q_d * q_d
        else:
            q_d = 0.0
            dy[3] = 0.0
        dy[0] = (p[2] * v - q_i - q_d) / c1
        dy[1] = (q_i + q_d) / p[7]
        dy[4] = q_d
        force = p[0] * x + p[1] * v + p[2] * p1
        dy[5] = force * v
        dy[6] = dissipated + p[1] * v * v
    else:
        v_ie, v_de, f1 = y[1], y[3], y[4]
        b_ie = p[6] + p[12] * abs(v_ie)
        f2 = p[3] * (y[0] + y[2])
        k1 = p[2] / (1.0 + (p[10] - 1.0) * _stage_weight(f1, p[9], p[11]))
        force = p[0] * x + p[1] * v + f1
        dy[0] = v_ie
        if mode == FREE:
            a_ie = (p[7] * v_de - b_ie * v_ie) / p[4]
            dy[1] = a_ie
            dy[2] = v_de
            dy[3] = (f1 - f2 - p[7] * v_de) / p[5] - a_ie
            dy[4] = k1 * (v - v_ie - v_de)
            dy[6] = b_ie * v_ie * v_ie + p[7] * v_de * v_de + p[1] * v * v
        else:
            dy[1] = (f1 - f2 - b_ie * v_ie) / (p[4] + p[5])
            dy[2] = 0.0
            dy[3] = 0.0
            dy[4] = k1 * (v - v_ie)
            dy[6] = b_ie * v_ie * v_ie + p[1] * v * v
        dy[5] = force * v


@nb.njit(**_cache)
def transmitted_force(kind, p, y, x, v):
    """F_T [N], Eq. (6) or (11)."""
    if kind == FLUID:
        return p[0] * x + p[1] * v + p[2] * y[0]
    return p[0] * x + p[1] * v + y[4]


@nb.njit(**_cache)
def gap_of(kind, p, y):
    if kind == FLUID:
        return y[4] / p[14]
    return y[2]


@nb.njit(**_cache)
def gap_length(kind, p):
    return p[15] if kind == FLUID else p[8]


@nb.njit(**_cache)
def pressing_force(kind, p, y, mode):
    """Contact force pressing the plate into the stop of ``mode`` [N]; the reference's pressing_force."""
    if kind == FLUID:
        if p[16] > 0.5:
            return np.inf
        push = (y[0] - y[1]) * p[14]
    else:
        b_ie = p[6] + p[12] * abs(y[1])
        f2 = p[3] * (y[0] + y[2])
        push = (p[4] * (y[4] - f2) + p[5] * b_ie * y[1]) / (p[4] + p[5])
    return push if mode == UPPER else -push


@nb.njit(**_cache)
def impact(kind, p, y, stop):
    """Plastic impact in place; returns the energy lost [J]."""
    if kind == FLUID:
        lost = 0.5 * p[11] * y[3] * y[3]
        y[3] = 0.0
        return lost
    total = p[4] + p[5]
    lost = 0.5 * p[4] * p[5] / total * y[3] * y[3]
    y[1] = y[1] + p[5] * y[3] / total
    y[3] = 0.0
    return lost


@nb.njit(**_cache)
def put_at_stop(kind, p, y, stop):
    """The gap coordinate set exactly to the stop, its rate to zero (in place)."""
    if kind == FLUID:
        y[4] = p[15] * p[14] if stop == UPPER else 0.0
        y[3] = 0.0
    else:
        y[2] = p[8] if stop == UPPER else 0.0
        y[3] = 0.0


# ---- systems: the rig (prescribed piston) and the vehicle (engine force) -----------------------------

RIG, VEHICLE = 0, 1


@nb.njit(**_cache)
def system_rhs(system, kind, p, drive, mat_c, mat_k, col_f, col_m, damping, idx, t, z, mode, dz):
    """dz/dt. Rig: z = [mount (7), int F_T cos, int F_T sin]; drive = (X_a, omega). Vehicle:
    z = [x (n), v (n), mount (7), W_e, D_v]; drive = (F_0, omega, phase); mat_c, mat_k = M^-1 C, M^-1 K;
    col_f, col_m = M^-1 e_force, M^-1 (e_a - e_b); idx = (n, i_a, i_b, i_force)."""
    if system == RIG:
        s, c = np.sin(drive[1] * t), np.cos(drive[1] * t)
        x, v = drive[0] * s, drive[0] * drive[1] * c
        mount_rhs(kind, p, z[:N_MOUNT], mode, x, v, dz[:N_MOUNT])
        f_t = transmitted_force(kind, p, z[:N_MOUNT], x, v)
        dz[N_MOUNT] = f_t * c
        dz[N_MOUNT + 1] = f_t * s
        return
    n, i_a, i_b, i_f = idx[0], idx[1], idx[2], idx[3]
    force = drive[0] * np.sin(drive[1] * t + drive[2])
    xc = z[i_b] - z[i_a]
    vc = z[n + i_b] - z[n + i_a]
    y = z[2 * n : 2 * n + N_MOUNT]
    mount_rhs(kind, p, y, mode, xc, vc, dz[2 * n : 2 * n + N_MOUNT])
    f_t = transmitted_force(kind, p, y, xc, vc)
    dissipated = 0.0
    for i in range(n):
        dz[i] = z[n + i]
        acc = col_f[i] * force + col_m[i] * f_t
        cv = 0.0
        for j in range(n):
            acc -= mat_c[i, j] * z[n + j] + mat_k[i, j] * z[j]
            cv += damping[i, j] * z[n + j]
        dz[n + i] = acc
        dissipated += z[n + i] * cv
    dz[2 * n + N_MOUNT] = force * z[n + i_f]
    dz[2 * n + N_MOUNT + 1] = dissipated


@nb.njit(**_cache)
def _mount_offset(system, idx):
    return 0 if system == RIG else 2 * idx[0]


# Dormand-Prince 5(4) tableau.
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0.0],
        [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
    ]
)
_E = np.array([71 / 57600, 0.0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])


@nb.njit(**_cache)
def _hermite(t0, y0, f0, t1, y1, f1, t, out):
    h = t1 - t0
    s = (t - t0) / h
    h00 = (1 + 2 * s) * (1 - s) ** 2
    h10 = s * (1 - s) ** 2
    h01 = s * s * (3 - 2 * s)
    h11 = s * s * (s - 1)
    for i in range(y0.shape[0]):
        out[i] = h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i]


@nb.njit(**_cache)
def _event_value(system, kind, p, idx, z, mode):
    """Free flight: distance to the upper stop (negative inside) and gap to the lower stop;
    at a stop: the pressing force (positive while in contact)."""
    offset = _mount_offset(system, idx)
    y = z[offset : offset + N_MOUNT]
    if mode == FREE:
        g = gap_of(kind, p, y)
        return g - gap_length(kind, p), g
    return pressing_force(kind, p, y, mode), 0.0


@nb.njit(**_cache)
def integrate(
    system, kind, p, drive, mat_c, mat_k, col_f, col_m, damping, idx,
    t0, t1, z0, mode0, rtol, atol, h0, sample_t, samples, sample_modes, max_switches, loss_index,
):  # fmt: skip
    """Integrate from t0 to t1; returns (z1, mode1, h_last, switches, impact_loss, status).

    ``sample_t`` (ascending, inside [t0, t1]) are written into ``samples`` / ``sample_modes`` from
    the step's Hermite interpolant. ``loss_index`` >= 0: a state (with zero rate) that accumulates
    the impact losses, so that the samples carry them. status: 0 ok, 1 too many switches, 2 step
    size underflow, 3 the plate is outside its gap (a free start beyond a stop, or a release straight
    into it)."""
    n_z = z0.shape[0]
    z = z0.copy()
    mode = mode0
    t = t0
    h = h0 if h0 > 0 else (t1 - t0) * 1e-3
    k = np.zeros((7, n_z))
    tmp = np.zeros(n_z)
    z_new = np.zeros(n_z)
    err = np.zeros(n_z)
    switches = 0
    impact_loss = 0.0
    next_sample = 0
    n_samples = sample_t.shape[0]
    offset = _mount_offset(system, idx)
    span = abs(t1 - t0)
    if mode == FREE:
        a_start, b_start = _event_value(system, kind, p, idx, z, mode)
        slack = 1e-9 * gap_length(kind, p)
        if a_start > slack or b_start < -slack:
            return z, mode, h, switches, impact_loss, 3
    system_rhs(system, kind, p, drive, mat_c, mat_k, col_f, col_m, damping, idx, t, z, mode, k[0])
    while t < t1:
        if h > t1 - t:
            h = t1 - t
        if h < 1e-14 * max(span, 1.0):
            return z, mode, h, switches, impact_loss, 2
        # One Dormand-Prince step (k[0] holds f(t, z), FSAL).
        for stage in range(1, 7):
            for i in range(n_z):
                acc = z[i]
                for j in range(stage):
                    acc += h * _A[stage, j] * k[j, i]
                tmp[i] = acc
            system_rhs(system, kind, p, drive, mat_c, mat_k, col_f, col_m, damping, idx, t + _C[stage] * h, tmp,
                       mode, k[stage])  # fmt: skip
        for i in range(n_z):
            z_new[i] = tmp[i]  # the 7th stage's argument is the 5th-order solution
        error = 0.0
        for i in range(n_z):
            e = 0.0
            for j in range(7):
                e += _E[j] * k[j, i]
            scale = atol[i] + rtol * max(abs(z[i]), abs(z_new[i]))
            error += (h * e / scale) ** 2
        error = np.sqrt(error / n_z)
        if not error <= 1.0:  # a NaN estimate is a rejected step too
            h *= max(0.2, 0.9 * error**-0.2)
            continue
        t_new = t + h
        # Event in this step? A plate released at a stop starts exactly on it (a0 or b0 == 0): then it
        # is an event only if the step ends beyond the stop again, having left it in between.
        a0, b0 = _event_value(system, kind, p, idx, z, mode)
        a1, b1 = _event_value(system, kind, p, idx, z_new, mode)
        hit = -1
        if mode == FREE:
            if a0 <= 0.0 and a1 >= 0.0 and not (a0 == 0.0 and a1 == 0.0):
                hit = UPPER
            elif b0 >= 0.0 and b1 <= 0.0 and not (b0 == 0.0 and b1 == 0.0):
                hit = LOWER
        elif a0 > 0.0 and a1 <= 0.0:
            hit = FREE
        t_end = t_new
        if hit >= 0:
            lo, hi = t, t_new
            if (hit == UPPER and a0 == 0.0) or (hit == LOWER and b0 == 0.0):
                # Bracket the return: the last time inside the gap before the step's end.
                for j in range(1, 33):
                    probe = t + h * j / 32.0
                    _hermite(t, z, k[0], t_new, z_new, k[6], probe, tmp)
                    a_m, b_m = _event_value(system, kind, p, idx, tmp, mode)
                    inside = a_m < 0.0 if hit == UPPER else b_m > 0.0
                    if inside:
                        lo = probe
                    elif lo > t:
                        hi = probe
                        break
                if lo == t:  # never inside: it went straight back into the stop
                    return z, mode, h, switches, impact_loss, 3
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                _hermite(t, z, k[0], t_new, z_new, k[6], mid, tmp)
                a_m, b_m = _event_value(system, kind, p, idx, tmp, mode)
                value = a_m if (hit == UPPER or hit == FREE) else b_m
                crossed = value >= 0.0 if hit == UPPER else value <= 0.0
                if crossed:
                    hi = mid
                else:
                    lo = mid
                if hi - lo <= 1e-15 * max(abs(hi), 1.0):
                    break
            t_end = hi
            _hermite(t, z, k[0], t_new, z_new, k[6], t_end, tmp)
        # Samples inside (t, t_end].
        while next_sample < n_samples and sample_t[next_sample] <= t_end:
            if sample_t[next_sample] >= t:
                _hermite(t, z, k[0], t_new, z_new, k[6], sample_t[next_sample], err)
                for i in range(n_z):
                    samples[next_sample, i] = err[i]
                sample_modes[next_sample] = mode
            next_sample += 1
        if hit < 0:
            t = t_new
            for i in range(n_z):
                z[i] = z_new[i]
                k[0, i] = k[6, i]
            h *= min(10.0, 0.9 * max(error, 1e-10) ** -0.2)
            continue
        # Switch at t_end.
        t = t_end
        for i in range(n_z):
            z[i] = tmp[i]
        y = z[offset : offset + N_MOUNT]
        if mode == FREE:
            stop = hit
            lost = impact(kind, p, y, stop)  # uses the gap rate, so before put_at_stop zeroes it
            impact_loss += lost
            if loss_index >= 0:
                z[loss_index] += lost
            put_at_stop(kind, p, y, stop)
            mode = stop if pressing_force(kind, p, y, stop) > 0.0 else FREE
        else:
            mode = FREE
        switches += 1
        if switches > max_switches:
            return z, mode, h, switches, impact_loss, 1
        system_rhs(system, kind, p, drive, mat_c, mat_k, col_f, col_m, damping, idx, t, z, mode, k[0])
    return z, mode, h, switches, impact_loss, 0


@nb.njit(**_cache)
def sample_rates(system, kind, p, drive, mat_c, mat_k, col_f, col_m, damping, idx, t_s, states, modes, rates, forces):
    """dz/dt and F_T at every sample (for accelerations and the transmitted force)."""
    n = idx[0]
    offset = _mount_offset(system, idx)
    for k in range(t_s.shape[0]):
        system_rhs(system, kind, p, drive, mat_c, mat_k, col_f, col_m, damping, idx, t_s[k], states[k], modes[k],
                   rates[k])  # fmt: skip
        y = states[k, offset : offset + N_MOUNT]
        if system == RIG:
            s = np.sin(drive[1] * t_s[k])
            x, v = drive[0] * s, drive[0] * drive[1] * np.cos(drive[1] * t_s[k])
        else:
            x = states[k, idx[2]] - states[k, idx[1]]
            v = states[k, n + idx[2]] - states[k, n + idx[1]]
        forces[k] = transmitted_force(kind, p, y, x, v)


def warm_up() -> None:
    """Compile (or load from numba's on-disk cache) every kernel the fast paths call, with the argument
    types they call them with: a few steps of the rig and of a one-mass vehicle, for both mount kinds.
    `make install` runs it, so that the first pipeline run does not spend its time compiling."""
    one = np.ones((1, 1))
    idx = np.array([1, 0, 0, 0], dtype=np.int64)
    for kind, size in ((FLUID, len(FLUID_LAYOUT)), (APPROXIMATE, len(APPROXIMATE_LAYOUT))):
        p = np.ones(size)
        for system, n_z, drive in ((RIG, N_MOUNT + 2, np.array([1e-3, 10.0])), (VEHICLE, N_MOUNT + 5, np.ones(3))):
            z = np.zeros(n_z)
            z[2 if kind == APPROXIMATE else 4] = 0.5  # the plate inside its gap
            sample_t = np.array([0.0, 1e-4])
            samples, modes = np.zeros((2, n_z)), np.zeros(2, dtype=np.int64)
            integrate(system, kind, p, drive, one, one, np.ones(1), np.ones(1), one, idx, 0.0, 1e-4, z, FREE, 1e-6,
                      np.ones(n_z), 0.0, sample_t, samples, modes, 10, -1)  # fmt: skip
            sample_rates(system, kind, p, drive, one, one, np.ones(1), np.ones(1), one, idx, sample_t, samples, modes,
                         np.zeros((2, n_z)), np.zeros(2))  # fmt: skip


if __name__ == "__main__":
    warm_up()
