"""The controller's compiled step (core/control_kernel.py) and the state its commands write."""
from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from wavefoil_twin.core import control_kernel
from wavefoil_twin.core.control import ControlParams, ControlStepper
from wavefoil_twin.core.signals import CONTROL, HELM, HULL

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


def test_compiled_step_is_none_while_following_a_helm():
    """A helm's speed hold starting or ending is recorded in mode_timeline by Python; the
    other configurations give args of one numba type."""
    assert ControlStepper(ControlParams(follow_helm=True)).compiled_step() is None
    one = ControlStepper(ControlParams()).compiled_step()[1]
    other = ControlStepper(ControlParams(**HYBRID, transition_s=1, rudder_angle_rad=0))
    assert numba.typeof(other.compiled_step()[1]) == numba.typeof(one)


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
