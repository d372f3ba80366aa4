"""PMTLG power take-off stepper (thesis section 3.3.1, eq. 3.65-3.69)."""
from __future__ import annotations

import dataclasses
import math
import re

import numba
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from wavefoil_twin.core import pto_kernel
from wavefoil_twin.core.pto import (
    PtoParams,
    PtoStepper,
    damping_range_n_s_m,
    equivalent_damping_n_s_m,
    load_for_damping_ohm,
    pto_setting,
)
from wavefoil_twin.errors import IntegrationError, TwinConfigError

NAN = math.nan
CMD = 'control.pto_damping_n_s_m'
DEFAULT = PtoParams()


def heave_inputs(foil_id, t, amplitude_m, omega_rad_s, phase_rad=0.0):
    """Sinusoidal relative heave h = A sin(w t + phase) and its derivatives at t."""
    arg = omega_rad_s * t + phase_rad
    return {
        f'foil.{foil_id}.relative_heave_m': amplitude_m * math.sin(arg),
        f'foil.{foil_id}.relative_heave_rate_m_s': amplitude_m * omega_rad_s * math.cos(arg),
        f'foil.{foil_id}.relative_heave_accel_m_s2':
            -amplitude_m * omega_rad_s ** 2 * math.sin(arg),
    }


def run(stepper, dt_s, n_steps, amplitude_m, omega_rad_s, *, phase_rad=0.0,
        command=lambda t: NAN):
    """Drive a stepper; return (t at step ends, list of output dicts, list of step inputs)."""
    outs, ins = [], []
    for n in range(n_steps):
        t = n * dt_s
        inputs = heave_inputs(stepper.foil_id, t, amplitude_m, omega_rad_s, phase_rad)
        inputs[CMD] = command(t)
        outs.append(stepper.step(t, dt_s, inputs))
        ins.append(inputs)
    return np.arange(1, n_steps + 1) * dt_s, outs, ins


def series(outs, foil_id, quantity):
    return np.array([o[f'pto.{foil_id}.{quantity}'] for o in outs])


# --- 1. R-L circuit dynamics ----------------------------------------------------------------

def test_rl_small_amplitude_matches_phasor():
    """A << w_p: e_u = e_c dh/dt (cos term = 1), so i_u is the R-L phasor response."""
    params = PtoParams(inductance_h=0.5, pole_width_m=0.03)   # tau = 0.144 s: visible lag
    amp, omega, dt = 1e-4 * params.pole_width_m, 2 * math.pi * 0.8, 0.005
    period = 2 * math.pi / omega
    n_steps = round(8 * period / dt)
    stepper = PtoStepper('fwd', params)
    t, outs, _ = run(stepper, dt, n_steps, amp, omega)
    i_u = series(outs, 'fwd', 'current_u_a')
    last = t > t[-1] - 3 * period                              # steady state, 3 periods
    basis = np.column_stack([np.cos(omega * t[last]), np.sin(omega * t[last])])
    (a, b), *_ = np.linalg.lstsq(basis, i_u[last], rcond=None)
    r_tot = params.internal_resistance_ohm + params.load_resistance_ohm
    x_l = omega * params.inductance_h
    expected_amp = params.emf_constant_v_s_per_m * amp * omega / math.hypot(r_tot, x_l)
    expected_lag = math.atan2(x_l, r_tot)
    assert math.hypot(a, b) == pytest.approx(expected_amp, rel=1e-3)
    assert math.atan2(b, a) == pytest.approx(expected_lag, rel=1e-3)


def reference_currents(params, amplitude_m, omega_rad_s, phase_rad, t_eval):
    """Independent high-resolution solution of eq. 3.65-3.66 with the exact sinusoid."""
    e_c, k = params.emf_constant_v_s_per_m, 2 * np.pi / params.pole_width_m
    r_tot = params.internal_resistance_ohm + params.load_resistance_ohm
    deltas = np.array([0.0, 2 * np.pi / 3, 4 * np.pi / 3])

    def rhs(t, i):
        h = amplitude_m * np.sin(omega_rad_s * t + phase_rad)
        v = amplitude_m * omega_rad_s * np.cos(omega_rad_s * t + phase_rad)
        emf = e_c * v * np.cos(k * h - deltas)
        return (emf - r_tot * i) / params.inductance_h

    sol = solve_ivp(rhs, (0.0, t_eval[-1]), np.zeros(3), method='DOP853', t_eval=t_eval,
                    rtol=1e-11, atol=1e-12, max_step=2e-4)
    assert sol.success
    return sol.y


