"""Compiled step of the wave stepper (core/waves.py): the hull's position predicted to the end
of the step, the elevation at the hull, the encounter phase and frequency, the ramp, and the
orbital flow and elevation at each foil (eq. 3.1, 3.28-3.30, 3.62-3.64), in one call.

``whole_step`` is ``WaveStepper.step`` outside a crossfade (the contract: core/stepper.py); a
regular sea takes ``regular_step``, a sea of more than one component ``irregular_step`` with
core/sea_kernel.py's sums. ``SeaState``'s component phase, encounter rate, ``along``, span
average and regular-wave kinematics are the functions here (its ramp hull_kernel's), called
from Python; numba compiles without fastmath and calls the same libm sin, cos and exp, so the
doubles are CPython's. Cached on disk (core/jit_kernel.py).

``sea`` = ``SeaState.kernel_regular``: (ramp_s, k, omega, phi, amplitude, cos and sin of the
axis, the axis [rad], sign, cos and sin of the mean axis); the ramp and the mean axis serve an
irregular sea too.

``args`` of ``whole_step`` (``WaveStepper.compiled_step``), the same types for every sea:

0. ``heading``: float64[3], state: the yaw [rad] of the last step and its cos and sin
   (recomputed only when the yaw changes).
1. ``spans``: float64[n_foils], each foil's span [m].
2. ``sea``: ``SeaState.kernel_regular``, 11 floats (above).
3. ``irregular``: ``SeaState.kernel_irregular``, 5 floats (core/sea_kernel.py).
4. ``comps``: ``SeaState.kernel_components``, float64[7, n] (core/sea_kernel.py).
5. ``spectrum``: ``SeaState.kernel_spectrum``, float64[3, n] (core/sea_kernel.py).
6. ``peak``: float, the index of the largest component, which names an irregular sea's
   encounter phase and frequency.

One component (n = 1) selects the regular sea. ``inputs``: the hull's x, y [m], yaw [rad],
surge and sway speed [m/s], then each foil's x, y, z [m] (``WaveStepper.input_signals``).
"""
from __future__ import annotations

import math

from wavefoil_twin.core import sea_kernel
from wavefoil_twin.core.hull_kernel import ramp
from wavefoil_twin.core.jit_kernel import kernel

HULL_INPUTS = 5             # x, y, yaw, surge, sway ahead of the foils' x, y, z
HULL_OUTPUTS = 4            # elevation, encounter phase, encounter frequency, ramp
FOIL_OUTPUTS = 5            # u, w, du/dt, dw/dt, elevation of each foil


@kernel
def axis_phase(k, ca, sa, s_omega, phi, x, y, t):
    """psi = k (x cos a + y sin a) - s omega t + phi [rad] of one component at (x, y) [m] and
    ``t`` [s] (eq. 3.63-3.64; SeaState.component_phase); ``s_omega`` = s omega [rad/s]."""
    return k * (x * ca + y * sa) - s_omega * t + phi


@kernel
def encounter_rate(k, s_omega, cm, sm, vx, vy):
    """Signed encounter frequency k (V . e_mean) - s omega [rad/s] of a component of
    wavenumber ``k`` [rad/m] seen at velocity (vx, vy) [m/s], on the mean axis of cosine
    ``cm`` and sine ``sm`` (eq. 3.62; SeaState.encounter_rate)."""
    return k * (vx * cm + vy * sm) - s_omega


@kernel
def runs_along(irregular, yaw):
    """Whether every component runs along (or against) the axis of yaw ``yaw`` [rad]
    (SeaState.along; ``irregular`` = SeaState.kernel_irregular)."""
    return irregular[1] != 0.0 and math.sin(irregular[4] - yaw) == 0.0


@kernel
def span_average(ky_span):
    """sinc(k_y s / 2): the mean of e^{i k_y y} over a span s centred on y = 0."""
    half = 0.5 * ky_span
    return 1.0 if half == 0.0 else math.sin(half) / half


@kernel
def regular_kinematics(sea, r, x, z, t, vx, y, vy, yaw, span):
    """(u along the yaw axis, w, du/dt, dw/dt, zeta) at (x, y, z) [m] seen from a point moving
    at (vx, vy) [m/s], the ramp r included (SeaState.kinematics, one component)."""
    k, om, ph, a, ca, sa, axis, s = sea[1], sea[2], sea[3], sea[4], sea[5], sea[6], sea[7], \
        sea[8]
    psi = axis_phase(k, ca, sa, s * om, ph, x, y, t)
    if span > 0.0 and axis != yaw:
        r *= span_average(k * math.sin(axis - yaw) * span)
    d = r * a * om * math.exp(k * min(z, 0.0))
    sp, cp = math.sin(psi), math.cos(psi)
    sr = s * d * (k * (vx * ca + vy * sa) - s * om)
    cb = 1.0 if axis == yaw else math.cos(axis - yaw)
    return s * d * sp * cb, -s * d * cp, sr * cp * cb, sr * sp, r * a * sp


