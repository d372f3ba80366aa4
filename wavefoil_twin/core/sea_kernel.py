"""Compiled orbital kinematics and elevation of an irregular sea (core/waves.py, ``SeaState``):
the sums over the components of eq. 3.1 and 3.28-3.30 in one call, without numpy's temporary
arrays.

``SeaState.kinematics`` and ``SeaState.elevation`` call these for every sea of more than one
component, and so does the wave stepper's ``wave_kernel.irregular_step`` (a regular sea takes
core/wave_kernel.py's one-component functions). The sums run component by component in order,
so the doubles differ from numpy's np.dot (BLAS's blocked order) in the last bits; the wave
stepper, the hull and the nodes all call these functions, so engine and graph see the same
doubles.

``comps`` = ``SeaState.kernel_components`` (rows k, cos a, sin a, k cos a, k sin a, s omega,
phi); ``spectrum`` = ``SeaState.kernel_spectrum`` (rows amplitude, omega, a); ``sea`` =
``SeaState.kernel_irregular`` (sign, long-crested, cos a_0, sin a_0, a_0).
"""
from __future__ import annotations

import math

from wavefoil_twin.core.hull_kernel import component_phase
from wavefoil_twin.core.jit_kernel import kernel


@kernel
def phase(sea, comps, j, x, y, t):
    """psi_j [rad] of component j at (x, y, t) (hull_kernel.component_phase)."""
    return component_phase(sea[1] != 0.0, comps, j, x, y, x * sea[2] + y * sea[3], t)


@kernel
def _sinc(x):
    """numpy's sinc: sin(pi x) / (pi x), 1 at 0."""
    y = math.pi * (x if x != 0.0 else 1.0e-20)
    return math.sin(y) / y


@kernel
def elevation(sea, comps, spectrum, r, x, y, t):
    """zeta(x, y, t) [m] with the ramp ``r`` (eq. 3.1; SeaState.elevation)."""
    total = 0.0
    for j in range(comps.shape[1]):
        total += spectrum[0, j] * math.sin(phase(sea, comps, j, x, y, t))
    return r * total


@kernel
def kinematics(sea, comps, spectrum, r, x, z, t, vx, y, vy, yaw, span, along):
    """(u along the yaw axis, w, du/dt, dw/dt, zeta) [m/s, m/s^2, m] at (x, y, z) seen from a
    point moving at (vx, vy), averaged over a span ``span`` across the yaw axis unless the
    sea runs ``along`` it, with the ramp ``r`` (eq. 3.28-3.30; SeaState.kinematics)."""
    s_sign, long_crested = sea[0], sea[1] != 0.0
    cb = math.cos(sea[4] - yaw)
    u = w = du = dw = zeta = 0.0
    ez = min(z, 0.0)
    for j in range(comps.shape[1]):
        k, a_j = comps[0, j], spectrum[2, j]
        amp = spectrum[0, j]
        if span > 0.0 and not along:
            amp = amp * _sinc(k * math.sin(a_j - yaw) * span / (2.0 * math.pi))
        decay = amp * spectrum[1, j] * math.exp(k * ez)
        psi = phase(sea, comps, j, x, y, t)
        s, c = math.sin(psi), math.cos(psi)
        if long_crested:
            rate = s_sign * (k * (vx * sea[2] + vy * sea[3]) - comps[5, j])
            u += decay * s
            du += decay * rate * c
        else:
            rate = s_sign * (comps[3, j] * vx + comps[4, j] * vy - comps[5, j])
            across = decay * math.cos(a_j - yaw)
            u += across * s
            du += across * rate * c
        w += decay * c
        dw += decay * rate * s
        zeta += amp * s
    if long_crested:
        u, du = s_sign * u * cb, du * cb
    else:
        u = s_sign * u
    return r * u, r * (-s_sign * w), r * du, r * dw, r * zeta


@kernel
def crossfade_weight(t, t0, duration):
    """A new sea's weight in [0, 1], a half cosine rising from ``t0`` over ``duration`` [s]
    (waves.crossfade_weight)."""
    if t >= t0 + duration:
        return 1.0
    if t <= t0:
        return 0.0
    return 0.5 * (1.0 - math.cos(math.pi * (t - t0) / duration))


@kernel
def surface_flow(sea, comps, spectrum, r, surfaces, x, y, psi, U, v, t, flow):
    """The lateral orbital velocity (+ port) and its rate [m/s, m/s^2] at each lifting
    surface, ``surfaces`` rows (x from the LCG, depth) [m], of a hull at (x, y) on yaw ``psi``
    moving at (U, v) in body axes, into ``flow`` (hull_kernel.surface_flow outside a
    crossfade; ``kinematics`` across the heading)."""
    c, s = math.cos(psi), math.sin(psi)
    vx, vy, across = U * c - v * s, U * s + v * c, psi + 0.5 * math.pi
    for i in range(surfaces.shape[0]):
        xs, depth = surfaces[i, 0], surfaces[i, 1]
        u_lat, _, du_lat, _, _ = kinematics(sea, comps, spectrum, r, x + xs * c, -depth, t, vx,
                                            y + xs * s, vy, across, 0.0, False)
        # the crossfade's sum 0 + w u with w = 1 (HullStepper._fade_flow): the same
        # doubles, -0.0 included
        flow[i, 0], flow[i, 1] = 0.0 + 1.0 * u_lat, 0.0 + 1.0 * du_lat
