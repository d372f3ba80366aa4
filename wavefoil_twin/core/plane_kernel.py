"""Compiled RK4 substeps of the hull stepper (core/hull.py) with the horizontal plane free: surge,
heave and pitch (eq. 3.2-3.3, 3.52-3.57) with sway and yaw under the manoeuvring loads
(core/maneuvering.py, core/lifting_surface.py), the first-order lateral wave forces of oblique
seas, their mean drift, the lateral orbital flow at the lifting surfaces, and the wind
(core/windage.py).

``hull_kernel.whole_step`` calls ``advance`` whenever the horizontal plane moves or is forced,
or the wind blows, and ``HullStepper._fade_step`` while the sea crossfades (core/hull_kernel.py
integrates the steps with the plane at rest). The loads are core/maneuvering.py's and
core/lifting_surface.py's formulas (the rudder's rate limit too), which call these functions;
the vertical plane and the sea's heave, pitch and surge forces are core/hull_kernel.py's.

Packed arguments (``HullStepper._plane_tables`` and ``hull_kernel.fill_plane_step``):

- ``man``: the vessel's constants, indices ``MASS`` ... ``WIND_CENTRE`` below.
- ``surf``: one row per lifting surface, the struts then the rudder: x from the LCG, rho A / 2,
  lift slope, stall angle, induced-drag factor, Viterna-Corrigan a1, a2, b1, b2
  (``lifting_surface.SurfaceConstants``).
- ``xs``, ``segs``, ``cum``: the cross-flow drag's stations, each segment's draft c + s x and
  the draft moments up to each station (``maneuvering.CrossFlowDrag``).
- ``seas``: (sea, components, phasors) of the sea and then of the sea it crossfades from
  (``SeaState.kernel_sea``, ``kernel_components``, the phasors' rows P3, P5, P1 and in
  oblique seas P2, P6), the sea itself twice outside a crossfade.
- ``step``: what the step holds, indices ``DELTA`` ... ``FADE_S``.
- ``flow``: (surfaces, 2) the lateral orbital velocity at each surface and its rate.
"""
from __future__ import annotations

import math

import numpy as np

from wavefoil_twin.core import hull_kernel as hk
from wavefoil_twin.core import sea_kernel
from wavefoil_twin.core.hold_kernel import bisect_right
from wavefoil_twin.core.jit_kernel import kernel
from wavefoil_twin.core.wave_kernel import regular_kinematics

# man: the vessel's constants
(MASS, KYV, KYR, KNV, KNR, CROSS_K, N_STRUTS, RUDDER, PLANE, A2, B2, C2, D2, WIND, WIND_QX,
 WIND_QY, WIND_CENTRE) = range(17)
N_MAN = 17
# step: what one macro step holds; FADE: the old sea's forces crossfade out from FADE_T0 over
# FADE_S seconds
(DELTA, DRIFT_Y, DRIFT_N, FORCED, HAS_FLOW, WIND_E, WIND_N, CURRENT_E, CURRENT_N, FADE, FADE_T0,
 FADE_S) = range(12)
N_STEP = 12
HALF_PI = 0.5 * math.pi


@kernel
def rudder_angle(delta, command, dt, max_angle, max_rate):
    """The rudder angle [rad] after ``dt`` [s] from ``delta`` toward ``command``, clipped to
    +-``max_angle`` [rad], at most ``max_rate`` [rad/s]; a non-finite command holds the angle
    (lifting_surface.rudder_angle_after)."""
    if not math.isfinite(command):
        return delta
    target = min(max(command, -max_angle), max_angle)
    step = max_rate * dt
    return delta + min(max(target - delta, -step), step)


@kernel
def force_coefficients(alpha, k):
    """(C_L, C_D) of the surface row ``k`` at angle of attack ``alpha`` in [-pi, pi]
    (lifting_surface.force_coefficients)."""
    a = abs(alpha)
    sign = 1.0 if alpha >= 0.0 else -1.0
    if a > HALF_PI:                        # flow from astern: the mirrored curve
        a = math.pi - a
        sign = -sign
    if a <= k[3]:
        cl = k[2] * a
        return sign * cl, k[4] * cl * cl
    s, c = math.sin(a), math.cos(a)
    return sign * (2.0 * k[5] * s * c + k[6] * c * c / s), k[7] * s * s + k[8] * c


