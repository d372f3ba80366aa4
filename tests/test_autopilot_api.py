"""wavefoil_twin.autopilot in-process: callbacks once per step in a fixed order whatever order
the samples arrive in, the ack after them, subscriptions only for the callbacks overridden,
commands checked, and a bounded join when there is no graph."""
import math
import random
import time

import pytest
import rclpy
from geometry_msgs.msg import PointStamped, PoseStamped, TwistStamped, Vector3Stamped
from rclpy.executors import SingleThreadedExecutor
from sensor_msgs.msg import JointState
from std_msgs.msg import Header, String

from wavefoil_twin import autopilot
from wavefoil_twin.autopilot import Autopilot, run_autopilot
from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.ros import qos

DT_NS = 10_000_000


class Recorder(Autopilot):
    def __init__(self, **kwargs):
        super().__init__('recorder_pilot', **kwargs)
        self.calls = []

    def on_state(self, state):
        self.calls.append(('state', state.t_s, state.mode, state.surge_speed_m_s, state.east_m))
        if state.t_s > 0:
            self.set_mode('recovery')

    def on_step(self, t_s):
        self.calls.append(('step', t_s))


def samples(k: int) -> dict:
    """One step's state messages, stamped t(k), with values that name the step."""
    stamp = {'sec': 0, 'nanosec': k * DT_NS}
    control = JointState(name=['mode', 'heave_lock', 'rudder_angle_rad'],
                         position=[0.0, 1.0, 0.0])
    twist, attitude, pose, ground = TwistStamped(), Vector3Stamped(), PoseStamped(), \
        PointStamped()
    twist.twist.linear.x = 0.1 * k
    ground.point.x = 2.0 * k
    msgs = {'control/state': control, 'hull/twist': twist, 'hull/attitude': attitude,
            'hull/pose': pose, 'hull/ground/position': ground}
    for m in msgs.values():
        m.header.stamp.sec, m.header.stamp.nanosec = stamp['sec'], stamp['nanosec']
    return msgs


def test_callbacks_run_once_per_step_in_order_and_the_ack_follows(ctx):
    pilot = Recorder(context=ctx)
    probe = rclpy.create_node('probe', context=ctx)
    acks, modes = [], []
    probe.create_subscription(Header, 'control/ack', acks.append, qos.ACK)
    probe.create_subscription(String, 'control/mode', lambda m: modes.append(m.data),
                              qos.COMMAND)
    assert sorted(pilot.wanted_topics()) == sorted(t for t, _ in autopilot.STATE_TOPICS)
    executor = SingleThreadedExecutor(context=ctx)
    for n in (pilot, probe):
        executor.add_node(n)
    try:
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and min(
                pilot._ack.get_subscription_count(),
                pilot._pub['control/mode'].get_subscription_count()) < 1:
            executor.spin_once(timeout_sec=0.05)     # the probe's subscriptions match
        assert pilot.ready_to_join() == 'a publisher of /control/state'   # no graph here
        events = [(k, t, m) for k in range(3) for t, m in samples(k).items()]
        random.Random(3).shuffle(events)             # any arrival order, steps mixed, but
        marks = iter(sorted(e for e in events if e[1] == 'control/state'))
        events = [next(marks) if e[1] == 'control/state' else e
                  for e in events]                   # one publisher's samples in step order
        for _, topic, msg in events:
            pilot._sample_callback(topic)(msg)
        pilot._sample_callback('hull/twist')(samples(1)['hull/twist'])   # a repeat: ignored
        deadline = time.monotonic() + 20
        while (len(acks) < 3 or len(modes) < 2) and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
    finally:
        executor.shutdown(timeout_sec=1.0)
        pilot.destroy_node()
        probe.destroy_node()
    assert pilot.calls == [('state', 0.0, 'propulsion', 0.0, 0.0), ('step', 0.0),
                           ('state', 0.01, 'propulsion', 0.1, 2.0), ('step', 0.01),
                           ('state', 0.02, 'propulsion', 0.2, 4.0), ('step', 0.02)]
    assert [(a.stamp.nanosec, a.frame_id) for a in acks] == [
        (k * DT_NS, 'recorder_pilot') for k in range(3)]
    assert modes == ['recovery', 'recovery']


def test_a_step_marker_alone_when_only_on_step_is_overridden(ctx):
    class Stepper(Autopilot):
        def on_step(self, t_s):
            pass
    pilot = Stepper(context=ctx)
    try:
        assert pilot.wanted_topics() == ['control/state']
    finally:
        pilot.destroy_node()


def test_bad_commands_are_refused_with_the_value(ctx):
    pilot = Autopilot(context=ctx)
    try:
        with pytest.raises(TwinConfigError, match="mode must be one of .* got 'fast'"):
            pilot.set_mode('fast')
        with pytest.raises(TwinConfigError, match="station method must be one of .* got 'x'"):
            pilot.keep_station('x')
        with pytest.raises(TwinConfigError, match='goto needs east_m and north_m'):
            pilot.goto(east_m=3.0)
        pilot.goto(latitude_deg=50.7, longitude_deg=-0.8)     # no subscriber: never blocks
        pilot.set_heading(math.pi / 2)
    finally:
        pilot.destroy_node()


def test_run_autopilot_without_a_graph_gives_up_joining_in_bounded_time():
    from wavefoil_twin.ros.graph.domain import domain_lock
    t0 = time.monotonic()
    with domain_lock() as domain, pytest.raises(TimeoutError, match='did not join the graph'):
        run_autopilot(Recorder, domain_id=domain, join_timeout_s=1.0, args=[])
    assert time.monotonic() - t0 < 15


def test_a_step_waits_for_odometry_only_at_its_period(ctx):
    """odom every 2nd step: step 1 goes on without it, step 2 waits for its sample."""
    from nav_msgs.msg import Odometry

    class Navigator(Autopilot):
        odometry_period_steps = 2

        def __init__(self, **kwargs):
            super().__init__('navigator', **kwargs)
            self.calls = []

        def on_odometry(self, msg):
            self.calls.append(('odom', msg.header.stamp.nanosec))

        def on_step(self, t_s):
            self.calls.append(('step', round(t_s * 1e9)))
    pilot = Navigator(context=ctx)
    try:
        assert pilot.wanted_topics() == ['control/state', 'odom']
        marker, odom = pilot._sample_callback('control/state'), pilot._sample_callback('odom')

        def stamped(msg, k):
            msg.header.stamp.nanosec = k * DT_NS
            return msg
        marker(stamped(JointState(), 0))
        odom(stamped(Odometry(), 0))
        marker(stamped(JointState(), 1))
        marker(stamped(JointState(), 2))
        assert pilot.calls == [('odom', 0), ('step', 0), ('step', DT_NS)]   # 2 waits
        odom(stamped(Odometry(), 2))
        assert pilot.calls[-2:] == [('odom', 2 * DT_NS), ('step', 2 * DT_NS)]
    finally:
        pilot.destroy_node()
