"""Compiled step of the wave stepper (core/waves.py) in a regular sea: the elevation at the hull,
the encounter phase and frequency, the ramp, and the orbital flow and elevation at each foil
(eq. 3.1, 3.28-3.30, 3.62-3.64), in one call.

``WaveStepper.step`` calls ``regular_step`` for a regular sea outside a crossfade; an irregular
sea's sums are core/sea_kernel.py's (``SeaState.kinematics``). The
expressions are ``SeaState.elevation``'s, ``component_phase``'s, ``encounter_rate``'s and the
one-component branch of ``kinematics``, in the same order; numba compiles without fastmath and
calls the same libm sin, cos and exp, so the doubles are CPython's. Cached on disk
(core/jit_kernel.py).

``sea`` = ``SeaState.kernel_regular``: (ramp_s, k, omega, phi, amplitude, cos and sin of the
axis, the axis [rad], sign, cos and sin of the mean axis).
"""
from __future__ import annotations

import math

from wavefoil_twin.core.hull_kernel import ramp
from wavefoil_twin.core.jit_kernel import kernel


@kernel
def span_average(ky_span):
    """sinc(k_y s / 2) (waves.span_average)."""
    half = 0.5 * ky_span
    return 1.0 if half == 0.0 else math.sin(half) / half


@kernel
def regular_kinematics(sea, r, x, z, t, vx, y, vy, yaw, span):
    """(u along the yaw axis, w, du/dt, dw/dt, zeta) at (x, y, z) [m] seen from a point moving
    at (vx, vy) [m/s], the ramp r included (SeaState.kinematics, one component)."""
    k, om, ph, a, ca, sa, axis, s = sea[1], sea[2], sea[3], sea[4], sea[5], sea[6], sea[7], \
        sea[8]
    psi = k * (x * ca + y * sa) - s * om * t + ph
    if span > 0.0 and axis != yaw:
        r *= span_average(k * math.sin(axis - yaw) * span)
    d = r * a * om * math.exp(k * min(z, 0.0))
    sp, cp = math.sin(psi), math.cos(psi)
    sr = s * d * (k * (vx * ca + vy * sa) - s * om)
    cb = 1.0 if axis == yaw else math.cos(axis - yaw)
    return s * d * sp * cb, -s * d * cp, sr * cp * cb, sr * sp, r * a * sp


@kernel
def regular_step(sea, t, x, y, yaw, vx, vy, foils, spans, out):
    """The wave stepper's outputs at ``t`` [s] into ``out`` (WaveStepper.output_signals
    order): hull LCG at (x, y) moving at (vx, vy), the foils' x, y, z one after the other in
    ``foils`` (3 n) and their spans [m] in ``spans``."""
    k, om, ph, a, ca, sa, s, cm, sm = sea[1], sea[2], sea[3], sea[4], sea[5], sea[6], sea[8], \
        sea[9], sea[10]
    r = ramp(t, sea[0])
    psi = k * (x * ca + y * sa) - s * om * t + ph
    out[0] = r * a * math.sin(psi)                                     # eq. 3.1
    out[1] = psi                                                       # eq. 3.63
    out[2] = abs(k * (vx * cm + vy * sm) - s * om)                     # eq. 3.62
    out[3] = r
    for i in range(spans.size):
        u, w, du, dw, zeta = regular_kinematics(sea, r, foils[3 * i], foils[3 * i + 2], t, vx,
                                                foils[3 * i + 1], vy, yaw, spans[i])
        o = 4 + 5 * i
        out[o], out[o + 1], out[o + 2], out[o + 3], out[o + 4] = u, w, du, dw, zeta
