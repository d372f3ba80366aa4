"""Compiled RK4 substeps of the hull stepper (core/hull.py): surge, heave and pitch (eq. 3.2-3.3,
3.52-3.57) with the course held, in one call per macro step.

``whole_step`` is the hull stepper's whole macro step (core/stepper.py's contract): the
rudder, the hold (``hold_step``: core/hold_kernel.py and the added resistance's mode), the
horizontal plane's terms, the RK4 substeps and the outputs. It integrates with ``advance``
whenever the horizontal plane stays at rest over the step (no manoeuvring model, or one with
nothing forcing it: no rudder angle, drift, lateral wave force or flow, wind, sway or yaw
rate); otherwise core/plane_kernel.py integrates it, with this file's vertical plane, struts
and sea forces. A crossfading sea steps in Python (``HullStepper._fade_step``) with the same
functions around its two seas' terms, and a turn's excitation rebuild is Python's too
(``whole_step_ready``).

Numba compiles without fastmath (no reassociation, no fused multiply-add) and calls the same
libm sin and cos, so the doubles are CPython's and numpy's: the wave phase's complex exponential
is (cos, sin) of the phase, the phasor product's imaginary part p.real sin + p.imag cos as
CPython and numpy multiply, and the irregular sea's component sum follows numpy's pairwise
summation (``pairwise_sum``). Cached on disk (core/jit_kernel.py).

Packed arguments: ``held`` (``packed_hold``), the sea's ``kernel_components``
(core/waves.py), the phasors of the step (rows P3, P5, P1) and the free struts as an (n, 9)
array.

``whole_step``'s ``args`` (``HullStepper._pack_args``; indices ``Y`` ... ``SPECTRUM``): the
state, float64 arrays updated in place, ``y`` (x, U, eta3, eta3', eta5, eta5', y, v, psi, r),
``accel`` (the heave and pitch accelerations at the step start), ``previous``
(``force_slope``'s), ``status`` (``DELTA``, ``CLAMPED``), the sea table's low-pass state
(``mean_speed``) and ``ground`` (``SET_T0`` ... ``CURRENT_N``); then the constants: ``k``
(``K_SUBSTEPS`` ... ``K_WIND_N``), hold_kernel's tables (consts, rows, theodorsen, levers,
wave) and the excitation's (diff, comp, edge), ``SeaState.kernel_sea`` and
``kernel_components``, the phasor buffer (5, n) and its rows P3, P5, P1, the struts' buffer,
the surge's (mass, free), the added-resistance table's (speeds, values) rows, plane_kernel's
``man``, ``surf`` and (``xs``, ``segs``, ``cum``), the lifting surfaces' (x, depth), the
lateral flow's buffer and a zero one, plane_kernel's ``step`` buffer, and the sea as
``kernel_regular``, ``kernel_irregular`` and ``kernel_spectrum``. Every hull gives the same
numba types (placeholders where a part is absent).
"""
from __future__ import annotations

import math

import numpy as np

from wavefoil_twin.core import hold_kernel
from wavefoil_twin.core.jit_kernel import kernel

# held: the indices of the packed step constants (packed_hold)
MINV, C, B, FZ, MY, FX, RAW, C_RES, T0, SLOPE, YAW_CS, SURGE_MASS, SURGE_FREE = (
    0, 4, 8, 12, 13, 14, 15, 16, 17, 18, 21, 24, 25)
N_HELD = 26


@kernel
def _block_sum(a, lo, n):
    """Sum of a[lo:lo + n], n <= 128, in numpy's order: sequential below 8 terms, else eight
    interleaved partial sums added in pairs, then the remainder."""
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    m = n - n % 8
    for i in range(8, m, 8):
        j = lo + i
        r0 += a[j]
        r1 += a[j + 1]
        r2 += a[j + 2]
        r3 += a[j + 3]
        r4 += a[j + 4]
        r5 += a[j + 5]
        r6 += a[j + 6]
        r7 += a[j + 7]
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    for i in range(lo + m, lo + n):
        res += a[i]
    return res


