"""Compiled step of the foil stepper (core/foil.py), one macro step per call.

``whole_step`` is ``FoilStepper.step``: the heave lock (``lock_state``), the quarter chord's
immersion at the step start, the free surface as the foil sees it over the step
(``surface_state``: wetted fraction, proximity factor, ventilation depth weight and the
constants with the added mass scaled) and ``step``: |C(k)| from the Theodorsen table, the
substep count, ``advance`` for the RK4 substeps and the loads at the step's end, and the
step's output values. The surface functions (``wetted_fraction``, ``proximity_lift_ratio``,
``ventilation_depth_weight``, ``surface_lift_factor``) are the model's only copy; Python calls
them too. Numba compiles without fastmath (no reassociation, no fused multiply-add) and calls
the same libm sin, cos and atan2, so each expression gives the doubles CPython gives for it,
except math.hypot in the flow speed: CPython has its own extra-precision algorithm, numba
calls the C library's, and the two differ in the last bit for about 1 in 400 arguments
(README). |C(k)| takes ``correctly_rounded_hypot``, CPython's doubles.

Arguments are plain tuples of floats packed once at build time (the constants ``k``, in
``foil._Constants`` order; the options, in ``foil._Options`` order), arrays (the state, the
inputs and outputs in the stepper's signal order) and tuples built per step (the held inputs
``hold`` in ``foil._Hold`` order; the surface, in ``foil._Surface`` order).
Compiled on the first run and cached on disk (core/jit_kernel.py).
"""
from __future__ import annotations

import math

import numpy as np

from wavefoil_twin.core import foil_data
from wavefoil_twin.core.environment import GRAVITY_M_S2
from wavefoil_twin.core.jit_kernel import kernel
from wavefoil_twin.core.theodorsen import K_TABLE_MAX, K_TABLE_MIN

# While a heave lock engages, a virtual spring-damper pulls h_e toward 0 (soft enough for the
# explicit hull/foil exchange to stay stable); the lock itself snaps in once |h_e| is below
# LOCK_SNAP_M or LOCK_WAIT_S has passed, and then h_e is exactly 0.
LOCK_STIFFNESS_N_M = 2.0e3
LOCK_DAMPING_N_S_M = 4.0e2
LOCK_SNAP_M = 3.0e-3
LOCK_WAIT_S = 3.0
MAX_OMEGA_H = 1.0               # RK4 substeps: omega h of the stiffest term at most this
VENTILATED_LIFT_RATIO = 0.25      # Tulin (1953): C_L = (pi/2) alpha against 2 pi alpha wetted
THICKNESS_RATIO = 0.12            # NACA 0012: the band of immersion over which a foil emerges
VENTILATION_RAMP_RAD = math.radians(2.0)
NO_SURFACE = (1.0, 1.0, 0.0, 0.0)     # the surface argument when none acts (foil._Surface)
_CD_TABLE = np.array(foil_data._FINE)
_CD_STEP_RAD = foil_data._STEP_RAD
_CD_LAST = len(_CD_TABLE) - 2               # the last index with a right neighbour
_TWO_PI = 2.0 * math.pi


def _stall_angle_rad() -> float:
    """The NACA 0012 table's stall: the last angle before its drag first more than doubles."""
    cd, alpha = foil_data.CD, foil_data.ALPHA_RAD
    for i in range(len(cd) - 1):
        if cd[i + 1] > 2.0 * cd[i]:
            return alpha[i]
    raise AssertionError('the drag table has no stall')       # pragma: no cover


STALL_ANGLE_RAD = _stall_angle_rad()


