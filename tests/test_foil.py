"""Foil model (thesis eq. 3.31-3.51) in limits with closed-form answers."""
import math

import pytest

from wavefoil_twin.core.foil import FoilParams, FoilStepper
from wavefoil_twin.core.stepper import NO_COMMAND
from wavefoil_twin.errors import TwinConfigError


def towed_inputs(foil_id, U, w=0.0, we=0.0, lock=1.0):
    """A hull towed at U in calm water with a steady upward flow w at the foil."""
    inputs = {name: 0.0 for name in FoilStepper(foil_id, FoilParams(x_m=1.0)).input_signals}
    inputs.update({'hull.surge_speed_m_s': U, 'hull.encounter_frequency_rad_s': we,
                   f'wave.orbital.{foil_id}.w_m_s': w, f'pto.{foil_id}.damping_n_s_m': 300.0,
                   'control.heave_lock': lock})
    return inputs


def settle(stepper, inputs, seconds=20.0, dt=0.01):
    out = None
    for n in range(int(seconds / dt)):
        out = stepper.step(n * dt, dt, inputs)
    return out


def test_symmetric_foil_in_uniform_flow_stays_at_zero_pitch():
    out = settle(FoilStepper('fwd', FoilParams(x_m=1.2)), towed_inputs('fwd', 0.6), 5.0)
    assert out['foil.fwd.pitch_rad'] == 0.0
    assert out['foil.fwd.lift_n'] == 0.0
    assert out['foil.fwd.force_x_n'] < 0.0                     # profile drag only


@pytest.mark.parametrize('spring', [10.0, 40.0])
@pytest.mark.parametrize('U', [0.4, 0.8])
def test_static_pitch_balances_spring_and_quarter_chord_lift(spring, U):
    """Steady upflow w: k_theta theta = (c/4) L, L = pi rho c s AR/(AR+2) U (w - U theta)."""
    p = FoilParams(x_m=1.2, spring_constant_nm_per_rad=spring, pitch_damping_nm_s_per_rad=3.0)
    w = 0.01
    out = settle(FoilStepper('fwd', p), towed_inputs('fwd', U, w=w))
    ar = p.aspect_ratio
    K = math.pi * p.rho_kg_m3 * p.chord_m * p.span_m * ar / (ar + 2)   # C(0) = 1
    arm = p.chord_m / 4
    theta = arm * K * U * w / (spring + arm * K * U * U)
    assert out['foil.fwd.pitch_rad'] == pytest.approx(theta, rel=0.01)
    # the pitch is nose down (feathering into the upflow) and the lift upward
    assert out['foil.fwd.pitch_rad'] > 0.0 and out['foil.fwd.lift_n'] > 0.0
    assert out['foil.fwd.spring_moment_nm'] == pytest.approx(spring * theta, rel=0.01)


@pytest.mark.parametrize('direction', ['chord', 'flow'])
@pytest.mark.parametrize('spring', [10.0, 200.0])
def test_lift_direction_eq_3_48_3_49(spring, direction):
    """Steady upflow. 'chord' (the thesis, eq. 3.48-3.49): the force is L (sin beta, cos beta)
    plus drag along the relative flow, so a foil held near zero pitch (stiff spring) turns its
    lift into heave force, not thrust. 'flow': lift normal to the relative flow."""
    p = FoilParams(x_m=1.2, spring_constant_nm_per_rad=spring, pitch_damping_nm_s_per_rad=3.0,
                   lift_direction=direction)
    U, w = 0.5, 0.05
    out = settle(FoilStepper('fwd', p), towed_inputs('fwd', U, w=w))
    beta, lift, drag = out['foil.fwd.pitch_rad'], out['foil.fwd.lift_n'], out['foil.fwd.drag_n']
    V = math.hypot(U, w)
    assert lift > 0.0
    if direction == 'chord':
        fx, fz = lift * math.sin(beta) - drag * U / V, lift * math.cos(beta) + drag * w / V
    else:
        fx, fz = (lift * w - drag * U) / V, (lift * U + drag * w) / V
    assert out['foil.fwd.force_x_n'] == pytest.approx(fx, rel=1e-6, abs=1e-9)
    assert out['foil.fwd.force_z_n'] == pytest.approx(fz, rel=1e-6, abs=1e-9)


def test_unknown_lift_direction_is_refused():
    with pytest.raises(TwinConfigError, match=r"lift_direction must be 'chord' or 'flow', "
                                              r"got 'span'"):
        FoilParams(x_m=1.2, lift_direction='span')


def test_locked_foil_hands_its_inertia_to_the_hull():
    p = FoilParams(x_m=-1.2)
    s = FoilStepper('aft', p)
    out = s.step(0.0, 0.01, towed_inputs('aft', 0.5))
    assert 0.0 < out['foil.aft.inertia_z_kg'] < p.mass_kg + p.added_mass_kg
    free = s.step(0.01, 0.01, towed_inputs('aft', 0.5, lock=0.0))
    assert free['foil.aft.inertia_z_kg'] == 0.0


def test_free_foil_relative_heave_decays_with_pto_damping():
    """Unlocked in calm water the relative heave is a damped oscillator (eq. 3.59)."""
    p = FoilParams(x_m=1.2)
    s = FoilStepper('fwd', p)
    s.y = [0.0, 0.0, 0.05, 0.0]
    out = settle(s, towed_inputs('fwd', 0.0, lock=0.0), 10.0)
    assert abs(out['foil.fwd.relative_heave_m']) < 1e-3


def test_flat_plate_added_mass_eq_3_37():
    p = FoilParams(x_m=0.0, chord_m=0.2, span_m=1.5, rho_kg_m3=1025.0)
    assert p.added_mass_kg == pytest.approx(math.pi * 1025.0 * 0.1 ** 2 * 1.5)


@pytest.mark.parametrize('key, value, match', [
    ('chord_m', -0.1, 'foil.chord_m must be > 0, got -0.1'),
    ('spring_constant_nm_per_rad', -1.0, 'foil.spring_constant_nm_per_rad must be >= 0'),
    ('pivot_position', 2.0, r'foil.pivot_position must be in \[-1, 1\], got 2.0'),
])
def test_bad_foil_parameters(key, value, match):
    with pytest.raises(TwinConfigError, match=match):
        FoilParams(x_m=1.0, **{key: value})


def test_no_command_constant_is_negative():
    assert NO_COMMAND < 0.0