@kernel
def pairwise_sum(a, n):
    """Sum of a[:n] as numpy sums a float64 vector (pairwise): blocks of up to 128 terms
    (``_block_sum``), longer runs split in two halves (the first a multiple of 8) whose sums
    are added. The halving runs on an explicit stack (numba caches no recursive function)."""
    if n <= 128:
        return _block_sum(a, 0, n)
    los = np.empty(128, np.int64)
    ns = np.empty(128, np.int64)
    expanded = np.empty(128, np.bool_)
    vals = np.empty(128)
    sp, vp = 1, 0
    los[0], ns[0], expanded[0] = 0, n, False
    while sp > 0:
        sp -= 1
        lo, m, done = los[sp], ns[sp], expanded[sp]
        if m <= 128:
            vals[vp] = _block_sum(a, lo, m)
            vp += 1
        elif done:
            vals[vp - 2] = vals[vp - 2] + vals[vp - 1]          # left half + right half
            vp -= 1
        else:
            m2 = m // 2
            m2 -= m2 % 8
            los[sp], ns[sp], expanded[sp] = lo, m, True
            los[sp + 1], ns[sp + 1], expanded[sp + 1] = lo + m2, m - m2, False
            los[sp + 2], ns[sp + 2], expanded[sp + 2] = lo, m2, False
            sp += 3
    return vals[0]


@kernel
def ramp(t, ramp_s):
    """The sea's half-cosine amplitude ramp (waves.SeaState.ramp)."""
    if t >= ramp_s:
        return 1.0
    return 0.5 * (1.0 - math.cos(math.pi * max(t, 0.0) / ramp_s))


@kernel
def component_phase(long_crested, comps, j, x, y, along, t):
    """psi_j = k_j (x cos a_j + y sin a_j) - s omega_j t + phi_j [rad] of component j at
    (x, y) (eq. 3.63-3.64, SeaState.phases), in a long-crested sea as k_j ``along`` with
    ``along`` = x cos a + y sin a on its one axis."""
    if long_crested:
        return comps[0, j] * along - comps[5, j] * t + comps[6, j]
    return comps[3, j] * x + comps[4, j] * y - comps[5, j] * t + comps[6, j]


@kernel
def sea_forces(sea, comps, phasors, x, y, t, work, out):
    """The forces [N, N m] of the sea's phasors with the LCG at (x, y) into ``out``, one per
    row of ``phasors`` (P3, P5, P1 and in oblique seas P2, P6: heave, pitch, surge, sway,
    yaw; HullStepper, eq. 3.52-3.54): Im(r P e^{i psi}) summed over the components,
    psi_j = k_j (x cos a_j + y sin a_j) - s omega_j t + phi_j (eq. 3.63-3.64).

    ``sea`` = (ramp_s, regular, long_crested, cos a, sin a); ``comps`` the rows k, cos a,
    sin a, k cos a, k sin a, s omega, phi; ``work`` (rows, n) scratch.
    """
    m = phasors.shape[0]
    r = ramp(t, sea[0])
    if r == 0.0:
        for i in range(m):
            out[i] = 0.0
        return
    if sea[1] != 0.0:
        psi = comps[3, 0] * x + comps[4, 0] * y - comps[5, 0] * t + comps[6, 0]
        s, c = math.sin(psi), math.cos(psi)
        for i in range(m):
            out[i] = r * (phasors[i, 0].real * s + phasors[i, 0].imag * c)
        return
    n = comps.shape[1]
    along = x * sea[3] + y * sea[4]
    for j in range(n):
        psi = component_phase(sea[2] != 0.0, comps, j, x, y, along, t)
        s, c = math.sin(psi), math.cos(psi)
        for i in range(m):
            work[i, j] = phasors[i, j].real * s + phasors[i, j].imag * c
    for i in range(m):
        out[i] = r * pairwise_sum(work[i], n)