@kernel
def drag_coefficient(alpha_rad):
    """C_D at alpha [rad] from the uniform table (core/foil_data.drag_coefficient, eq. 3.35).

    |alpha| above pi folds by whole turns as math.remainder does; in (pi, 3 pi] that is
    a - 2 pi, exact (Sterbenz), so the value is the interpreted one's (beyond, n 2 pi rounds:
    1e-10 relative at 1e6 rad, an angle only a diverging run reaches). A non-finite angle (a
    diverging run) has no table entry: C_D is NaN, and the run's finiteness check stops it
    (compiled code does not check indices, so the index must never leave the table).
    """
    a = abs(alpha_rad)
    if a > math.pi:
        a = abs(a - _TWO_PI * round(a / _TWO_PI))
    if not a <= math.pi:
        return math.nan
    x = a / _CD_STEP_RAD
    i = min(int(x), _CD_LAST)
    lo = _CD_TABLE[i]
    return lo + (x - i) * (_CD_TABLE[i + 1] - lo)


@kernel
def smoothstep(x):
    """0 below 0, 1 above 1, x^2 (3 - 2x) between (the C1 smoothstep)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * (3.0 - 2.0 * x)


@kernel
def image_vortex_lift_ratio(depth_over_chord):
    """C_L/C_L_inf of a lumped vortex under a phi = 0 surface: (1 + 16 x^2)/(2 + 16 x^2).

    ``depth_over_chord`` x is the quarter chord's depth over the chord (core/foil.py module
    docstring); the ratio is 1/2 at the surface (and above it) and tends to 1 deep.
    """
    x2 = 16.0 * depth_over_chord * depth_over_chord if depth_over_chord > 0.0 else 0.0
    return (1.0 + x2) / (2.0 + x2)


@kernel
def depth_froude_weight(immersion_m, speed_m_s, g_m_s2=GRAVITY_M_S2):
    """Weight of the high-Froude proximity factor: max(0, 1 - 1/F_h^2), F_h = U/sqrt(g h),
    from the immersion h [m], the speed U [m/s] and gravity g [m/s^2].

    0 for F_h <= 1 (the thesis' "minimal" effect), 1 at and above the surface (h <= 0).
    """
    if immersion_m <= 0.0:
        return 1.0
    u2 = speed_m_s * speed_m_s
    return 1.0 - g_m_s2 * immersion_m / u2 if u2 > g_m_s2 * immersion_m else 0.0


@kernel
def proximity_lift_ratio(immersion_m, chord_m, speed_m_s, g_m_s2=GRAVITY_M_S2):
    """Circulatory-lift factor of the free surface's proximity, 1 - w (1 - image ratio), at
    immersion h [m], chord c [m], speed U [m/s] and gravity g [m/s^2]."""
    w = depth_froude_weight(immersion_m, speed_m_s, g_m_s2)
    if w == 0.0:
        return 1.0
    return 1.0 - w * (1.0 - image_vortex_lift_ratio(immersion_m / chord_m))


@kernel
def wetted_fraction(immersion_m, chord_m):
    """phi in [0, 1]: S(h/t + 1/2) over the section thickness t = 0.12 c around h = 0, at
    immersion h [m] and chord c [m]."""
    return smoothstep(immersion_m / (THICKNESS_RATIO * chord_m) + 0.5)


@kernel
def ventilation_depth_weight(immersion_m, chord_m):
    """0 from half a chord down, 1 within a quarter chord of the surface (smoothstep), at
    immersion h [m] and chord c [m]."""
    return smoothstep((0.5 * chord_m - immersion_m) / (0.25 * chord_m))


@kernel
def surface_lift_factor(proximity, vent_depth, alpha_rad, stall_rad, ramp_rad):
    """Circulatory-lift factor near the surface: the proximity factor blended toward Tulin's
    ventilated 1/4 by the ventilation weight, the depth weight ``vent_depth`` times the
    angle-of-attack weight S((|alpha| - alpha_stall)/ramp) (angles in rad)."""
    v = vent_depth * smoothstep((abs(alpha_rad) - stall_rad) / ramp_rad) if vent_depth > 0.0 \
        else 0.0
    return proximity + v * (VENTILATED_LIFT_RATIO - proximity) if v > 0.0 else proximity


@kernel
def surface_outputs(immersion, chord, phi, surface, has_surface, alpha, stall_rad, ramp_rad):
    """The last four outputs: immersion [m], immersion [chords], wetted fraction and the lift
    factor at the angle of attack ``alpha`` [rad] (1 where no surface acts)."""
    factor = 1.0
    if has_surface:
        factor = surface_lift_factor(surface[1], surface[2], alpha, stall_rad, ramp_rad)
    return immersion, immersion / chord, phi, factor


@kernel
def surface_state(k, opts, immersion, speed):
    """The free surface as the foil sees it over one step, from the quarter chord's immersion
    [m] and the surge speed [m/s] (core/foil.py module docstring).

    ``k``: the constants (foil._Constants), ``opts``: the options (foil._Options).

    Returns
    -------
    tuple
        (whether a surface effect acts, the surface in foil._Surface order (NO_SURFACE when
        none acts), the constants of this step (the added mass times phi), phi).
    """
    if immersion >= k[0] and speed * speed <= GRAVITY_M_S2 * immersion:
        return False, NO_SURFACE, k, 1.0                            # deep and slow
    c = opts[0]
    phi = wetted_fraction(immersion, c)
    if opts[2] == 0.0:
        return False, NO_SURFACE, k, phi                            # the thesis' model
    surface = (phi, proximity_lift_ratio(immersion, c, speed),
               ventilation_depth_weight(immersion, c), k[3] * GRAVITY_M_S2 * (1.0 - phi))
    if phi == 1.0:
        return True, surface, k, phi
    b, a = k[0], k[1]
    ma = phi * k[2]
    return True, surface, (b, a, ma, k[3], k[4], opts[1] + ma * b * b * (0.125 + a * a), k[6],
                           k[7], k[8], k[9], k[10], k[11], k[12], k[13], k[14], k[15]), phi


@kernel
def lock_state(state, requested, dt):
    """The lock's strength from the requested one (``control.heave_lock``) over a step of
    ``dt`` [s]: 1.0 when locked exactly, else the strength (< 1) of the engaging
    spring-damper. Updates the locked flag ``state[4]`` and the wait ``state[5]`` [s]."""
    r = requested if not 0.0 > requested else 0.0       # Python's max(requested, 0.0) ...
    r = r if not 1.0 < r else 1.0                       # ... and min(r, 1.0), NaN kept
    if r < 1.0:
        state[4] = 0.0
        state[5] = 0.0
        return r
    if state[4] == 0.0:
        state[5] += dt
        if abs(state[2]) < LOCK_SNAP_M or state[5] >= LOCK_WAIT_S:
            state[4] = 1.0
    return 1.0 if state[4] != 0.0 else 0.999


@kernel
def immersion_at_start(k, inputs, y):
    """Depth of the quarter chord below the local surface at the step start [m].

    ``inputs``: the stepper's inputs (hull heave and pitch, the wave stepper's elevation above
    the pivot's x: the quarter chord lies within a chord of it, a small part of a wavelength).
    The quarter chord's height is the pivot's (eq. 3.27, plus h_e) and the chord's tilt,
    + up: q_arm sin(beta).
    """
    q0 = inputs[5]                  # hull.pitch_rad
    z_qc = (inputs[2] - k[11] * math.sin(q0) - k[12] * math.cos(q0) + y[2]
            + k[7] * math.sin(y[0] + q0))
    return inputs[17] - z_qc


@kernel
def pivot_motion(k, hold, tau):
    """Motion of the pivot and the orbital flow at ``tau`` into the step (eq. 3.27).

    The hull's motion is extrapolated from the held state and rates, the pivot follows it,
    and the orbital flow is extrapolated from its value and rate. This depends on ``tau``
    alone, the same for RK4's middle stages, as for the last stage and the step's end.

    Returns
    -------
    tuple of float
        (eta5 [rad], eta5' [rad/s], sin eta5, cos eta5, z_P' [m/s], z_P'' [m/s^2],
        x_P' - u_w [m/s], w_w [m/s]).
    """
    xf, df = k[11], k[12]
    U0, Ud, hd0, hdd, q0, qd0, qdd = hold[0], hold[1], hold[3], hold[4], hold[5], hold[6], hold[7]
    uw0, ww0, uwd, wwd = hold[8], hold[9], hold[10], hold[11]
    q = q0 + qd0 * tau + 0.5 * qdd * tau * tau
    qd = qd0 + qdd * tau
    U = U0 + Ud * tau
    hdot = hd0 + hdd * tau
    sq, cq = math.sin(q), math.cos(q)
    zp_d = hdot - xf * cq * qd + df * sq * qd
    zp_dd = hdd - xf * (cq * qdd - sq * qd * qd) + df * (sq * qdd + cq * qd * qd)
    xp_d = U - xf * sq * qd - df * cq * qd
    uw = uw0 + uwd * tau
    ww = ww0 + wwd * tau
    return q, qd, sq, cq, zp_d, zp_dd, xp_d - uw, ww


@kernel
def fluid_forces(k, cabs, flow, surface, has_surface, lift_on_chord, stall_rad, ramp_rad):
    """Circulatory lift and drag on the foil, resolved in the hull frame.

    Lift from the 3/4-chord downwash (eq. 3.42-3.45), profile drag from the NACA 0012
    table at the quarter-chord angle of attack (eq. 3.34-3.35) and Prandtl's induced drag
    (eq. 3.36), the drag along the quarter-chord relative flow (eq. 3.49's
    D cos(alpha_qs + beta)). The thesis resolves lift normal to the chord line (eq.
    3.48-3.49: L cos(beta), L sin(beta)); ``lift_direction='flow'`` puts it normal to the
    flow as the textbook does. Near the surface the lift takes the proximity and
    ventilation factor, and everything the wetted fraction phi; the unbalanced weight
    m g (1 - phi) of an emerging foil joins F_z and its moment (module docstring).

    Returns
    -------
    tuple of float
        (F_x [N], F_z [N], lift [N], drag [N], alpha [rad], moment of F about the pivot
        [N m, nose down +]).
    """
    lift_k, qarm, w34_arm, half_rho_cs, pi_ar = k[6], k[7], k[8], k[9], k[10]
    uf, vf, un, beta, betad, sb, cb = flow[4], flow[5], flow[6], flow[7], flow[8], flow[9], \
        flow[10]
    w34 = vf - un * beta - w34_arm * betad                        # 3/4-chord downwash
    vq = vf - qarm * betad                                        # eq. 3.32, quarter chord
    V = math.hypot(uf, vq)
    lift = cabs * lift_k * un * w34                               # eq. 3.45
    alpha = math.atan2(vq, uf) - beta                             # eq. 3.34
    if has_surface:
        lift *= surface_lift_factor(surface[1], surface[2], alpha, stall_rad, ramp_rad)
    if V > 1e-9:
        drag = (half_rho_cs * V * V * drag_coefficient(alpha)     # eq. 3.35
                + lift * lift / (half_rho_cs * V * V * pi_ar))    # eq. 3.36
        if lift_on_chord:
            fx = lift * sb - drag * uf / V
            fz = lift * cb + drag * vq / V
        else:
            fx = (lift * vq - drag * uf) / V
            fz = (lift * uf + drag * vq) / V
    else:
        drag = fx = fz = 0.0
    rx, rz = -qarm * cb, qarm * sb                                # pivot -> 1/4 chord
    if not has_surface or surface[0] == 1.0:
        return fx, fz, lift, drag, alpha, rz * fx - rx * fz
    phi, weight = surface[0], surface[3]
    fx, fz = phi * fx, phi * fz
    return (fx, fz - weight, phi * lift, phi * drag, alpha,
            rz * fx - rx * fz - k[4] * cb * weight)


@kernel
def dynamics(k, hold, y, flow, forces, rigid):
    """Pitch (eq. 3.47) and relative-heave (eq. 3.59) accelerations of the foil.

    The two equations share the coupling inertia j12 = m x_cg cos(beta) - m_a b a; their
    known parts R1 (pitch) and R2 (heave) hold the non-circulatory forces (eq. 3.37-3.38),
    the foil's inertia in the moving hull frame (eq. 3.39-3.41), the fluid forces and the
    springs. A locked foil has h_e'' = 0; a rigid one theta'' = 0, and its spring moment
    is whatever holding it takes. Free in heave, the strut force
    -c_z h_e' - k_z h_e (and the lock's engaging spring-damper) acts on the foil.

    Returns
    -------
    tuple of float
        (theta'' [rad/s^2], h_e'' [m/s^2], spring moment [N m], strut force on the foil
        [N], R1 [N m], j12 [kg m], non-circulatory lift without the h_e'' and theta''
        terms [N]).
    """
    b, a, ma, m, xcg, J = k[0], k[1], k[2], k[3], k[4], k[5]
    k_theta, c_theta, k_z = k[13], k[14], k[15]
    Ud, qdd, wwd, cz, lock = hold[1], hold[7], hold[11], hold[13], hold[14]
    th, thd, he, hed = y[0], y[1], y[2], y[3]
    zp_dd, un, betad, sb, cb = flow[3], flow[6], flow[8], flow[9], flow[10]
    fz, m_cd = forces[1], forces[5]
    spring = 0.0 if rigid else (-k_theta * th - c_theta * thd)
    dyn_a = wwd - zp_dd                                           # fluid accel rel. hull
    r1 = (-J * qdd - ma * (b * a * dyn_a + un * b * (0.5 - a) * betad) + m_cd + spring
          - m * xcg * (sb * Ud + cb * zp_dd))
    j12 = m * xcg * cb - ma * b * a
    lnc_known = ma * (dyn_a - un * betad + b * a * qdd)           # eq. 3.37 without h_e''
    if lock >= 1.0:
        thdd, hedd = (0.0 if rigid else r1 / J), 0.0
        conn = 0.0
        if rigid:
            spring = -r1
    else:
        conn = (-cz * hed - k_z * he
                - lock * (LOCK_STIFFNESS_N_M * he + LOCK_DAMPING_N_S_M * hed))
        r2 = (-m * zp_dd - m * xcg * (qdd * cb - betad * betad * sb) + lnc_known + fz + conn)
        m22 = m + ma
        det = J * m22 - j12 * j12
        if rigid:
            thdd, hedd = 0.0, r2 / m22
            spring = -(r1 - j12 * hedd)
        else:
            thdd = (m22 * r1 - j12 * r2) / det
            hedd = (J * r2 - j12 * r1) / det
    return thdd, hedd, spring, conn, r1, j12, lnc_known


@kernel
def flow_state(k, hold, tau, y):
    """The flow relative to the foil at ``tau`` [s] into the step, state y = (th, th', he, he'):
    the foil moves through the water at u_f = x_P' - u_w and sees the upward flow
    v_f = w_w - z_f' at the pivot (eq. 3.31-3.32).

    Thin-aerofoil theory needs the flow to come from the leading edge: in reversed flow
    (orbital surge faster than the foil) the circulatory and speed terms are dropped (u_n = 0),
    as the thesis' use of the forward speed U in eq. 3.37-3.45 implies.

    Returns (sin eta5, cos eta5, z_P', z_P'', u_f, v_f, u_n, beta, beta', sin beta, cos beta).
    """
    q, qd, sq, cq, zp_d, zp_dd, xp_d_rel, ww = pivot_motion(k, hold, tau)
    uf = xp_d_rel                                                 # eq. 3.31
    vf = ww - (zp_d + y[3])                                       # eq. 3.32 at the pivot
    beta = y[0] + q
    betad = y[1] + qd
    un = uf if uf > 0.0 else 0.0          # reversed flow: no circulatory or speed terms
    return sq, cq, zp_d, zp_dd, uf, vf, un, beta, betad, math.sin(beta), math.cos(beta)


@kernel
def loads(k, hold, tau, y, flow, forces, dyn, rigid):
    """Force and moment of the foil on the hull (eq. 3.48-3.51), and its diagnostics.

    A locked foil's heave inertia goes into the hull's mass matrix (``inertia_z_kg``), so
    its force_z leaves out the part proportional to the hull's own z_P''; free in heave,
    the hull feels the strut force.

    Returns the 13 fields of foil.FoilLoads.
    """
    b, a, ma, m, xcg, J, xf, df = k[0], k[1], k[2], k[3], k[4], k[5], k[11], k[12]
    U0, Ud, h0, hd0, hdd, qdd, wwd = hold[0], hold[1], hold[2], hold[3], hold[4], hold[7], \
        hold[11]
    lock, xb, yb, cy, sy, vb = hold[14], hold[15], hold[16], hold[17], hold[18], hold[19]
    hed = y[3]
    sq, cq, zp_d, zp_dd, un, betad, sb, cb = flow[0], flow[1], flow[2], flow[3], flow[6], \
        flow[8], flow[9], flow[10]
    fx, fz, lift, drag, alpha = forces[0], forces[1], forces[2], forces[3], forces[4]
    thdd, hedd, spring, conn, r1, j12, lnc_known = dyn
    betadd = thdd + qdd
    inertial_x = -m * xcg * (betadd * sb + betad * betad * cb)
    if lock >= 1.0 and rigid:
        known_z = ma * (wwd - un * betad) + fz + m * xcg * betad * betad * sb
        force_z = known_z - j12 * betadd
        inertia = m + ma
    elif lock >= 1.0:
        r0 = r1 + J * qdd + j12 * zp_dd
        known_z = ma * (wwd - un * betad) + fz + m * xcg * betad * betad * sb
        force_z = known_z - j12 / J * r0
        inertia = m + ma - j12 * j12 / J
    else:
        force_z = -conn
        inertia = 0.0
    lnc_total = lnc_known - ma * hedd + ma * b * a * thdd
    force_x = fx + inertial_x + lnc_total * sb
    lever_x = xf * cq - df * sq
    lever_z = -xf * sq - df * cq
    moment = lever_z * force_x - lever_x * force_z - spring
    U = U0 + Ud * tau
    return (force_x, force_z, moment, zp_d + hed, spring, lift, drag, alpha, -conn,
            inertia, xb + U * tau * cy - vb * tau * sy + lever_x * cy,
            yb + U * tau * sy + vb * tau * cy + lever_x * sy,
            h0 + hd0 * tau + 0.5 * hdd * tau * tau + lever_z)


@kernel
def derivative(k, hold, tau, y, surface, has_surface, lift_on_chord, rigid, stall_rad,
               ramp_rad):
    """State derivative (theta', theta'', h_e', h_e'') at ``tau`` [s] into the step: the flow,
    the fluid forces from it, the pitch and heave accelerations from those."""
    flow = flow_state(k, hold, tau, y)
    forces = fluid_forces(k, hold[12], flow, surface, has_surface, lift_on_chord, stall_rad,
                          ramp_rad)
    dyn = dynamics(k, hold, y, flow, forces, rigid)
    return y[1], dyn[0], y[3], dyn[1]


@kernel
def advance(k, hold, surface, has_surface, lift_on_chord, rigid, stall_rad, ramp_rad, y,
            nsub, dt):
    """``nsub`` classical RK4 substeps over ``dt`` [s] (core/stepper.rk4_step's arithmetic),
    then the state derivative and the loads at the step's end.

    Returns (y, (theta', theta'', h_e', h_e''), loads) with the 13 FoilLoads fields.
    """
    h = dt / nsub
    hh = 0.5 * h
    h6 = h / 6.0
    for i in range(nsub):
        t = i * h
        k1 = derivative(k, hold, t, y, surface, has_surface, lift_on_chord, rigid, stall_rad,
                        ramp_rad)
        y2 = (y[0] + hh * k1[0], y[1] + hh * k1[1], y[2] + hh * k1[2], y[3] + hh * k1[3])
        k2 = derivative(k, hold, t + hh, y2, surface, has_surface, lift_on_chord, rigid,
                        stall_rad, ramp_rad)
        y3 = (y[0] + hh * k2[0], y[1] + hh * k2[1], y[2] + hh * k2[2], y[3] + hh * k2[3])
        k3 = derivative(k, hold, t + hh, y3, surface, has_surface, lift_on_chord, rigid,
                        stall_rad, ramp_rad)
        y4 = (y[0] + h * k3[0], y[1] + h * k3[1], y[2] + h * k3[2], y[3] + h * k3[3])
        k4 = derivative(k, hold, t + h, y4, surface, has_surface, lift_on_chord, rigid,
                        stall_rad, ramp_rad)
        y = (y[0] + h6 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
             y[1] + h6 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
             y[2] + h6 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]),
             y[3] + h6 * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3]))
    flow = flow_state(k, hold, dt, y)
    forces = fluid_forces(k, hold[12], flow, surface, has_surface, lift_on_chord, stall_rad,
                          ramp_rad)
    dyn = dynamics(k, hold, y, flow, forces, rigid)
    return y, (y[1], dyn[0], y[3], dyn[1]), loads(k, hold, dt, y, flow, forces, dyn, rigid)


@kernel
def _two_product(a, b):
    """a b as p + e exactly (Dekker's product with Veltkamp's split, no fused multiply-add)."""
    p = a * b
    t = 134217729.0 * a                 # 2^27 + 1
    ah = t - (t - a)
    al = a - ah
    t = 134217729.0 * b
    bh = t - (t - b)
    bl = b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


@kernel
def correctly_rounded_hypot(x, y):
    """sqrt(x^2 + y^2), correctly rounded as CPython's math.hypot computes it (libm's hypot,
    which numba calls for math.hypot, is not: it differs in the last bit for about 1 pair in
    200): the square root of the rounded sum, corrected once by the exactly computed residual
    x^2 + y^2 - h^2. Outside 1e-140..1e140 (no such |C| or speed) it is libm's."""
    x, y = abs(x), abs(y)
    if x < y:
        x, y = y, x
    if y == 0.0 or not (1e-140 < y and x < 1e140):
        return math.hypot(x, y)
    h = math.sqrt(x * x + y * y)
    px, ex = _two_product(x, x)
    py, ey = _two_product(y, y)
    ph, eh = _two_product(h, h)
    s = px + py
    bp = s - px
    es = (px - (s - bp)) + (py - bp)                # px + py = s + es exactly
    return h + ((s - ph) + (es + ex + ey - eh)) / (2.0 * h)


@kernel
def lift_deficiency_abs(table, k):
    """|C(k)| from Theodorsen's table (3, n: log k on a uniform grid, F, G;
    theodorsen.TheodorsenTable): k below the grid 1, above it 1/2."""
    if k <= K_TABLE_MIN:
        return 1.0
    if k >= K_TABLE_MAX:
        return 0.5
    lk, f, g = table[0], table[1], table[2]
    x = (math.log(k) - lk[0]) / (lk[1] - lk[0])
    i = min(int(x), lk.size - 2)
    w = x - i
    return correctly_rounded_hypot(f[i] + w * (f[i + 1] - f[i]), g[i] + w * (g[i + 1] - g[i]))


@kernel
def substep_count(k, cz, lock, rigid, substeps, dt):
    """RK4 substeps that keep omega h below ``MAX_OMEGA_H`` for the stiffest term (RK4 is
    stable to 2.8): the free heave's damping and spring, and the torsion spring."""
    stiff = 0.0
    if lock < 1.0:
        m22 = k[3] + k[2]
        stiff = (cz + lock * LOCK_DAMPING_N_S_M) / m22 * dt + math.sqrt(
            (k[15] + lock * LOCK_STIFFNESS_N_M) / m22) * dt
    if not rigid:
        stiff = max(stiff, math.sqrt(k[13] / k[5]) * dt)
    return max(substeps, math.ceil(stiff / MAX_OMEGA_H))


@kernel
def step(k, theodorsen, v, lock, surface, has_surface, lift_on_chord, rigid, stall_rad,
         ramp_rad, y, substeps, dt, chord, immersion, phi):
    """One macro step from the inputs ``v`` (FoilStepper.input_signals order), the lock's
    strength ``lock`` and the surface state.

    ``theodorsen``: the C(k) table for |C| at the encounter frequency (eq. 3.43-3.44), or an
    empty (3, 0) one for the steady |C| = 1. ``chord`` [m]; ``immersion`` [m] and ``phi``:
    the quarter chord's immersion at the step start and the wetted fraction, for the last
    four outputs.

    Returns (y, the 25 output values in FoilStepper.output_signals order).
    """
    (U, Ud, h0, hd0, hdd, q0, qd0, qdd, xb, we, yb, yaw, vb, uw0, ww0, uwd, wwd, cz) = (
        v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11], v[12],
        v[13], v[14], v[15], v[16], v[18])
    cabs = 1.0
    if theodorsen.shape[1] > 0:
        # |C(k)| at the flapping (encounter) frequency; k -> infinity at zero speed
        cabs = lift_deficiency_abs(theodorsen, we * chord / (2.0 * abs(U))) \
            if abs(U) > 1e-6 else 0.5
    hold = (U, Ud, h0, hd0, hdd, q0, qd0, qdd, uw0, ww0, uwd, wwd, cabs, cz, lock, xb, yb,
            math.cos(yaw), math.sin(yaw), vb)
    nsub = substep_count(k, cz, lock, rigid, substeps, dt)
    y, (thd, thdd, hed, hedd), out = advance(k, hold, surface, has_surface, lift_on_chord,
                                             rigid, stall_rad, ramp_rad, y, nsub, dt)
    (force_x, force_z, moment_y, heave_rate, spring, lift, drag, alpha, pto, inertia, x_m, y_m,
     z_m) = out
    # the strut's coefficients, k h_e + c h_e', so the hull can solve it with its own motion
    k_strut = c_strut = 0.0
    if lock < 1.0:
        k_strut = k[15] + lock * LOCK_STIFFNESS_N_M
        c_strut = cz + lock * LOCK_DAMPING_N_S_M
    h, h_chords, phi, factor = surface_outputs(immersion, chord, phi, surface, has_surface,
                                               alpha, stall_rad, ramp_rad)
    return y, (force_x, force_z, moment_y, inertia, x_m, y_m, z_m + y[2], heave_rate, y[0],
               thd, thdd, -spring, y[2], hed, hedd, lift, drag, alpha, pto, k_strut, c_strut,
               h, h_chords, phi, factor)


