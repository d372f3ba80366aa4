"""The controller's compiled step (core/control_kernel.py), the state its commands write and
the mode changes a helm makes, drained from the kernel's event buffer into mode_timeline."""
from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from wavefoil_twin.core import control_kernel
from wavefoil_twin.core.control import ControlParams, ControlStepper
from wavefoil_twin.core.helm import PlanLeg
from wavefoil_twin.core.signals import CONTROL, HELM, HULL
from wavefoil_twin.sim import engine
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.fused import CHUNK_STEPS
from wavefoil_twin.sim.model import build_vessel

NAN = math.nan
HYBRID = dict(mode='hybrid', speed_setpoint_m_s=0.33, min_damping_n_s_m=37.3,
              max_damping_n_s_m=276.5)


def _speed(n: int) -> dict[str, float]:
    return {HULL.surge_speed_m_s: 0.33 + 0.05 * math.sin(0.04 * n)}


def test_the_kernel_through_compiled_step_is_the_step():
    """control_kernel.whole_step called with compiled_step's args gives step()'s outputs bit
    for bit while missions command a mode, a damping, a setpoint and a rudder in between (the
    commands write the state the kernel reads)."""
    plan = {0: dict(mode='recovery'), 300: dict(mode='hybrid', pto_damping_n_s_m=150.0),
            600: dict(speed_setpoint_m_s=0.3, rudder_angle_rad=0.1), 900: dict(mode='propulsion'),
            1200: dict(mode='hybrid', speed_setpoint_m_s=0.35)}
    stepper, twin = ControlStepper(ControlParams()), ControlStepper(ControlParams())
    kind, args = twin.compiled_step()
    assert kind == 'control'
    x, y = np.zeros(1), np.zeros(5)
    for n in range(1500):
        if n in plan:
            stepper.command(**plan[n])
            twin.command(**plan[n])
        out = stepper.step(n * 0.01, 0.01, _speed(n))
        x[0] = _speed(n)[HULL.surge_speed_m_s]
        control_kernel.whole_step(n * 0.01, 0.01, x, y, args)
        assert y.tobytes() == np.array(list(out.values())).tobytes(), n
    assert stepper.mode_timeline == twin.mode_timeline
    assert [m for _, m in twin.mode_timeline] == ['propulsion', 'recovery', 'hybrid',
                                                  'propulsion', 'hybrid']
    assert twin.mode_timeline[2][0] == pytest.approx(3.0)


def test_commands_write_the_state_and_read_back():
    control = ControlStepper(ControlParams(mode='hybrid', pto_damping_n_s_m=100.0))
    assert (control.damping_command, control.speed_setpoint, control.damping) == \
        (100.0, None, 100.0)
    control.command(speed_setpoint_m_s=0.3, rudder_angle_rad=-0.2)
    assert (control.speed_setpoint, control.rudder) == (0.3, -0.2)
    out = control.step(0.0, 0.01, {HULL.surge_speed_m_s: 0.2})
    assert out[CONTROL.speed_setpoint_m_s] == 0.3 and out[CONTROL.rudder_angle_rad] == -0.2
    assert control._integral > 0.0                      # too slow: the integral grows
    control.command(pto_damping_n_s_m=120.0)
    assert control.speed_setpoint is None and control.damping_command == 120.0
    control.command(mode='recovery')
    out = control.step(0.01, 0.01, {HULL.surge_speed_m_s: 0.2})
    assert control.mode == 'recovery' and out[CONTROL.mode] == 1.0
    assert math.isnan(out[CONTROL.pto_damping_n_s_m])
    assert control.mode_timeline == [(0.0, 'hybrid'), (0.01, 'recovery')]


def test_the_args_have_one_numba_type_following_a_helm_or_not():
    one = ControlStepper(ControlParams()).compiled_step()[1]
    for params in (ControlParams(**HYBRID, transition_s=1, rudder_angle_rad=0),
                   ControlParams(follow_helm=True)):
        assert numba.typeof(ControlStepper(params).compiled_step()[1]) == numba.typeof(one)


def test_the_event_buffer_holds_a_run_of_the_engines_compiled_steps():
    """A mode changes at most once a step, and the engine drains the buffer (compiled_step)
    before each run of at most CHUNK_STEPS steps (control_kernel.EVENT_CAPACITY)."""
    assert control_kernel.EVENT_CAPACITY >= CHUNK_STEPS + 1


def _helm_inputs(n: int, speed: float) -> dict[str, float]:
    return {**_speed(n), HELM.rudder_angle_rad: NAN, HELM.speed_setpoint_m_s: speed}