@kernel
def surface_loads(u, w, delta, k):
    """(X [N], Y [N]) on the surface row ``k`` moving at (u, w) [m/s] turned by ``delta``
    [rad] (lifting_surface.surface_loads)."""
    alpha = math.atan2(w, u) + delta
    if alpha > math.pi:
        alpha -= 2.0 * math.pi
    elif alpha < -math.pi:
        alpha += 2.0 * math.pi
    cl, cd = force_coefficients(alpha, k)
    qv = k[1] * math.sqrt(u * u + w * w)
    return qv * (cl * w - cd * u), -qv * (cl * u + cd * w)


@kernel
def _partial_moments(xs, segs, cum, x0):
    """The draft moments M_0..M_3 [m^(k+2)] from the aft end to x0 [m] inside the stations:
    the moments up to the station before x0 plus the part of its segment (drafts linear
    between the stations, CrossFlowDrag)."""
    i = min(bisect_right(xs, xs.shape[0], x0) - 1, xs.shape[0] - 2)
    c, s = segs[i, 0], segs[i, 1]
    a = xs[i]
    a2 = a * a
    a3 = a2 * a
    a4 = a3 * a
    b2 = x0 * x0
    b3 = b2 * x0
    b4 = b3 * x0
    d1, d2, d3, d4, d5 = x0 - a, b2 - a2, b3 - a3, b4 - a4, b4 * x0 - a4 * a
    return (cum[i, 0] + c * d1 + s * d2 / 2.0, cum[i, 1] + c * d2 / 2.0 + s * d3 / 3.0,
            cum[i, 2] + c * d3 / 3.0 + s * d4 / 4.0, cum[i, 3] + c * d4 / 4.0 + s * d5 / 5.0)


@kernel
def cross_flow_loads(kd, xs, segs, cum, v, r):
    """(Y [N], N [N m]) of the cross-flow drag at sway v and yaw rate r
    (CrossFlowDrag.loads; ``kd`` = rho C_D / 2)."""
    last = xs.shape[0] - 1
    m0, m1, m2, m3 = cum[last, 0], cum[last, 1], cum[last, 2], cum[last, 3]
    c0, c1, c2 = v * v, 2.0 * v * r, r * r
    x0 = -v / r if r != 0.0 else math.inf
    if xs[0] < x0 < xs[last]:
        a0, a1, a2, a3 = _partial_moments(xs, segs, cum, x0)
        m0, m1, m2, m3 = m0 - 2.0 * a0, m1 - 2.0 * a1, m2 - 2.0 * a2, m3 - 2.0 * a3
        k = -kd if r > 0.0 else kd
    else:
        k = -kd if v + 0.5 * (xs[0] + xs[last]) * r > 0.0 else kd
    return (k * (c0 * m0 + c1 * m1 + c2 * m2), k * (c0 * m1 + c1 * m2 + c2 * m3))


@kernel
def maneuvering_loads(man, surf, xs, segs, cum, u, v, r, delta, has_flow, flow, tau):
    """(X [N], Y [N], N [N m]) manoeuvring loads in body axes (Maneuvering.loads), the lateral
    orbital flow at each surface ``flow[i, 0] + flow[i, 1] tau`` when ``has_flow``."""
    if v == 0.0 and r == 0.0 and delta == 0.0 and not has_flow:
        return 0.0, 0.0, 0.0
    speed = math.sqrt(u * u + v * v)
    x_force = 0.0
    y_force = speed * (man[KYV] * v + man[KYR] * r)
    n_moment = speed * (man[KNV] * v + man[KNR] * r)
    if man[CROSS_K] != 0.0:
        y, n = cross_flow_loads(man[CROSS_K], xs, segs, cum, v, r)
        y_force += y
        n_moment += n
    n_struts = int(man[N_STRUTS])
    for i in range(n_struts + int(man[RUDDER])):
        k = surf[i]
        v_w = flow[i, 0] + flow[i, 1] * tau if has_flow else 0.0
        x, y = surface_loads(u, v + k[0] * r - v_w, 0.0 if i < n_struts else delta, k)
        x_force += x
        y_force += y
        n_moment += k[0] * y
    return x_force, y_force, n_moment