@kernel
def strut_loads(struts, tau, h, hd, qd, sq, cq, fz, my):
    """``fz`` [N] and ``my`` [N m, bow down +] plus the force and moment of the free foils'
    struts on the hull, solved with the hull's own motion at each pivot (the pivot at
    (x_f, -d_f), eq. 3.27; module docstring of core/hull.py)."""
    for i in range(struts.shape[0]):
        x_f, d_f, k, c, f0, v_a, a_a, z_p0, z_pd0 = (
            struts[i, 0], struts[i, 1], struts[i, 2], struts[i, 3], struts[i, 4],
            struts[i, 5], struts[i, 6], struts[i, 7], struts[i, 8])
        z_p, z_pd = h - x_f * sq - d_f * cq, hd + (d_f * sq - x_f * cq) * qd
        force = (f0 + k * (v_a * tau + 0.5 * a_a * tau * tau - (z_p - z_p0))
                 + c * (a_a * tau - (z_pd - z_pd0)))
        fz += force
        my -= (x_f * cq - d_f * sq) * force
    return fz, my


@kernel
def vertical_accelerations(held, f3, f5, fz, my, h, hd, q, qd):
    """Heave and pitch accelerations [m/s^2, rad/s^2] from M^-1 (F - B eta' - C eta)
    (eq. 3.2-3.3 with the strip-theory coefficients held over the step)."""
    r3 = f3 + fz - held[B] * hd - held[B + 1] * qd - held[C] * h - held[C + 1] * q
    r5 = f5 + my - held[B + 2] * hd - held[B + 3] * qd - held[C + 2] * h - held[C + 3] * q
    return (held[MINV] * r3 + held[MINV + 1] * r5, held[MINV + 2] * r3 + held[MINV + 3] * r5)


@kernel
def rhs(held, sea, comps, phasors, struts, work, out, t, y):
    """The state derivative at ``t`` with the horizontal plane at rest (plane_kernel.rhs
    without the plane's terms) and the surge force at ``t``: (dy/dt as a 10-tuple,
    Froude-Krylov surge force); ``phasors`` P3, P5, P1."""
    x, U, h, hd, q, qd, yy, v, psi, r = y
    sea_forces(sea, comps, phasors, x, yy, t, work, out)
    f3, f5, f1 = out[0], out[1], out[2]
    tau = t - held[T0]
    fz, my = held[FZ] + held[SLOPE] * tau, held[MY] + held[SLOPE + 1] * tau
    if struts.shape[0] > 0:
        fz, my = strut_loads(struts, tau, h, hd, qd, math.sin(q), math.cos(q), fz, my)
    h_acc, q_acc = vertical_accelerations(held, f3, f5, fz, my, h, hd, q, qd)
    cp, sp = held[YAW_CS + 1], held[YAW_CS + 2]
    if psi != held[YAW_CS]:
        cp, sp = math.cos(psi), math.sin(psi)
    u_acc = 0.0
    if held[SURGE_FREE] != 0.0:
        res = held[C_RES] * U * abs(U) + held[RAW]                   # eq. 3.55-3.57
        u_acc = (held[FX] + held[SLOPE + 2] * tau + f1 + 0.0 - res) / held[SURGE_MASS]
    return (U * cp - v * sp, u_acc, hd, h_acc, qd, q_acc, U * sp + v * cp, 0.0, r, 0.0), f1


@kernel
def _axpy(y, a, k):
    """y + a k for 10-tuples."""
    return (y[0] + a * k[0], y[1] + a * k[1], y[2] + a * k[2], y[3] + a * k[3],
            y[4] + a * k[4], y[5] + a * k[5], y[6] + a * k[6], y[7] + a * k[7],
            y[8] + a * k[8], y[9] + a * k[9])


@kernel
def _rk4_combine(y, h6, k1, k2, k3, k4):
    out = np.empty(10)
    for i in range(10):
        out[i] = y[i] + h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return (out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7], out[8], out[9])