@pytest.mark.parametrize('inductance_h', [2e-3, 2e-2])
@pytest.mark.parametrize('amplitude_over_pole', [0.3, 2.0])
def test_rl_matches_solve_ivp(inductance_h, amplitude_over_pole):
    params = PtoParams(inductance_h=inductance_h)
    amp, omega, dt = amplitude_over_pole * params.pole_width_m, 2 * math.pi * 0.8, 0.005
    phase = -math.pi / 2                                        # start at rest: no EMF jump
    n_steps = round(3 * 2 * math.pi / omega / dt)
    t, outs, _ = run(PtoStepper('aft', params), dt, n_steps, amp, omega, phase_rad=phase)
    ref = reference_currents(params, amp, omega, phase, t)
    for j, ph in enumerate('uvw'):
        i_ph = series(outs, 'aft', f'current_{ph}_a')
        peak = np.max(np.abs(ref[j]))
        assert np.max(np.abs(i_ph - ref[j])) <= 1e-3 * peak
        assert np.max(np.abs(i_ph)) == pytest.approx(peak, rel=1e-3)


# --- 2. Resistive limit: a linear damper -----------------------------------------------------

@pytest.mark.parametrize(('internal_resistance_ohm', 'inductance_h'),
                         [(3.0, 0.0), (0.0, 0.0), (3.0, 1e-4)])