@kernel
def wind_loads(man, step, U, v, cp, sp):
    """(X [N], Y [N], N [N m]) of the apparent wind in body axes: the wind less the velocity
    over ground (through the water plus the current), at surge U and sway v [m/s] on a
    heading of cos ``cp``, sin ``sp`` (windage.wind_loads)."""
    ae = step[WIND_E] - (U * cp - v * sp + step[CURRENT_E])
    an = step[WIND_N] - (U * sp + v * cp + step[CURRENT_N])
    ua, va = ae * cp + an * sp, an * cp - ae * sp
    fy = man[WIND_QY] * va * abs(va)
    return man[WIND_QX] * ua * abs(ua), fy, man[WIND_CENTRE] * fy


@kernel
def regular_surface_flow(sea, surfaces, x, y, psi, U, v, t, flow):
    """The lateral orbital velocity (+ port) and its rate [m/s, m/s^2] of a regular sea
    (``sea``: SeaState.kernel_regular) at each lifting surface, ``surfaces`` rows (x from the
    LCG, depth) [m], into ``flow`` (hull_kernel.surface_flow)."""
    c, s = math.cos(psi), math.sin(psi)
    vx, vy, across = U * c - v * s, U * s + v * c, psi + 0.5 * math.pi
    r = hk.ramp(t, sea[0])
    for i in range(surfaces.shape[0]):
        xs, depth = surfaces[i, 0], surfaces[i, 1]
        u_lat, _, du_lat, _, _ = regular_kinematics(sea, r, x + xs * c, -depth, t, vx,
                                                    y + xs * s, vy, across, 0.0)
        # the crossfade's sum 0 + w u with w = 1 (HullStepper._fade_flow): the same
        # doubles, -0.0 included
        flow[i, 0], flow[i, 1] = 0.0 + 1.0 * u_lat, 0.0 + 1.0 * du_lat


@kernel
def sea_forces(sea, comps, phasors, x, y, t, work, out):
    """Heave force, pitch moment, surge force, sway force and yaw moment [N, N m, N, N, N m]
    of one sea's phasors (rows P3, P5, P1, and P2, P6 in oblique seas: no sway force
    without them) with the LCG at (x, y) (hull_kernel.sea_forces)."""
    hk.sea_forces(sea, comps, phasors, x, y, t, work, out)
    if phasors.shape[0] < 5:
        return out[0], out[1], out[2], 0.0, 0.0
    return out[0], out[1], out[2], out[3], out[4]


@kernel
def wave_forces(seas, step, work, out, x, y, t):
    """``sea_forces`` of the sea, crossfaded with the old sea's while ``step[FADE]``:
    ``seas`` = (sea, comps, phasors) of the new sea, then of the old one."""
    f3, f5, f1, f2, f6 = sea_forces(seas[0], seas[1], seas[2], x, y, t, work, out)
    if step[FADE] == 0.0:
        return f3, f5, f1, f2, f6
    w = sea_kernel.crossfade_weight(t, step[FADE_T0], step[FADE_S])
    o3, o5, o1, o2, o6 = sea_forces(seas[3], seas[4], seas[5], x, y, t, work, out)
    return (w * f3 + (1.0 - w) * o3, w * f5 + (1.0 - w) * o5, w * f1 + (1.0 - w) * o1,
            w * f2 + (1.0 - w) * o2, w * f6 + (1.0 - w) * o6)


