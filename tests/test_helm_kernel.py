"""The helm's compiled step (core/helm_kernel.py): the kernel called through compiled_step's
args is the stepper's step, commands write the state, the station log keeps every row, and
every helm gives args of one numba type."""
import math

import numba
import numpy as np
import pytest

from wavefoil_twin.core import helm_kernel
from wavefoil_twin.core.helm import HelmParams, HelmStepper, PlanLeg
from wavefoil_twin.core.signals import HULL
from wavefoil_twin.errors import TwinConfigError

DT = 0.1


def params(**kw):
    return HelmParams(**{'max_rudder_rad': math.radians(35.0),
                         'max_rudder_rate_rad_s': math.radians(10.0), **kw})


PLAN = (PlanLeg(kind='timed', max_steps=5, heading_rad=0.5),
        PlanLeg(kind='route', waypoints_m=((5.0, 1.0), (6.0, 8.0)), max_steps=60),
        PlanLeg(kind='station_keep', waypoints_m=((0.0, 8.0),), max_steps=80, station_steps=30,
                station_method='auto', waves_from_yaw_rad=0.0),
        PlanLeg(kind='goto', waypoints_m=((1.0, 1.0),), max_steps=40))


def hull_inputs(n):
    """A made-up track through the plan's points, a current setting west."""
    east, north, yaw = 0.1 * n * math.cos(0.02 * n), 0.08 * n, 0.3 + 0.01 * n
    u, v = 0.5, 0.02
    return [east, north, yaw, 0.01, u * math.cos(yaw) - 0.2, u * math.sin(yaw), u, v]


def commands(helm, n):
    given = {40: {'heading_rad': 4.0}, 45: {'rudder_angle_rad': 0.1},
             50: {'goal_m': (3.0, 3.0), 'station_method': 'hold'}}
    if n in given:
        helm.command(**given[n])


def test_the_kernel_through_compiled_step_is_the_step():
    by_step = HelmStepper(params(command_timeout_s=1.0), PLAN, dt_s=DT)
    compiled = HelmStepper(params(command_timeout_s=1.0), PLAN, dt_s=DT)
    names = by_step.input_signals
    outputs = np.empty(len(compiled.output_signals))
    for n in range(200):
        commands(by_step, n)
        commands(compiled, n)
        values = hull_inputs(n)
        expected = by_step.step(n * DT, DT, dict(zip(names, values)))
        kind, args = compiled.compiled_step()
        assert kind == 'helm'
        helm_kernel.whole_step(n * DT, DT, np.array(values), outputs, args)
        assert np.array_equal(outputs, list(expected.values()), equal_nan=True), n
    assert compiled.leg_log == by_step.leg_log and len(by_step.leg_log) == len(PLAN)
    assert compiled.station_log == by_step.station_log != []
    assert compiled.fallbacks == by_step.fallbacks == 1


def test_a_command_writes_the_state_and_applies_at_the_next_step():
    helm = HelmStepper(params(), dt_s=DT)
    helm.command(goal_m=(100.0, 0.0))
    assert helm.outside.goal_m is None                     # from the next step
    helm.step(0.0, DT, {HULL.east_m: 2.0, HULL.north_m: 3.0, HULL.yaw_rad: 0.0,
                        HULL.yaw_rate_rad_s: 0.0, HULL.velocity_east_m_s: 0.5,
                        HULL.velocity_north_m_s: 0.0, HULL.surge_speed_m_s: 0.5,
                        HULL.sway_speed_m_s: 0.0})
    assert helm.outside.goal_m == (100.0, 0.0) and helm.outside.goal_from_m == (2.0, 3.0)
    with pytest.raises(TwinConfigError, match='station keeping command must be one of'):
        helm.command(station_method='drift')


def test_the_station_log_keeps_every_row_of_many_outside_stations():
    """Every outside station command after a fallback is a new stretch, logged once."""
    helm = HelmStepper(params(command_timeout_s=0.2), dt_s=DT)
    here = dict(zip(helm.input_signals, [0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.5, 0.0]))
    for _ in range(40):
        helm.command(station_method='circle')
        for _step in range(4):                             # 0.2 s: falls back
            helm.step(0.0, DT, here)
    assert helm.fallbacks == 40
    assert helm.station_log == [(-1, 1 + 4 * n, 'circle') for n in range(40)]


def test_every_helm_gives_args_of_one_numba_type():
    helms = [HelmStepper(params(), dt_s=DT),
             HelmStepper(params(command_timeout_s=2.0, drift_correction=False), PLAN, dt_s=0.015)]
    types = {numba.typeof(h.compiled_step()[1]) for h in helms}
    assert len(types) == 1