@pytest.mark.parametrize('frequency_hz', [0.5, 0.8])
def test_resistive_limit_power_and_force(internal_resistance_ohm, inductance_h, frequency_hz):
    params = PtoParams(internal_resistance_ohm=internal_resistance_ohm,
                       inductance_h=inductance_h)
    amp, omega, dt = 0.05, 2 * math.pi * frequency_hz, 0.01
    period = 2 * math.pi / omega
    n_per = round(period / dt)
    n_periods = 2
    stepper = PtoStepper('fwd', params)
    t, outs, ins = run(stepper, dt, n_periods * n_per, amp, omega)
    c_pto = equivalent_damping_n_s_m(params, params.load_resistance_ohm)
    r_l, r_i = params.load_resistance_ohm, params.internal_resistance_ohm
    # load power = R_L/(R_i + R_L) * eta_g * mechanical power; mean mech power = c w^2 A^2 / 2
    expected = r_l / (r_i + r_l) * params.generator_efficiency * 0.5 * c_pto * (omega * amp) ** 2
    energy = series(outs, 'fwd', 'energy_j')
    mean_from_energy = energy[-1] / t[-1]
    assert mean_from_energy == pytest.approx(expected, rel=0.01)
    whole = slice(len(t) - n_per * (len(t) // n_per), None)
    assert np.mean(series(outs, 'fwd', 'power_w')[whole]) == pytest.approx(expected, rel=0.01)
    # force opposes the rate: F = -c_pto v, with v the step's extrapolated end velocity
    v_end = np.array([i['foil.fwd.relative_heave_rate_m_s']
                      + dt * i['foil.fwd.relative_heave_accel_m_s2'] for i in ins])
    force = series(outs, 'fwd', 'force_n')
    peak = c_pto * omega * amp
    tol = 1e-9 if inductance_h == 0.0 else 2e-3
    assert np.max(np.abs(force + c_pto * v_end)) <= tol * peak
    if internal_resistance_ohm == 0.0 and inductance_h == 0.0:
        # eq. 3.68 form F = -P / (v eta_g) agrees where v is not near zero
        power = series(outs, 'fwd', 'power_w')
        ok = np.abs(v_end) > 0.1 * omega * amp
        eq368 = -power[ok] / (v_end[ok] * params.generator_efficiency)
        np.testing.assert_allclose(force[ok], eq368, rtol=1e-9)


# --- 3. Energy ledger -----------------------------------------------------------------------

def stepped_command(t):
    """Damping command schedule over 20 periods at 0.8 Hz: NaN, in range, clipped, NaN."""
    for t_end, value in [(5.0, NAN), (9.0, 100.0), (13.0, 200.0), (16.0, 1e4), (19.0, 10.0)]:
        if t < t_end:
            return value
    return NAN


@pytest.mark.parametrize('foil_id', ['fwd', 'aft'])
@pytest.mark.parametrize(('amplitude_m', 'frequency_hz'), [(0.09, 0.8), (0.03, 0.5)])
@pytest.mark.parametrize('command', [lambda t: NAN, stepped_command],
                         ids=['configured_load', 'commands_changing'])
def test_energy_ledger(foil_id, amplitude_m, frequency_hz, command):
    params = DEFAULT
    omega, dt = 2 * math.pi * frequency_hz, 0.01
    n_steps = round(20 * 2 * math.pi / omega / dt)
    t, outs, _ = run(PtoStepper(foil_id, params), dt, n_steps, amplitude_m, omega,
                     command=command)
    last = outs[-1]
    q = f'pto.{foil_id}.'
    work = last[q + 'mechanical_work_j']
    booked = (last[q + 'energy_j'] + last[q + 'copper_loss_j'] + last[q + 'conversion_loss_j']
              + last[q + 'magnetic_energy_j'])
    assert work > 0.0
    assert abs(work - booked) <= 0.01 * work
    # the generator absorbs int c_pto(t) v^2 dt (linear damper, inductive lag negligible)
    t0 = t - dt
    v2_int = 0.5 * (amplitude_m * omega) ** 2 * (
        dt + (np.sin(2 * omega * t) - np.sin(2 * omega * t0)) / (2 * omega))
    c_gen = series(outs, foil_id, 'generator_damping_n_s_m')
    assert work == pytest.approx(float(np.sum(c_gen * v2_int)), rel=0.01)
    # friction booked separately: int c_f v^2 dt
    assert last[q + 'friction_loss_j'] == pytest.approx(
        params.friction_damping_n_s_m * float(np.sum(v2_int)), rel=0.01)
    damping = series(outs, foil_id, 'damping_n_s_m')
    np.testing.assert_allclose(damping, c_gen + params.friction_damping_n_s_m, rtol=1e-15)


# --- 4. Damping command mapping -------------------------------------------------------------

@pytest.mark.parametrize('fraction', np.linspace(0.0, 1.0, 7))
def test_damping_round_trip(fraction):
    c_min, c_max = damping_range_n_s_m(DEFAULT)
    c = c_min + fraction * (c_max - c_min)
    r_l = load_for_damping_ohm(DEFAULT, c)
    assert DEFAULT.min_load_resistance_ohm <= r_l <= DEFAULT.max_load_resistance_ohm
    assert equivalent_damping_n_s_m(DEFAULT, r_l) == pytest.approx(c, rel=1e-12)


def test_damping_range_formula():
    p = DEFAULT
    c_min, c_max = damping_range_n_s_m(p)
    gain = 3 * p.emf_constant_v_s_per_m ** 2 / (2 * p.generator_efficiency)
    assert c_max == pytest.approx(gain / (p.internal_resistance_ohm
                                          + p.min_load_resistance_ohm), rel=1e-15)
    assert c_min == pytest.approx(gain / (p.internal_resistance_ohm
                                          + p.max_load_resistance_ohm), rel=1e-15)


@pytest.mark.parametrize(('command', 'expected_load'), [
    (NAN, DEFAULT.load_resistance_ohm),
    (0.5 * damping_range_n_s_m(DEFAULT)[0], DEFAULT.max_load_resistance_ohm),
    (0.0, DEFAULT.max_load_resistance_ohm),
    (-5.0, DEFAULT.max_load_resistance_ohm),
    (2.0 * damping_range_n_s_m(DEFAULT)[1], DEFAULT.min_load_resistance_ohm),
    (math.inf, DEFAULT.min_load_resistance_ohm),
])
def test_load_for_damping_limits(command, expected_load):
    assert load_for_damping_ohm(DEFAULT, command) == expected_load


def test_stepper_counts_clipped_commands():
    c_min, c_max = damping_range_n_s_m(DEFAULT)
    commands = [NAN, 100.0, 0.5 * c_min, 2 * c_max, math.inf, 150.0, -5.0, NAN]
    expected_counts = [0, 0, 1, 2, 3, 3, 4, 4]
    stepper = PtoStepper('fwd', DEFAULT)
    for n, (cmd, count) in enumerate(zip(commands, expected_counts)):
        t = n * 0.01
        inputs = heave_inputs('fwd', t, 0.05, 5.0)
        inputs[CMD] = cmd
        out = stepper.step(t, 0.01, inputs)
        assert out['pto.fwd.damping_clipped'] == count
        load = out['pto.fwd.load_resistance_ohm']
        assert load == load_for_damping_ohm(DEFAULT, cmd)
        assert out['pto.fwd.generator_damping_n_s_m'] == equivalent_damping_n_s_m(DEFAULT, load)
    # 3 e_c^2 / (2 eta_g (R_i + R_L)) = 3 * 15.12^2 / (2 * 0.4 * 3.47)
    assert equivalent_damping_n_s_m(DEFAULT, 0.47) == pytest.approx(247.0617, rel=1e-5)


# --- 5. Configuration errors ----------------------------------------------------------------

@pytest.mark.parametrize(('key', 'value'), [
    ('load_resistance_ohm', 0.0),
    ('load_resistance_ohm', -0.47),
    ('load_resistance_ohm', NAN),
    ('load_resistance_ohm', 50.0),               # outside [min, max]
    ('generator_efficiency', 0.0),
    ('generator_efficiency', 1.01),
    ('generator_efficiency', NAN),
    ('friction_damping_n_s_m', -1.0),
    ('emf_constant_v_s_per_m', 0.0),
    ('pole_width_m', -0.03),
    ('internal_resistance_ohm', -0.1),
    ('inductance_h', -1e-3),
    ('min_load_resistance_ohm', 0.0),
    ('max_load_resistance_ohm', math.inf),
    ('min_load_resistance_ohm', 0.47 + 30.0),    # above max
])
def test_invalid_params_name_the_key(key, value):
    with pytest.raises(TwinConfigError, match=re.escape(f'pto.{key} must')):
        PtoParams(**{key: value})


def test_params_frozen_and_kw_only():
    with pytest.raises(dataclasses.FrozenInstanceError, match='load_resistance_ohm'):
        DEFAULT.load_resistance_ohm = 1.0  # type: ignore[misc]
    with pytest.raises(TypeError, match='positional'):
        PtoParams(20.0)  # type: ignore[misc]


@pytest.mark.parametrize(('foil_id', 'substeps', 'pattern'), [
    ('mid', 4, 'pto foil_id must be one of'),
    ('fwd', 0, 'pto.substeps must be an int >= 1'),
    ('fwd', 2.5, 'pto.substeps must be an int >= 1'),
])
def test_invalid_stepper_arguments(foil_id, substeps, pattern):
    with pytest.raises(TwinConfigError, match=pattern):
        PtoStepper(foil_id, DEFAULT, substeps=substeps)


def test_equivalent_damping_rejects_bad_load():
    with pytest.raises(TwinConfigError, match='load_resistance_ohm must be > 0'):
        equivalent_damping_n_s_m(DEFAULT, 0.0)


# --- 6. Contract and determinism ------------------------------------------------------------

@pytest.mark.parametrize('foil_id', ['fwd', 'aft'])
def test_signal_contract(foil_id):
    stepper = PtoStepper(foil_id, DEFAULT)
    assert stepper.name == f'pto.{foil_id}'
    assert stepper.input_signals == (
        f'foil.{foil_id}.relative_heave_m', f'foil.{foil_id}.relative_heave_rate_m_s',
        f'foil.{foil_id}.relative_heave_accel_m_s2', CMD)
    init = stepper.initial_outputs()
    assert tuple(init) == stepper.output_signals
    assert len(stepper.output_signals) == 21
    nonzero = {k: v for k, v in init.items() if v != 0.0}
    c_gen = equivalent_damping_n_s_m(DEFAULT, 0.47)
    assert nonzero == {f'pto.{foil_id}.damping_n_s_m': 100.0 + c_gen,
                       f'pto.{foil_id}.generator_damping_n_s_m': c_gen,
                       f'pto.{foil_id}.load_resistance_ohm': 0.47}
    inputs = heave_inputs(foil_id, 0.0, 0.05, 5.0)
    inputs[CMD] = NAN
    out = stepper.step(0.0, 0.01, inputs)
    assert tuple(out) == stepper.output_signals
    assert all(type(v) is float for v in out.values())


def test_deterministic_bit_identical():
    def one_run():
        _, outs, _ = run(PtoStepper('aft', DEFAULT), 0.01, 600, 0.09, 2 * math.pi * 0.8,
                         command=stepped_command)
        return [[v.hex() for v in o.values()] for o in outs]

    assert one_run() == one_run()


@pytest.mark.parametrize('inductance_h', [0.0, 2e-3])
def test_the_kernel_through_compiled_step_is_the_step(inductance_h):
    """pto_kernel.whole_step called with compiled_step's args gives step()'s outputs bit for
    bit, the locked foil's held outputs and the substep count included; the fwd and aft PTO
    give args of one numba type."""
    params = PtoParams(inductance_h=inductance_h)
    stepper, twin = PtoStepper('fwd', params), PtoStepper('fwd', params)
    kind, args = twin.compiled_step()
    assert kind == 'pto'
    x, y = np.zeros(4), np.zeros(21)
    substeps = []
    for n in range(90):
        t = n * 0.01
        inputs = heave_inputs('fwd', t, 0.05 if 10 <= n < 60 else 0.0, 5.0)   # locked, free
        inputs[CMD] = NAN if n < 30 or n >= 80 else 150.0
        out = stepper.step(t, 0.01, inputs)
        x[:] = [inputs[k] for k in stepper.input_signals]
        pto_kernel.whole_step(t, 0.01, x, y, args)
        assert y.tobytes() == np.array(list(out.values())).tobytes(), n
        assert twin.substeps_used == stepper.substeps_used
        substeps.append(stepper.substeps_used)
    # at rest without current, no substeps; an inductive circuit's currents decay, never to 0
    assert substeps[5] == 0 and min(substeps[10:60]) >= 4
    assert (substeps[85] == 0) == (inductance_h == 0.0)
    aft = PtoStepper('aft', PtoParams(inductance_h=0.0), substeps=9).compiled_step()[1]
    assert numba.typeof(aft) == numba.typeof(args)


@pytest.mark.parametrize('dt_s', [0.0, -0.01, math.inf, NAN])
def test_a_bad_step_raises_config_error(dt_s):
    inputs = heave_inputs('fwd', 0.0, 0.05, 5.0)
    inputs[CMD] = NAN
    with pytest.raises(TwinConfigError, match=r'pto\.fwd: dt_s must be finite and > 0'):
        PtoStepper('fwd', DEFAULT).step(0.0, dt_s, inputs)


@pytest.mark.parametrize('bad_key', ['foil.aft.relative_heave_m',
                                     'foil.aft.relative_heave_rate_m_s'])
def test_non_finite_input_raises_integration_error(bad_key):
    stepper = PtoStepper('aft', DEFAULT)
    inputs = heave_inputs('aft', 0.0, 0.05, 5.0)
    inputs[CMD] = NAN
    inputs[bad_key] = NAN
    with pytest.raises(IntegrationError, match=re.escape('pto.aft: state non-finite')):
        stepper.step(0.0, 0.01, inputs)


def test_only_nan_means_no_command():
    """NaN keeps the configured load; a negative number is a (too small) damping command, not
    "no command": it gets the largest load and counts as clipped."""
    loads = {}
    for command in (NAN, -1.0):
        stepper = PtoStepper('fwd', DEFAULT)
        inputs = heave_inputs('fwd', 0.0, 0.05, 5.0)
        inputs[CMD] = command
        out = stepper.step(0.0, 0.01, inputs)
        loads[command] = out['pto.fwd.load_resistance_ohm'], out['pto.fwd.damping_clipped']
    assert loads[NAN] == (DEFAULT.load_resistance_ohm, 0.0)
    assert loads[-1.0] == (DEFAULT.max_load_resistance_ohm, 1.0)


# --- 7. Power balance and the damping setting -------------------------------------------------

@pytest.mark.parametrize('inductance_h', [0.0, 2e-3])
@pytest.mark.parametrize('command', [NAN, 150.0])
def test_power_balance_from_the_outputs(inductance_h, command):
    """Instant by instant, from the published signals alone: the mechanical power the foil puts
    into the generator, -F h_e', is the load power R_L sum i^2 plus the winding loss
    R_i sum i^2 plus the conversion loss (1/eta_g - 1) sum e_p i_p plus the rate of change of
    the magnetic energy (eq. 3.65-3.68 with the loss terms of the module doc)."""
    params = PtoParams(inductance_h=inductance_h)
    amp, omega, dt = 0.04, 2 * math.pi * 0.8, 0.005
    t, outs, ins = run(PtoStepper('fwd', params), dt, 400, amp, omega, command=lambda t: command)
    # h_e' at the step ends as the stepper extrapolates it from the held inputs
    v = np.array([i['foil.fwd.relative_heave_rate_m_s']
                  + dt * i['foil.fwd.relative_heave_accel_m_s2']
                  for i in ins])
    q = {name: series(outs, 'fwd', name) for name in (
        'force_n', 'power_w', 'current_u_a', 'current_v_a', 'current_w_a', 'emf_u_v',
        'emf_v_v', 'emf_w_v', 'magnetic_energy_j')}
    currents = [q[f'current_{p}_a'] for p in 'uvw']
    sum_i2 = sum(i * i for i in currents)
    sum_ei = sum(q[f'emf_{p}_v'] * i for p, i in zip('uvw', currents))
    mechanical = -q['force_n'] * v
    electrical = (q['power_w'] + params.internal_resistance_ohm * sum_i2
                  + (1.0 / params.generator_efficiency - 1.0) * sum_ei)
    if inductance_h == 0.0:
        np.testing.assert_allclose(mechanical, electrical, rtol=1e-12,
                                   atol=1e-12 * float(np.max(mechanical)))
    else:
        mag_rate = np.gradient(q['magnetic_energy_j'], t)
        inner = slice(50, -1)                                  # after the R-L start transient
        np.testing.assert_allclose(mechanical[inner], (electrical + mag_rate)[inner],
                                   atol=2e-3 * float(np.max(mechanical)))
    assert np.mean(mechanical[200:]) > 0.0                    # the foil does work on it


@pytest.mark.parametrize('command', [NAN, 60.0, 150.0, 250.0, 1e9, 0.0])
def test_setting_is_what_the_stepper_realises(command):
    setting = pto_setting(DEFAULT, command)
    inputs = heave_inputs('aft', 0.0, 0.05, 5.0)
    inputs[CMD] = command
    out = PtoStepper('aft', DEFAULT).step(0.0, 0.01, inputs)
    assert setting.load_resistance_ohm == out['pto.aft.load_resistance_ohm']
    assert setting.generator_damping_n_s_m == out['pto.aft.generator_damping_n_s_m']
    assert setting.damping_n_s_m == out['pto.aft.damping_n_s_m']
    assert setting.clipped == (out['pto.aft.damping_clipped'] == 1.0)


@pytest.mark.parametrize('command', [NAN, 100.0, 250.0])
@pytest.mark.parametrize('inductance_h', [0.0, 2e-3])
def test_setting_load_power_matches_the_circuit_over_time(command, inductance_h):
    """``PtoSetting.load_power_w`` of the damper's mean power 1/2 (c_f + c_pto) w^2 A^2 equals
    the mean R_L sum i^2 that the stepper integrates over whole periods."""
    params = PtoParams(inductance_h=inductance_h)
    amp, omega = 0.05, 2 * math.pi * 0.7
    per_period, n_periods = 200, 10
    dt = 2 * math.pi / omega / per_period
    t, outs, _ = run(PtoStepper('fwd', params), dt, per_period * n_periods, amp, omega,
                     command=lambda t: command)
    setting = pto_setting(params, command)
    damper_power = 0.5 * setting.damping_n_s_m * (omega * amp) ** 2
    measured = series(outs, 'fwd', 'energy_j')[-1] / t[-1]
    assert setting.load_power_w(damper_power) == pytest.approx(measured, rel=2e-3)
