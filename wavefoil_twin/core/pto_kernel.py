"""Compiled macro step of the PMTLG power take-off (core/pto.py), one call per macro step.

``whole_step`` is all of ``PtoStepper.step``: the locked foil's shortcut (the outputs held while
the foil rests with the same command), the damping realisation, the substep count,
``advance`` for the RK4 substeps of the three phase circuits (eq. 3.65-3.66) and the
ledger's rates, then the currents, the ledger and the output values at the step's end. The RK4
state is always (i_u, i_v, i_w, W_mech, E_load, E_cu, E_conv, E_fric): without inductance the
currents are algebraic (i_p = e_p / (R_i + R_L)), their derivatives zero and the three entries
stay 0. The expressions are core/pto.py's (``_realise_damping``, ``equivalent_damping_n_s_m``,
the module doc's force and ledger), in the same order, so numba without fastmath and with the
same libm sin and cos gives the doubles CPython gives; cached on disk (core/jit_kernel.py).

``c`` packs the step's circuit: (2 pi / w_p, e_c, R_i, R_i + R_L, L_i, eta_g, c_f,
1/eta_g - 1, R_L), SI units; ``g`` the generator, once at build time (``GENERATOR``).
"""
from __future__ import annotations

import math

from wavefoil_twin.core.jit_kernel import kernel

SQRT3_2 = math.sqrt(3.0) / 2.0
MAX_STIFF_PRODUCT = 2.0          # dt_sub * (R_i + R_L) / L_i
MAX_PHASE_ADVANCE_RAD = 0.5      # electrical angle per substep
MAX_ACCURACY_SUBSTEPS = 1000     # cap for the phase-advance criterion only
# ``g``, the generator's constants in this order (core/pto.PtoStepper packs it), SI units:
# 2 pi / w_p, e_c, R_i, L_i, eta_g, c_f, 1/eta_g - 1, 1.5 e_c^2, the configured R_L, R_L min,
# R_L max, w_p
GENERATOR = ('k', 'e_c', 'r_i', 'ind', 'eta', 'c_f', 'conv', 'c15', 'r_config', 'r_min', 'r_max',
             'pole_width')
# ``state``, the stepper's float64 state array, by index: the phase currents i_u, i_v, i_w [A];
# the ledger W_mech, E_load, E_cu, E_conv, E_fric [J]; the count of clipped steps; the RK4
# substeps of the last step; 1.0 while ``held`` holds the outputs of a foil at rest, and the
# damping command [N s/m] (NaN: none) they were computed for
CURRENTS, LEDGER, CLIPPED, SUBSTEPS_USED, RESTING, REST_COMMAND = 0, 3, 8, 9, 10, 11
STATE_SIZE = 12


@kernel
def rhs(c, h0, v0, a0, tau, y):
    """State derivative at ``tau`` [s] into the step, the relative heave extrapolated from the
    held h_e, h_e', h_e'': the phase EMFs e_c v cos(2 pi h / w_p - delta_p) (eq. 3.65), the
    R-L circuits (eq. 3.66) and the ledger's rates -F v, R_L i^2, R_i i^2, sum e_p i_p
    (1/eta_g - 1), c_f v^2."""
    k, e_c, r_i, r_tot, ind, eta, c_f, conv, r_load = c
    theta = k * (h0 + tau * (v0 + 0.5 * a0 * tau))
    cu = math.cos(theta)
    half, s3 = -0.5 * cu, SQRT3_2 * math.sin(theta)
    cv, cw, v = half + s3, half - s3, v0 + a0 * tau
    ecv = e_c * v
    inductive = ind > 0.0
    if inductive:
        iu, iv, iw = y[0], y[1], y[2]
    else:
        g = ecv / r_tot
        iu, iv, iw = g * cu, g * cv, g * cw
    ki = cu * iu + cv * iv + cw * iw          # sum k_p i_p: -F eta_g / e_c
    sq = iu * iu + iv * iv + iw * iw
    di_u = di_v = di_w = 0.0
    if inductive:
        di_u = (ecv * cu - r_tot * iu) / ind
        di_v = (ecv * cv - r_tot * iv) / ind
        di_w = (ecv * cw - r_tot * iw) / ind
    return (di_u, di_v, di_w, e_c * ki / eta * v, r_load * sq, r_i * sq, conv * (ecv * ki),
            c_f * v * v)