@kernel
def advance(held, sea, comps, phasors, struts, y, t_s, h, nsub, t1):
    """``nsub`` classical RK4 substeps of size ``h`` from ``t_s`` (core/stepper.rk4_step's
    arithmetic), then the derivative and the surge force at ``t1`` (the step's end).

    Returns (y, dy/dt at t1, Froude-Krylov surge force at t1 [N]).
    """
    work = np.empty((phasors.shape[0], comps.shape[1]))
    out = np.empty(phasors.shape[0])
    a = (held, sea, comps, phasors, struts, work, out)
    hh = 0.5 * h
    h6 = h / 6.0
    for i in range(nsub):
        t = t_s + i * h
        k1 = rhs(*a, t, y)[0]
        k2 = rhs(*a, t + hh, _axpy(y, hh, k1))[0]
        k3 = rhs(*a, t + hh, _axpy(y, hh, k2))[0]
        k4 = rhs(*a, t + h, _axpy(y, h, k3))[0]
        y = _rk4_combine(y, h6, k1, k2, k3, k4)
    d, f1 = rhs(*a, t1, y)
    return y, d, f1


@kernel
def force_slope(previous, t, fz, my, fx, locked):
    """Rates of the foil force sums [N/s, N m/s, N/s] from this step's and the last step's
    (``previous``: valid, t, fz, my, fx, locked mask, updated here); zero at the start and
    when a foil's heave locked or freed (core/hull.py's module docstring: a locked foil's
    force_z leaves its inertia to the mass matrix, a free one's is the whole strut force)."""
    valid, t0, fz0, my0, fx0, locked0 = (previous[0], previous[1], previous[2], previous[3],
                                         previous[4], previous[5])
    previous[0], previous[1], previous[2], previous[3], previous[4], previous[5] = (
        1.0, t, fz, my, fx, locked)
    if valid == 0.0 or locked0 != locked or not t > t0:
        return 0.0, 0.0, 0.0
    dt = t - t0
    return (fz - fz0) / dt, (my - my0) / dt, (fx - fx0) / dt


@kernel
def packed_hold(tables, per_excitation, y, accel, values, joosen, use_table, raw_table,
                phasors, struts, previous, t_s, surge):
    """The step's hold (hold_kernel.hold) packed as ``advance``'s ``held``, the force slope
    and the heading's cos and sin added: (held, free struts, clamped). ``use_table``: the
    sea's tabulated added resistance ``raw_table`` [N] in place of Joosen's."""
    consts, rows, theodorsen, levers, wave = tables
    diff, comp, edge = per_excitation
    minv, stiffness, damping, fzmyfx, raw, c_res, mask, n, clamped = hold_kernel.hold(
        consts, rows, theodorsen, levers, wave, diff, comp, edge, y, accel, values, joosen,
        phasors, struts)
    fz, my, fx = fzmyfx
    if use_table:
        raw = raw_table
    slope = force_slope(previous, t_s, fz, my, fx, float(mask))
    yaw = y[8]
    held = (minv + stiffness + damping + (fz, my, fx, raw, c_res, t_s) + slope
            + (yaw, math.cos(yaw), math.sin(yaw)) + surge)
    return held, n, clamped


# -- the whole step (core/stepper.py's contract) -------------------------------------------------
# whole_step's ``args`` (HullStepper._pack_args), the state arrays first:
(Y, ACCEL, PREVIOUS, STATUS, MEAN_SPEED, GROUND, K, TABLES, EXCITATION, SEA, COMPS, PHASORS,
 PHASOR_ROWS, STRUTS, SURGE, TABLE, MAN, SURF, CROSS, SURFACES, FLOW, NO_FLOW, STEP, REGULAR,
 IRREGULAR, SPECTRUM) = range(26)
# status: the rudder angle [rad] and how many steps' omega_e the strip theory table clamped
DELTA, CLAMPED = range(2)
N_STATUS = 2
# ground: the current's set (t0 [s], east, north [m] at t0) and the current (east, north) [m/s]
SET_T0, SET_E, SET_N, CURRENT_E, CURRENT_N = range(5)
N_GROUND = 5
# k: the step's constants; the rudder's input index and limits, the added resistance's mode
# (Joosen's factor, or the sea's table: its low-pass time constant and |cos(mu)|), the peak's
# (k_x, s omega), the horizontal plane (manoeuvring model, lateral phasors, the excitation's
# yaw, the mean drift force and moment) and the wind
(K_SUBSTEPS, K_RUDDER, K_RUDDER_INDEX, K_MAX_ANGLE, K_MAX_RATE, K_JOOSEN, K_USE_TABLE,
 K_TABLE_TAU, K_TABLE_COS, K_PEAK_KX, K_PEAK_SOM, K_PLANE, K_LATERAL, K_YAW, K_DRIFT_Y,
 K_DRIFT_N, K_WIND, K_WIND_E, K_WIND_N) = range(19)