@kernel
def rhs(held, seas, struts, work, out, man, surf, xs, segs, cum, step, flow, t, y):
    """The state derivative at ``t`` [s] and the surge force at ``t``: (dy/dt as a 10-tuple,
    Froude-Krylov surge force [N]).

    ``y`` = (x, U, eta3, eta3', eta5, eta5', y, v, psi, r) [m, m/s, m, m/s, rad, rad/s, m, m/s,
    rad, rad/s]: surge, heave and pitch (eq. 3.2-3.3, 3.52-3.57) and the horizontal plane of
    core/maneuvering.py, (m + a22) v' + a26 r' = Y - m u r, a26 v' + (Izz + a66) r' = N,
    surge with + m v r.
    """
    x, U, h, hd, q, qd, yy, v, psi, r = y
    f3, f5, f1, f2, f6 = wave_forces(seas, step, work, out, x, yy, t)
    tau = t - held[hk.T0]
    fz, my = held[hk.FZ] + held[hk.SLOPE] * tau, held[hk.MY] + held[hk.SLOPE + 1] * tau
    if struts.shape[0] > 0:
        fz, my = hk.strut_loads(struts, tau, h, hd, qd, math.sin(q), math.cos(q), fz, my)
    h_acc, q_acc = hk.vertical_accelerations(held, f3, f5, fz, my, h, hd, q, qd)
    cp, sp = held[hk.YAW_CS + 1], held[hk.YAW_CS + 2]
    if psi != held[hk.YAW_CS]:
        cp, sp = math.cos(psi), math.sin(psi)
    fx_man = v_acc = r_acc = fy_wind = mz_wind = 0.0
    if man[WIND] != 0.0:
        fx_man, fy_wind, mz_wind = wind_loads(man, step, U, v, cp, sp)
    if man[PLANE] != 0.0 and (step[FORCED] != 0.0 or v != 0.0 or r != 0.0 or f2 != 0.0
                              or f6 != 0.0):
        m = man[MASS]
        x_man, fy, mz = maneuvering_loads(man, surf, xs, segs, cum, U, v, r, step[DELTA],
                                          step[HAS_FLOW] != 0.0, flow, tau)
        fy += f2 + step[DRIFT_Y] + fy_wind - m * U * r
        mz += f6 + step[DRIFT_N] + mz_wind
        fx_man += x_man + m * v * r
        v_acc = man[A2] * fy + man[B2] * mz
        r_acc = man[C2] * fy + man[D2] * mz
    u_acc = 0.0
    if held[hk.SURGE_FREE] != 0.0:
        res = held[hk.C_RES] * U * abs(U) + held[hk.RAW]             # eq. 3.55-3.57
        u_acc = (held[hk.FX] + held[hk.SLOPE + 2] * tau + f1 + fx_man - res) / \
            held[hk.SURGE_MASS]
    return (U * cp - v * sp, u_acc, hd, h_acc, qd, q_acc, U * sp + v * cp, v_acc, r,
            r_acc), f1


@kernel
def advance(held, seas, struts, man, surf, xs, segs, cum, step, flow, y, t_s, h, nsub, t1):
    """``nsub`` classical RK4 substeps of size ``h`` from ``t_s`` (core/stepper.rk4_step's
    arithmetic), then the derivative and the surge force at ``t1`` (the step's end).

    Returns (y, dy/dt at t1, Froude-Krylov surge force at t1 [N]).
    """
    work = np.empty((5, max(seas[1].shape[1], seas[4].shape[1])))
    out = np.empty(5)
    hh = 0.5 * h
    h6 = h / 6.0
    a = (held, seas, struts, work, out, man, surf, xs, segs, cum, step, flow)
    for i in range(nsub):
        t = t_s + i * h
        k1 = rhs(*a, t, y)[0]
        k2 = rhs(*a, t + hh, hk._axpy(y, hh, k1))[0]
        k3 = rhs(*a, t + hh, hk._axpy(y, hh, k2))[0]
        k4 = rhs(*a, t + h, hk._axpy(y, h, k3))[0]
        y = hk._rk4_combine(y, h6, k1, k2, k3, k4)
    d, f1 = rhs(*a, t1, y)
    return y, d, f1