@kernel
def _axpy(y, a, k):
    """y + a k for 8-tuples."""
    return (y[0] + a * k[0], y[1] + a * k[1], y[2] + a * k[2], y[3] + a * k[3],
            y[4] + a * k[4], y[5] + a * k[5], y[6] + a * k[6], y[7] + a * k[7])


@kernel
def advance(c, h0, v0, a0, y, n, dt):
    """``n`` classical RK4 substeps over ``dt`` [s] (core/stepper.rk4_step's arithmetic) from
    the state ``y``; returns the state at the step's end."""
    h = dt / n
    hh = 0.5 * h
    h6 = h / 6.0
    for j in range(n):
        t = j * dt / n
        k1 = rhs(c, h0, v0, a0, t, y)
        k2 = rhs(c, h0, v0, a0, t + hh, _axpy(y, hh, k1))
        k3 = rhs(c, h0, v0, a0, t + hh, _axpy(y, hh, k2))
        k4 = rhs(c, h0, v0, a0, t + h, _axpy(y, h, k3))
        y = (y[0] + h6 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
             y[1] + h6 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
             y[2] + h6 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2]),
             y[3] + h6 * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3]),
             y[4] + h6 * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4]),
             y[5] + h6 * (k1[5] + 2.0 * k2[5] + 2.0 * k3[5] + k4[5]),
             y[6] + h6 * (k1[6] + 2.0 * k2[6] + 2.0 * k3[6] + k4[6]),
             y[7] + h6 * (k1[7] + 2.0 * k2[7] + 2.0 * k3[7] + k4[7]))
    return y


@kernel
def realise_damping(g, cmd):
    """(R_L [ohm], clipped) for a generator damping command ``cmd`` [N s/m] (core/pto.py
    ``_realise_damping``, the same expressions): NaN the configured load, clipped to the
    load limits."""
    r_i, eta, c15, r_config, r_min, r_max = g[2], g[4], g[7], g[8], g[9], g[10]
    if math.isnan(cmd):
        return r_config, False
    if cmd <= 0.0:
        return r_max, True
    raw = c15 / (eta * cmd) - r_i
    if raw < r_min:
        return r_min, True
    if raw > r_max:
        return r_max, True
    return raw, False


@kernel
def substep_count(g, n_min, dt, r_tot, v0, a0):
    """RK4 substeps of a step: at least ``n_min``, ``dt_sub (R_i + R_L) / L_i <= 2`` and at most
    0.5 rad of electrical angle per substep (capped at 1000 for that criterion)."""
    ind, pole_width = g[3], g[11]
    n = n_min
    if ind > 0.0:
        n = max(n, int(math.ceil(dt * r_tot / (ind * MAX_STIFF_PRODUCT))))
    v_max = max(abs(v0), abs(v0 + a0 * dt))     # v is linear in tau: extremes at ends
    angle = 2.0 * math.pi * v_max * dt / pole_width
    x = angle / MAX_PHASE_ADVANCE_RAD
    n_acc = MAX_ACCURACY_SUBSTEPS if x > MAX_ACCURACY_SUBSTEPS else int(math.ceil(x))
    return max(n, n_acc)


@kernel
def _copy(source, target):
    """target[:] = source for 1-D arrays of one length (a loop: cheaper to compile)."""
    for j in range(source.size):
        target[j] = source[j]