def test_the_compiled_runs_drain_the_helms_mode_changes_into_the_timeline():
    """Runs of CHUNK_STEPS kernel calls on compiled_step's args, compiled_step before each (as
    the engine's fused loop makes them), give step()'s outputs and, read between the runs or
    within one, its mode_timeline: the helm's speed hold starting or ending every step (a full
    run of events), every 7th, and around mission commands. (The helm itself has no compiled
    step yet, so engine.run with a helm stays on the Python loop: this calls the kernel.)"""
    stepper = ControlStepper(ControlParams(mode='recovery', follow_helm=True))
    twin = ControlStepper(ControlParams(mode='recovery', follow_helm=True))
    x, y = np.zeros(3), np.zeros(5)
    runs = [(1, {}), (7, dict(mode='propulsion')), (1, dict(speed_setpoint_m_s=0.3)),
            (50, dict(mode='hybrid')), (3, dict(mode='recovery'))]
    n = 0
    for every, command in runs:
        stepper.command(**command)
        twin.command(**command)
        kind, args = twin.compiled_step()
        assert kind == 'control' and args[0][control_kernel.EVENT_COUNT] == 0.0
        for _ in range(CHUNK_STEPS):
            speed = 0.31 if (n // every) % 2 else NAN
            out = stepper.step(n * 0.01, 0.01, _helm_inputs(n, speed))
            x[:] = [_speed(n)[HULL.surge_speed_m_s], NAN, speed]
            control_kernel.whole_step(n * 0.01, 0.01, x, y, args)
            assert y.tobytes() == np.array(list(out.values())).tobytes(), n
            n += 1
            if n % 1234 == 0:
                assert twin.mode_timeline == stepper.mode_timeline      # read within a run
        assert twin.mode_timeline == stepper.mode_timeline, every
    timeline = stepper.mode_timeline
    assert len(timeline) > CHUNK_STEPS + 2 * CHUNK_STEPS // 7
    assert timeline[1:3] == [(0.02, 'hybrid'), (0.03, 'recovery')]
    assert [t for t, _ in timeline] == sorted(t for t, _ in timeline)


def _holding_vessel():
    """The 5 m vessel in recovery mode whose helm holds station against a current for 6 s."""
    dt_s = 0.015
    plan = [PlanLeg(kind='timed', max_steps=int(2 / dt_s), heading_rad=0.0),
            PlanLeg(kind='station_keep', waypoints_m=((0.0, 0.0),), max_steps=int(6 / dt_s),
                    station_steps=10 ** 6, station_method='hold'),
            PlanLeg(kind='timed', max_steps=int(4 / dt_s))]
    return build_vessel(load_config('config/autonaut5m.yaml', [
        'hull.horizontal_plane=free', 'current.speed_m_s=0.49', 'current.direction_to_deg=270',
        'control.mode=recovery']), plan=plan), dt_s


def test_an_engine_run_following_a_helm_gives_the_python_loops_rows_and_timeline():
    """engine.run's own path against the Python loop (a hook before every step). The helm has
    no compiled step yet, so both are the Python loop today; the test above calls the kernel
    in the engine's runs instead."""
    (a, dt_s), (b, _) = _holding_vessel(), _holding_vessel()
    ts = engine.run(a.steppers, 12.0, dt_s)
    python = engine.run(b.steppers, 12.0, dt_s, before_step=lambda n, t: None)
    assert ts.complete and python.complete and ts.names == python.names
    assert ts.values.tobytes() == python.values.tobytes()
    assert a.control.mode_timeline == b.control.mode_timeline == [
        (0.0, 'recovery'), (pytest.approx(2.025), 'hybrid'), (pytest.approx(8.025), 'recovery')]


def test_a_full_event_buffer_stops_the_step_before_it_changes_anything():
    control = ControlStepper(ControlParams(follow_helm=True))
    _, (state, constants, events) = control.compiled_step()
    x, y = np.zeros(3), np.zeros(5)
    for n in range(control_kernel.EVENT_CAPACITY):
        x[:] = [0.3, NAN, 0.3 if n % 2 == 0 else NAN]
        control_kernel.whole_step(n * 0.1, 0.1, x, y, (state, constants, events))
    assert state[control_kernel.EVENT_COUNT] == control_kernel.EVENT_CAPACITY
    before = state.copy()
    with pytest.raises(RuntimeError, match=r'^control: mode change events not drained'):
        control_kernel.whole_step(50.1, 0.1, x, y, (state, constants, events))
    assert state.tobytes() == before.tobytes()
    assert len(control.mode_timeline) == 1 + control_kernel.EVENT_CAPACITY
    assert state[control_kernel.EVENT_COUNT] == 0.0


def test_the_helm_path_is_the_same_kernel():
    """Following a helm, step() takes the helm's commands in the kernel: the helm's rudder
    clipped to +-90 deg, its speed hold in hybrid mode and back (core/control.py)."""
    control = ControlStepper(ControlParams(rudder_angle_rad=0.05, follow_helm=True))

    def step(n, rudder, speed):
        return control.step(n * 0.1, 0.1, {HULL.surge_speed_m_s: 0.4,
                                           HELM.rudder_angle_rad: rudder,
                                           HELM.speed_setpoint_m_s: speed})
    assert step(0, 3.0, NAN)[CONTROL.rudder_angle_rad] == 0.5 * math.pi
    out = step(1, NAN, -0.0)
    assert out[CONTROL.mode] == 2.0 and out[CONTROL.rudder_angle_rad] == 0.05
    assert math.copysign(1.0, out[CONTROL.speed_setpoint_m_s]) == -1.0    # max(-0.0, 0.0)
    assert step(2, NAN, NAN)[CONTROL.mode] == 0.0
    assert control.mode_timeline == [(0.0, 'propulsion'), (0.2, 'hybrid'),
                                     (pytest.approx(0.3), 'propulsion')]