@kernel
def whole_step(t_s, dt_s, inputs, outputs, args):
    """FoilStepper.step: advance from ``t_s`` to ``t_s + dt_s`` [s] with ``inputs`` (float64,
    FoilStepper.input_signals order) held, writing ``outputs`` (float64,
    FoilStepper.output_signals order).

    ``args`` = (state, k, theodorsen, opts): the state (float64 [6]: theta [rad], theta'
    [rad/s], h_e [m], h_e' [m/s], locked (1.0/0.0), the lock's wait [s]), updated in place;
    the constants (foil._Constants), the C(k) table (``step``) and the options
    (foil._Options).
    """
    state, k, theodorsen, opts = args
    lock = lock_state(state, inputs[19], dt_s)
    if lock >= 1.0:
        y = (state[0], state[1], 0.0, 0.0)
    else:
        y = (state[0], state[1], state[2], state[3])
    immersion = immersion_at_start(k, inputs, y)
    has_surface, surface, kstep, phi = surface_state(k, opts, immersion, inputs[0])
    y, out = step(kstep, theodorsen, inputs, lock, surface, has_surface, opts[3] != 0.0,
                  opts[4] != 0.0, STALL_ANGLE_RAD, VENTILATION_RAMP_RAD, y, int(opts[5]), dt_s,
                  opts[0], immersion, phi)
    state[0], state[1], state[2], state[3] = y
    for i in range(len(out)):
        outputs[i] = out[i]