@kernel
def whole_step(t_s, dt_s, inputs, outputs, args):
    """PtoStepper.step from ``t_s`` to ``t_s + dt_s`` [s] (core/stepper.py's compiled step).

    ``inputs``: the relative heave h_e [m], its rate [m/s] and acceleration [m/s^2] and the
    damping command [N s/m] (NaN: none), held over the step; ``outputs``: the 21 values of
    PtoStepper.output_signals as core/pto.py's module doc gives them: the force in the current
    form ``-e_c sum(k_p i_p) / eta_g``, load power and phase voltages from R_L (eq. 3.67), the
    EMFs (eq. 3.65), the ledger and the magnetic energy. ``args``: (``state``, float64 array
    as ``STATE_SIZE`` lays it out; ``held``, the 21 outputs of the foil at rest; ``g``,
    ``GENERATOR``; the minimum substep count, int).

    A foil at rest (no relative motion, no current) takes no substeps; a locked foil leaves the
    circuit and the ledger as they are, so while it rests with the same command (NaN equals
    NaN: no command either time) the held outputs are exact.
    """
    state, held, g, n_min = args
    h0, v0, a0, cmd = inputs[0], inputs[1], inputs[2], inputs[3]
    at_rest = (v0 == 0.0 and a0 == 0.0 and state[CURRENTS] == 0.0
               and state[CURRENTS + 1] == 0.0 and state[CURRENTS + 2] == 0.0)
    rest_cmd = state[REST_COMMAND]
    if at_rest and state[RESTING] == 1.0 and (
            rest_cmd == cmd or (rest_cmd != rest_cmd and cmd != cmd)):
        state[SUBSTEPS_USED] = 0.0
        _copy(held, outputs)
        return
    k, e_c, r_i, ind, eta, c_f, conv, c15 = g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7]
    r_load, clipped = realise_damping(g, cmd)
    if clipped:
        state[CLIPPED] += 1.0
    r_tot = r_i + r_load
    y = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if ind > 0.0:
        y = (state[CURRENTS], state[CURRENTS + 1], state[CURRENTS + 2], 0.0, 0.0, 0.0, 0.0,
             0.0)
    n = 0 if at_rest else substep_count(g, n_min, dt_s, r_tot, v0, a0)
    if n > 0:
        y = advance((k, e_c, r_i, r_tot, ind, eta, c_f, conv, r_load), h0, v0, a0, y, n, dt_s)
    theta = k * (h0 + dt_s * (v0 + 0.5 * a0 * dt_s))
    cu, sn = math.cos(theta), math.sin(theta)
    cv, cw, v = -0.5 * cu + SQRT3_2 * sn, -0.5 * cu - SQRT3_2 * sn, v0 + a0 * dt_s
    if ind > 0.0:
        iu, iv, iw = y[0], y[1], y[2]
    else:
        gain = e_c * v / r_tot
        iu, iv, iw = gain * cu, gain * cv, gain * cw
    for j in range(5):
        state[LEDGER + j] += y[3 + j]
    sq = iu * iu + iv * iv + iw * iw
    ecv = e_c * v
    c_gen = c15 / (eta * (r_i + r_load))
    outputs[0], outputs[1], outputs[2] = c_f + c_gen, c_gen, r_load
    outputs[3] = -e_c * (cu * iu + cv * iv + cw * iw) / eta
    outputs[4], outputs[5], outputs[6], outputs[7] = r_load * sq, iu, iv, iw
    outputs[8], outputs[9], outputs[10] = r_load * iu, r_load * iv, r_load * iw
    outputs[11], outputs[12], outputs[13] = ecv * cu, ecv * cv, ecv * cw
    outputs[14], outputs[15] = state[LEDGER + 1], state[LEDGER]
    outputs[16], outputs[17], outputs[18] = state[LEDGER + 2], state[LEDGER + 3], state[LEDGER + 4]
    outputs[19], outputs[20] = 0.5 * ind * sq, state[CLIPPED]
    state[CURRENTS], state[CURRENTS + 1], state[CURRENTS + 2] = iu, iv, iw
    state[SUBSTEPS_USED] = n
    resting = at_rest and not clipped
    state[RESTING] = 1.0 if resting else 0.0
    if resting:
        state[REST_COMMAND] = cmd
        _copy(outputs, held)