N_K = 19
# the excitation is rebuilt (Python strip theory, HullStepper._turn_excitation) once the yaw
# has left the heading it was built on by more than this (core/hull.py's module docstring)
EXCITATION_YAW_STEP_RAD = math.radians(1.0)


@kernel
def mean_speed(state, tau_s, speed, t):
    """The speed [m/s] low-passed to ``t`` [s] with time constant ``tau_s`` [s] (first order,
    exact for ``speed`` held since the last call; added_resistance.MeanSpeedAddedResistance).
    ``state`` = (started, t, mean speed), updated here; the first call starts at ``speed``."""
    if state[0] == 0.0:
        u = speed
    else:
        t0, u = state[1], state[2]
        if t > t0:
            u += (speed - u) * -math.expm1(-(t - t0) / tau_s)
    state[0], state[1], state[2] = 1.0, t, u
    return u


@kernel
def table_value(table, x):
    """Linear interpolation in ``table`` = (xs, ys) rows at ``x``, the end values held outside
    (theodorsen.interp1's arithmetic; added_resistance.SpectralAddedResistance)."""
    xs, ys = table[0], table[1]
    n = xs.shape[0]
    if x <= xs[0]:
        return ys[0]
    if x >= xs[n - 1]:
        return ys[n - 1]
    i = min(hold_kernel.bisect_right(xs, n, x) - 1, n - 2)     # NaN: the last interval
    w = (x - xs[i]) / (xs[i + 1] - xs[i])
    return ys[i] + w * (ys[i + 1] - ys[i])


@kernel
def _state_tuple(y):
    return (y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7], y[8], y[9])


@kernel
def whole_step_ready(args):
    """Whether the next step needs no excitation rebuilt: no manoeuvring model, or the yaw
    within ``EXCITATION_YAW_STEP_RAD`` of the heading the excitation was built on. False:
    HullStepper.step (Python) rebuilds it and the args change (compiled_step again)."""
    y, k = args[Y], args[K]
    if k[K_PLANE] == 0.0 or y[8] == k[K_YAW]:
        return True
    return abs(y[8] - k[K_YAW]) <= EXCITATION_YAW_STEP_RAD


@kernel
def steer(dt_s, inputs, args):
    """Move the rudder toward its command (``inputs``) at its rate limit over ``dt_s`` [s]; a
    NaN command (none) leaves it where it is."""
    k, status = args[K], args[STATUS]
    if k[K_RUDDER] != 0.0:
        command = inputs[int(k[K_RUDDER_INDEX])]
        if command == command:
            status[DELTA] = plane_kernel.rudder_angle(status[DELTA], command, dt_s,
                                                      k[K_MAX_ANGLE], k[K_MAX_RATE])


@kernel
def hold_step(t_s, inputs, args):
    """The step's hold (``packed_hold``) at the state in ``args`` with the foils' ``inputs``:
    (held, number of free struts); the added resistance the sea's table at the low-passed
    speed (ramped, along the course) when the mode says so, else Joosen's; a clamped omega_e
    counted in the status."""
    y, mean, k, tables = args[Y], args[MEAN_SPEED], args[K], args[TABLES]
    use_table = k[K_USE_TABLE] != 0.0
    raw_table = 0.0
    if use_table:
        u = mean_speed(mean, k[K_TABLE_TAU], y[1], t_s)
        raw_table = (table_value(args[TABLE], u)
                     * ramp(t_s, args[SEA][0]) ** tables[0][hold_kernel.TWO] * k[K_TABLE_COS])
    held, n, clamped = packed_hold(tables, args[EXCITATION], _state_tuple(y),
                                   (args[ACCEL][0], args[ACCEL][1]), inputs, k[K_JOOSEN],
                                   use_table, raw_table, args[PHASOR_ROWS], args[STRUTS],
                                   args[PREVIOUS], t_s, args[SURGE])
    if clamped:
        args[STATUS][CLAMPED] += 1.0
    return held, n


