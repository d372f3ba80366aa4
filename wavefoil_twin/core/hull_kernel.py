"""Compiled RK4 substeps of the hull stepper (core/hull.py): surge, heave and pitch (eq. 3.2-3.3,
3.52-3.57) with the course held, in one call per macro step.

``HullStepper.step`` uses ``advance`` whenever the horizontal plane stays at rest over the step
(no manoeuvring model, or one with nothing forcing it: no rudder angle, drift, lateral wave
force or flow, wind, sway or yaw rate) and the sea is not crossfading; otherwise
core/plane_kernel.py integrates it, with this file's vertical plane, struts and sea forces.

Numba compiles without fastmath (no reassociation, no fused multiply-add) and calls the same
libm sin and cos, so the doubles are CPython's and numpy's: the wave phase's complex exponential
is (cos, sin) of the phase, the phasor product's imaginary part p.real sin + p.imag cos as
CPython and numpy multiply, and the irregular sea's component sum follows numpy's pairwise
summation (``pairwise_sum``). Cached on disk (core/jit_kernel.py).

Packed arguments: ``held`` (``packed_hold``), the sea's ``kernel_components``
(core/waves.py), the phasors of the step (rows P3, P5, P1) and the free struts as an (n, 9)
array.
"""
from __future__ import annotations

import math

import numpy as np

from wavefoil_twin.core import hold_kernel
from wavefoil_twin.core.jit_kernel import kernel

# held: the indices of the packed step constants (HullStepper._kernel_held)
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


@kernel
def rest_step(tables, per_excitation, y, accel, values, joosen, use_table, raw_table, phasors,
              struts, previous, t_s, surge, sea, comps, h, nsub, t1):
    """A whole step with the horizontal plane at rest: the hold (``packed_hold``), the RK4
    substeps (``advance``) and the calm-water resistance at the step's end.

    Returns (y, dy/dt at t1, surge force at t1 [N], R_AW [N], R [N], clamped).
    """
    held, n, clamped = packed_hold(tables, per_excitation, y, accel, values, joosen,
                                   use_table, raw_table, phasors, struts, previous, t_s, surge)
    y1, d, f1 = advance(held, sea, comps, phasors, struts[:n], y, t_s, h, nsub, t1)
    raw = held[RAW]
    res = hold_kernel.calm_water_resistance(tables[0], tables[4], y1[1]) + raw
    return y1, d, f1, raw, res, clamped