@kernel
def regular_step(sea, t, x, y, yaw, vx, vy, inputs, spans, out):
    """The wave stepper's outputs at ``t`` [s] in a regular sea into ``out``
    (WaveStepper.output_signals order): hull LCG at (x, y) moving at (vx, vy), the foils'
    positions in ``inputs`` (module docstring), their spans [m] in ``spans``."""
    k, om, ph, a, ca, sa, s, cm, sm = sea[1], sea[2], sea[3], sea[4], sea[5], sea[6], sea[8], \
        sea[9], sea[10]
    r = ramp(t, sea[0])
    psi = axis_phase(k, ca, sa, s * om, ph, x, y, t)
    out[0] = r * a * math.sin(psi)                                     # eq. 3.1
    out[1] = psi                                                       # eq. 3.63
    out[2] = abs(encounter_rate(k, s * om, cm, sm, vx, vy))            # eq. 3.62
    out[3] = r
    for i in range(spans.size):
        p = HULL_INPUTS + 3 * i
        u, w, du, dw, zeta = regular_kinematics(sea, r, inputs[p], inputs[p + 2], t, vx,
                                                inputs[p + 1], vy, yaw, spans[i])
        o = HULL_OUTPUTS + FOIL_OUTPUTS * i
        out[o], out[o + 1], out[o + 2], out[o + 3], out[o + 4] = u, w, du, dw, zeta


@kernel
def irregular_step(sea, irregular, comps, spectrum, j, t, x, y, yaw, vx, vy, inputs, spans,
                   out):
    """``regular_step`` for a sea of more than one component, its encounter phase and
    frequency those of component ``j`` (SeaState.elevation, component_phase, encounter_rate
    and kinematics)."""
    r = ramp(t, sea[0])
    out[0] = sea_kernel.elevation(irregular, comps, spectrum, r, x, y, t)         # eq. 3.1
    out[1] = axis_phase(comps[0, j], comps[1, j], comps[2, j], comps[5, j], comps[6, j], x, y,
                        t)                                                        # eq. 3.63
    out[2] = abs(encounter_rate(comps[0, j], comps[5, j], sea[9], sea[10], vx, vy))  # 3.62
    out[3] = r
    along = runs_along(irregular, yaw)
    for i in range(spans.size):
        p = HULL_INPUTS + 3 * i
        u, w, du, dw, zeta = sea_kernel.kinematics(irregular, comps, spectrum, r, inputs[p],
                                                   inputs[p + 2], t, vx, inputs[p + 1], vy,
                                                   yaw, spans[i], along)
        o = HULL_OUTPUTS + FOIL_OUTPUTS * i
        out[o], out[o + 1], out[o + 2], out[o + 3], out[o + 4] = u, w, du, dw, zeta


@kernel
def sea_outputs(t, x, y, yaw, vx, vy, inputs, args, out):
    """The outputs at ``t`` [s] of the sea in ``args`` (module docstring) with the hull's LCG
    at (x, y) [m] on yaw ``yaw`` [rad] moving at (vx, vy) [m/s] (ENU, through the water)."""
    spans, sea, irregular, comps, spectrum = args[1], args[2], args[3], args[4], args[5]
    if comps.shape[1] == 1:
        regular_step(sea, t, x, y, yaw, vx, vy, inputs, spans, out)
    else:
        irregular_step(sea, irregular, comps, spectrum, int(args[6]), t, x, y, yaw, vx, vy,
                       inputs, spans, out)


@kernel
def predicted_lcg(dt, inputs, heading):
    """(x, y, yaw, vx, vy) of the hull's LCG at the end of a step of ``dt`` [s]: the hull has
    moved on during the step (eq. 3.64), its velocity turned into ENU on its heading;
    ``heading`` (args[0]) keeps the yaw's cos and sin while the yaw holds."""
    x, y, yaw, u, v = inputs[0], inputs[1], inputs[2], inputs[3], inputs[4]
    if yaw != heading[0]:
        heading[0], heading[1], heading[2] = yaw, math.cos(yaw), math.sin(yaw)
    c, s = heading[1], heading[2]
    vx, vy = u * c - v * s, u * s + v * c
    return x + vx * dt, y + vy * dt, yaw, vx, vy


@kernel
def crossfade(w, old, out):
    """A crossfade's outputs into ``out``: w ``out`` + (1 - w) ``old`` for all but the
    encounter phase and frequency, which are the new sea's (WaveStepper.set_sea_state)."""
    for i in range(out.size):
        if i != 1 and i != 2:
            out[i] = w * out[i] + (1.0 - w) * old[i]


@kernel
def whole_step(t_s, dt_s, inputs, outputs, args):
    """``WaveStepper.step`` from ``t_s`` to ``t_s + dt_s`` [s] outside a crossfade: the
    outputs at the end of the step from the step n-1 positions in ``inputs`` (module
    docstring, core/stepper.py)."""
    x, y, yaw, vx, vy = predicted_lcg(dt_s, inputs, args[0])
    sea_outputs(t_s + dt_s, x, y, yaw, vx, vy, inputs, args, outputs)
