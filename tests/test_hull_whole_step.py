"""The hull's compiled whole step (core/hull_kernel.py ``whole_step``, core/stepper.py's
contract): ``compiled_step`` is None only while the sea crossfades, the kernel called on its
args is ``step``, ``whole_step_ready`` asks for the excitation's rebuild after a turn, and
the setters write the state the kernel reads.
"""
import math

import numpy as np
import pytest

from wavefoil_twin.core import hold_kernel, hull_kernel, plane_kernel
from wavefoil_twin.core.lifting_surface import rudder_angle_after
from wavefoil_twin.core.waves import SeaState
from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_vessel

CASES = {'fleur': ('fleur', []),
         'fleur_following': ('fleur', ['waves.heading=following']),
         'fleur_held': ('fleur', ['hull.horizontal_plane=held']),
         'manoeuvre': ('autonaut5m', ['waves.relative_heading_deg=135', 'rudder.angle_deg=10']),
         'autonaut_table': ('autonaut', ['waves.heading=head'])}


def _hull(case):
    cfg, sets = CASES[case]
    return next(s for s in build_vessel(load_config(cfg, sets)).steppers if s.name == 'hull')


def _inputs(hull, i):
    """Foil inputs of step ``i``: a force that varies, the aft foil locked every other 20."""
    out = {}
    for j, f in enumerate(hull.foil_ids):
        s = math.sin(0.3 * i + j)
        out.update({f'foil.{f}.force_x_n': 4.0 + s, f'foil.{f}.force_z_n': 15.0 * s,
                    f'foil.{f}.moment_y_nm': -1.5 * s,
                    f'foil.{f}.inertia_z_kg': 3.0 if j == 1 and (i // 20) % 2 else 0.0,
                    f'foil.{f}.strut_stiffness_n_m': 200.0, f'foil.{f}.strut_damping_n_s_m': 30.0,
                    f'foil.{f}.heave_rate_m_s': 0.01 * s, f'foil.{f}.relative_heave_accel_m_s2':
                    0.02 * s})
    if 'control.rudder_angle_rad' in hull.input_signals:
        out['control.rudder_angle_rad'] = 0.15 if i < 60 else math.nan
    return out


@pytest.mark.parametrize('case', sorted(CASES))
def test_the_kernel_on_compiled_steps_args_is_step(case):
    """Two hulls of one config: one stepped by ``step``, the other by whole_step on its
    args (as the engine's fused loop calls it), the same doubles in the outputs and state."""
    a, b = _hull(case), _hull(case)
    kind, args = b.compiled_step()
    assert kind == 'hull'
    inputs, outputs = np.empty(len(b.input_signals)), np.empty(len(b.output_signals))
    dt = 0.02
    for i in range(120):
        values = _inputs(a, i)
        want = a.step(i * dt, dt, values)
        assert hull_kernel.whole_step_ready(args)
        inputs[:] = [values[name] for name in b.input_signals]
        hull_kernel.whole_step(i * dt, dt, inputs, outputs, args)
        assert dict(zip(b.output_signals, outputs.tolist())) == want
    assert a.y.tolist() == b.y.tolist() and a.delta == b.delta
    assert want['hull.surge_speed_m_s'] != 0.0
    if case == 'manoeuvre':
        assert a.delta != 0.0 and want['hull.yaw_rate_rad_s'] != 0.0


def test_a_crossfade_steps_in_python_until_it_ends():
    hull = _hull('manoeuvre')
    inputs, dt = _inputs(hull, 0), 0.125
    for i in range(4):
        hull.step(i * dt, dt, inputs)
    new = SeaState.regular(amplitude_m=0.2, frequency_hz=0.35, heading='head', axis_rad=0.5)
    args = hull.compiled_step()[1]
    with pytest.raises(TwinConfigError, match='transition_s must be >= 0'):
        hull.set_sea_state(new, 0.5, -1.0)
    assert hull.compiled_step()[1] is args                # nothing changed
    hull.set_sea_state(new, 0.5, 0.5)
    assert hull.compiled_step() is None
    for t in (0.5, 0.625, 0.75, 0.875):                  # before t0 + duration: fading
        hull.step(t, dt, inputs)
        assert hull.compiled_step() is None
    hull.step(1.0, dt, inputs)                           # the step at t0 + duration ends it
    kind, args = hull.compiled_step()
    assert kind == 'hull' and args[hull_kernel.SEA] == new.kernel_sea
    hull.set_sea_state(SeaState.regular(amplitude_m=0.1, frequency_hz=0.4), 1.125)
    assert hull.compiled_step()[1] is not args            # at once: new constants, no fade


def test_whole_step_ready_asks_for_the_excitation_rebuilt_after_a_turn():
    hull = _hull('manoeuvre')
    args = hull.compiled_step()[1]
    yaw0 = hull.excitation.yaw_rad
    hull.y[8] = yaw0 + 0.9 * hull_kernel.EXCITATION_YAW_STEP_RAD
    assert hull_kernel.whole_step_ready(args)
    hull.y[8] = yaw0 - 1.1 * hull_kernel.EXCITATION_YAW_STEP_RAD
    assert not hull_kernel.whole_step_ready(args)
    hull.step(0.0, 0.02, _inputs(hull, 0))       # step rebuilds it, on new args
    assert hull.excitation.yaw_rad == yaw0 - 1.1 * hull_kernel.EXCITATION_YAW_STEP_RAD
    args = hull.compiled_step()[1]
    assert args[hull_kernel.K][hull_kernel.K_YAW] == hull.excitation.yaw_rad
    assert hull_kernel.whole_step_ready(args)
    fleur = _hull('fleur_held')                   # no manoeuvring model: the heading is held
    assert fleur._plane is None
    fleur.y[8] = 1.0
    assert hull_kernel.whole_step_ready(fleur.compiled_step()[1])


def test_the_setters_write_the_kernels_state():
    hull = _hull('manoeuvre')
    args = hull.compiled_step()[1]
    hull.delta = 0.05
    assert args[hull_kernel.STATUS][hull_kernel.DELTA] == 0.05
    hull.step(0.0, 0.02, {**_inputs(hull, 0), 'control.rudder_angle_rad': math.nan})
    assert hull.delta == 0.05                      # no command: the rudder stays
    hull.set_current((0.3, -0.2), 0.02)
    assert hull.compiled_step()[1] is args and hull.current == (0.3, -0.2)
    out = hull.step(0.02, 0.02, _inputs(hull, 1))
    assert out['hull.east_m'] == out['hull.x_m'] + 0.3 * 0.02
    assert out['hull.north_m'] == out['hull.y_m'] - 0.2 * 0.02
    hull.y[3] = math.nan
    assert math.isnan(hull.step(0.04, 0.02, _inputs(hull, 2))['hull.heave_m'])


def test_the_table_low_pass_is_the_mean_speed_objects_own():
    """In head seas the 5 m AutoNaut's added resistance is its sea's table at the low-passed
    speed (hull.head_added_resistance: gerritsma_beukelman): the kernel advances the table
    object's own state."""
    hull = _hull('autonaut_table')
    table = hull._following_raw
    args = hull.compiled_step()[1]
    assert args[hull_kernel.K][hull_kernel.K_USE_TABLE] == 1.0
    assert args[hull_kernel.MEAN_SPEED] is table.state and table.mean_speed_m_s is None
    for i in range(3):
        out = hull.step(i * 0.02, 0.02, _inputs(hull, i))
    assert table.mean_speed_m_s is not None
    assert out['hull.added_resistance_n'] == (table.table(table.mean_speed_m_s)
                                              * hull.sea.ramp(0.04) ** 2
                                              * abs(hull._cos_mu))


def test_a_frequency_outside_the_table_is_counted_by_the_hull():
    hull = _hull('fleur')
    k = hull.compiled_step()[1][hull_kernel.TABLES][0]
    assert hull.clamped_count == 0
    hull.y[1] = 40.0                             # omega_e far beyond the table's end
    hull.step(0.0, 0.01, _inputs(hull, 0))
    assert hull.clamped_count == 1 and k[hold_kernel.HI] < 40.0


def test_the_rudder_rate_limit_is_the_kernels():
    rudder = _hull('manoeuvre')._rudder
    for delta, command, dt in [(0.0, 0.3, 0.02), (0.1, -1.0, 0.5), (0.2, 0.2001, 0.01),
                               (0.05, math.inf, 0.1), (-0.0, 0.0, 0.1)]:
        got = rudder_angle_after(delta, command, dt, rudder)
        assert got == plane_kernel.rudder_angle(delta, command, dt, rudder.max_angle_rad,
                                                rudder.max_rate_rad_s)
    assert rudder_angle_after(0.0, 1.0, 0.02, rudder) == rudder.max_rate_rad_s * 0.02