@kernel
def held_drift(t_s, args):
    """The mean drift force and moment [N, N m] at ``t_s``: steady-state means, grown with the
    square of the sea's starting ramp (as the added resistance); (0, 0) without a drift."""
    k = args[K]
    if k[K_DRIFT_Y] == 0.0 and k[K_DRIFT_N] == 0.0:
        return 0.0, 0.0
    r2 = ramp(t_s, args[SEA][0]) ** args[TABLES][0][hold_kernel.TWO]
    return k[K_DRIFT_Y] * r2, k[K_DRIFT_N] * r2


@kernel
def surface_flow(t_s, args):
    """The lateral orbital velocity (+ port) and its rate at the struts and the rudder at the
    step start into ``args[FLOW]``, the keels and the rudder each at their own position; False
    (nothing written) where the waves run along the heading or against it."""
    y, sea = args[Y], args[IRREGULAR]
    psi = y[8]
    if sea[1] != 0.0 and math.sin(sea[4] - psi) == 0.0:     # SeaState.along
        return False
    if args[SEA][1] != 0.0:
        plane_kernel.regular_surface_flow(args[REGULAR], args[SURFACES], y[0], y[6], psi, y[1],
                                          y[7], t_s, args[FLOW])
    else:
        sea_kernel.surface_flow(sea, args[COMPS], args[SPECTRUM], ramp(t_s, args[SEA][0]),
                                args[SURFACES], y[0], y[6], psi, y[1], y[7], t_s, args[FLOW])
    return True


@kernel
def fill_plane_step(step, delta, drift_y, drift_n, forced, has_flow, args):
    """plane_kernel's ``step`` of a step without a crossfade (FADE 0)."""
    k, ground = args[K], args[GROUND]
    step[plane_kernel.DELTA] = delta
    step[plane_kernel.DRIFT_Y], step[plane_kernel.DRIFT_N] = drift_y, drift_n
    step[plane_kernel.FORCED] = 1.0 if forced else 0.0
    step[plane_kernel.HAS_FLOW] = 1.0 if has_flow else 0.0
    step[plane_kernel.WIND_E], step[plane_kernel.WIND_N] = k[K_WIND_E], k[K_WIND_N]
    step[plane_kernel.CURRENT_E] = ground[CURRENT_E]
    step[plane_kernel.CURRENT_N] = ground[CURRENT_N]
    step[plane_kernel.FADE] = step[plane_kernel.FADE_T0] = step[plane_kernel.FADE_S] = 0.0


@kernel
def write_outputs(outputs, y, t1, accel, res, raw, f1, delta, args):
    """The hull's outputs (HullStepper.output_signals order) at ``t1`` [s] of the state ``y``:
    ``accel`` the (surge, heave, pitch, sway, yaw) accelerations, R, R_AW and the surge force
    [N], the rudder angle [rad]; the position over ground adds the current's set, the
    encounter frequency is the peak's on the sea's mean direction."""
    k, ground = args[K], args[GROUND]
    x, U, h, hd, q, qd, yy, v, psi, r = _state_tuple(y)
    cp, sp = math.cos(psi), math.sin(psi)
    t0, ce, cn = ground[SET_T0], ground[CURRENT_E], ground[CURRENT_N]
    set_e, set_n = ground[SET_E] + ce * (t1 - t0), ground[SET_N] + cn * (t1 - t0)
    values = (x, U, accel[0], h, hd, accel[1], q, qd, accel[2],
              abs(k[K_PEAK_KX] * U - k[K_PEAK_SOM]), res, raw, f1, yy, psi, v, accel[3], r,
              accel[4], delta, x + set_e, yy + set_n, U * cp - v * sp + ce, U * sp + v * cp + cn)
    for i in range(24):
        outputs[i] = values[i]


@kernel
def finish(t1, y1, d, f1, held, args, outputs):
    """The step's end: the state ``y1`` and the heave and pitch accelerations of ``d`` (dy/dt
    at ``t1``) into the state arrays, the calm-water resistance, the outputs."""
    y, accel = args[Y], args[ACCEL]
    for i in range(10):
        y[i] = y1[i]
    accel[0], accel[1] = d[3], d[5]
    tables = args[TABLES]
    raw = held[RAW]
    res = hold_kernel.calm_water_resistance(tables[0], tables[4], y1[1]) + raw
    write_outputs(outputs, y, t1, (d[1], d[3], d[5], d[7], d[9]), res, raw, f1,
                  args[STATUS][DELTA], args)


@kernel
def plane_forced(delta, drift_y, has_flow, wind):
    """Whether something forces the horizontal plane besides its own motion and the
    first-order sway force (checked in every RK4 stage): the rudder, the mean drift, the
    lateral flow at the surfaces or the wind."""
    return delta != 0.0 or drift_y != 0.0 or has_flow or wind


@kernel
def plane_at_rest(plane, forced, lateral, wind, v, r):
    """Whether the step integrates with the horizontal plane at rest (``advance``): no wind,
    and no manoeuvring model or one that nothing forces, in head or following seas (no
    lateral force), with no sway ``v`` or yaw rate ``r``; else plane_kernel.advance."""
    return not wind and (not plane or (not forced and not lateral and v == 0.0 and r == 0.0))


@kernel
def whole_step(t_s, dt_s, inputs, outputs, args):
    """One macro step of the hull from ``t_s`` to ``t_s + dt_s`` [s] with the foils' (and the
    rudder command's) ``inputs`` held, outputs into ``outputs`` (core/stepper.py): the rudder,
    the hold, the horizontal plane's terms, the RK4 substeps (``advance``, or
    plane_kernel.advance while the plane moves or is forced, or the wind blows) and the
    outputs. Needs ``whole_step_ready`` and no crossfade (HullStepper.compiled_step)."""
    steer(dt_s, inputs, args)
    held, n = hold_step(t_s, inputs, args)
    y, k = args[Y], args[K]
    delta = args[STATUS][DELTA]
    plane, lateral, wind = k[K_PLANE] != 0.0, k[K_LATERAL] != 0.0, k[K_WIND] != 0.0
    drift_y, drift_n = 0.0, 0.0
    has_flow = forced = False
    if plane:
        drift_y, drift_n = held_drift(t_s, args)
        # waves along (or against) the heading the excitation was built on: no lateral flow
        if lateral or y[8] != k[K_YAW]:
            has_flow = surface_flow(t_s, args)
        forced = plane_forced(delta, drift_y, has_flow, wind)
    nsub = int(k[K_SUBSTEPS])
    h = dt_s / nsub
    t1 = t_s + dt_s
    yt = _state_tuple(y)
    struts = args[STRUTS][:n]
    sea, comps = args[SEA], args[COMPS]
    if plane_at_rest(plane, forced, lateral, wind, y[7], y[9]):
        y1, d, f1 = advance(held, sea, comps, args[PHASOR_ROWS], struts, yt, t_s, h, nsub, t1)
    else:
        step = args[STEP]
        fill_plane_step(step, delta, drift_y, drift_n, forced, has_flow, args)
        phasors = args[PHASORS] if lateral else args[PHASOR_ROWS]
        man, surf, cross = args[MAN], args[SURF], args[CROSS]
        y1, d, f1 = plane_kernel.advance(
            held, (sea, comps, phasors, sea, comps, phasors), struts, man, surf, cross[0],
            cross[1], cross[2], step, args[FLOW] if has_flow else args[NO_FLOW], yt, t_s, h,
            nsub, t1)
    finish(t1, y1, d, f1, held, args, outputs)


# the horizontal plane's and the irregular sea's kernels call this file's functions: imported
# once those exist
from wavefoil_twin.core import plane_kernel, sea_kernel  # noqa: E402
