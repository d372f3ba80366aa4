"""Outside autopilots in their own processes drive the graph in lockstep (--wait-for).

The example autopilot (scripts/example_autopilot.py, on wavefoil_twin.autopilot) switches the
controller from propulsion to recovery the step after the speed passes a threshold, the same
step in two runs, whose decoded bags are equal. A plain rclpy node that knows only the
documented topics (no project imports) switches modes and steers with the rudder. With a helm,
an autopilot on the base class sends it to a goal.
"""
import math
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
from geometry_msgs.msg import PointStamped
from rclpy.serialization import deserialize_message
from std_msgs.msg import Float64, Header, String

from wavefoil_twin.bags.series import iter_raw
from wavefoil_twin.ros.graph.domain import domain_lock, graph_env
from wavefoil_twin.ros.graph.launcher import run_graph

ROOT = Path(__file__).resolve().parents[1]
THRESHOLD = 0.05
START, TARGET = 'propulsion', 'recovery'


def graph_with_outside_node(tmp_path, argv, overrides, duration_s, log_name, wait_for,
                            stop_signal=signal.SIGINT, bag='bag'):
    """Run the lockstep FLEUR graph (single process, a domain of its own) waiting each step
    for the outside rclpy process ``argv``, which is always ended (bounded); returns the
    summary and the outside process's exit status."""
    result = {}
    with domain_lock() as domain:
        env = graph_env(domain)
        env['PYTHONPATH'] = str(ROOT)
        with open(tmp_path / log_name, 'wb') as log:
            outside = subprocess.Popen([sys.executable, *argv], stdin=subprocess.DEVNULL,
                                       stdout=log, stderr=subprocess.STDOUT, env=env,
                                       start_new_session=True)
        try:
            thread = threading.Thread(target=lambda: result.update(run_graph(
                'config/fleur.yaml', overrides, layout='single', duration_s=duration_s,
                dt_s=0.01, bag_dir=tmp_path / bag, domain_id=domain, wait_for=wait_for,
                max_wall_s=90, step_timeout_s=20.0)))
            thread.start()
            thread.join(120)
        finally:
            os.killpg(outside.pid, stop_signal)
            try:
                code = outside.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(outside.pid, signal.SIGKILL)
                code = outside.wait(5)
    assert not thread.is_alive()
    assert result['error'] is None, (result['error'], (tmp_path / log_name).read_text())
    return result, code


def commands(bag, topic, kind):
    return [(stamp, deserialize_message(data, kind).data)
            for _, stamp, data in iter_raw(bag, [topic])]


def test_autopilot_switches_the_controller_to_recovery_the_same_step_twice(tmp_path):
    runs = []
    for i, stop in enumerate((signal.SIGINT, signal.SIGTERM)):
        result, code = graph_with_outside_node(
            tmp_path, [str(ROOT / 'scripts' / 'example_autopilot.py'), '--ros-args', '-p',
                       f'speed_threshold_m_s:={THRESHOLD}', '-p', f'target_mode:={TARGET}'],
            [f'control.mode={START}'], 5.0, f'autopilot{i}.log', ['example_autopilot'],
            stop_signal=stop, bag=f'bag{i}')
        log = (tmp_path / f'autopilot{i}.log').read_text()
        assert f'mode -> {TARGET}' in log, log
        assert code == 128 + stop and 'Traceback' not in log, log   # a clean stop
        bag = tmp_path / f'bag{i}'
        assert [c[1] for c in commands(bag, '/control/mode', String)] == [TARGET]
        acks = [deserialize_message(d, Header) for _, _, d in iter_raw(bag, ['/control/ack'])]
        assert len(acks) == 501 and {a.frame_id for a in acks} == {'example_autopilot'}
        ts = result['timeseries']
        mode, speed = ts['control.mode'], ts['hull.surge_speed_m_s']
        first_fast = int((speed > THRESHOLD).argmax())
        assert 0 < first_fast < 400 and mode[0] == 0.0 and mode[-1] == 1.0
        # seen at t(n), commanded before the ack of t(n): in force from step n + 1
        assert mode[first_fast] == 0.0 and mode[first_fast + 1] == 1.0
        ctrl = next(n for n in result['nodes'] if n['node'] == 'mode_controller')
        assert [list(a) for a in ctrl['accepted']] == [['mode', TARGET]]
        runs.append(ts)
    assert runs[0].values.tobytes() == runs[1].values.tobytes()


# Only the documented topics, types and QoS (msg_docs/topics.md): no wavefoil_twin import.
PLAIN = r'''
import sys, time
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from geometry_msgs.msg import PointStamped
from std_msgs.msg import Float64, Header, String

STEP = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=64,
                  reliability=ReliabilityPolicy.RELIABLE,
                  durability=DurabilityPolicy.TRANSIENT_LOCAL)
COMMAND = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.VOLATILE)
at_ns, angle = int(sys.argv[1]), float(sys.argv[2])
rclpy.init()
node = rclpy.create_node('plain_pilot')
mode = node.create_publisher(String, 'control/mode', COMMAND)
rudder = node.create_publisher(Float64, 'control/rudder_angle', COMMAND)
ack = node.create_publisher(Header, 'control/ack', STEP)
executor = SingleThreadedExecutor()
executor.add_node(node)
deadline = time.monotonic() + 60
while min(mode.get_subscription_count(), rudder.get_subscription_count()) < 1 and \
        time.monotonic() < deadline:
    executor.spin_once(timeout_sec=0.05)

def on_state(msg):
    if msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec == at_ns:
        mode.publish(String(data='recovery'))
        rudder.publish(Float64(data=angle))
    ack.publish(Header(stamp=msg.header.stamp, frame_id='plain_pilot'))

node.create_subscription(JointState, 'control/state', on_state, STEP)
try:
    while rclpy.ok() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.1)
except KeyboardInterrupt:
    pass
finally:
    node.destroy_node()
    rclpy.try_shutdown()
'''
RUDDER = ['rudder.x_m=-0.86', 'rudder.chord_m=0.09', 'rudder.span_m=0.18']
# the rudder's rate limit per 0.01 s step: 10 deg/s at FLEUR's scale (model scale as given)
RATE_STEP = math.radians(10.0) * 0.01


def test_a_plain_rclpy_node_switches_modes_and_steers(tmp_path):
    """Commands sent while handling t = 0.50 s: mode and rudder command in force from step 51;
    the hull's rudder follows from the next step at its rate limit, the vessel turns to port."""
    angle = 0.3
    result, _ = graph_with_outside_node(tmp_path, ['-c', PLAIN, str(5 * 10**8), str(angle)],
                                        RUDDER, 6.0, 'plain.log', ['plain_pilot'])
    bag = tmp_path / 'bag'
    assert [c[1] for c in commands(bag, '/control/rudder_angle', Float64)] == [angle]
    assert [c[1] for c in commands(bag, '/control/mode', String)] == ['recovery']
    ts = result['timeseries']
    command, mode = ts['control.rudder_angle_rad'], ts['control.mode']
    assert command[50] == 0.0 and np.all(command[51:] == angle)
    assert mode[50] == 0.0 and np.all(mode[51:] == 1.0)
    rudder = ts['hull.rudder_angle_rad']
    # the hull takes the controller's step-51 output in step 52 (Jacobi)
    assert rudder[51] == 0.0 and rudder[52] == RATE_STEP and rudder[-1] == angle
    assert np.all(np.abs(np.diff(rudder)) <= RATE_STEP + 1e-12)
    yaw_rate = ts['hull.yaw_rate_rad_s']
    assert np.all(yaw_rate[300:] > 0) and yaw_rate[-1] > 5e-4   # + rudder: turning to port


# An autopilot on wavefoil_twin.autopilot that sends the helm to a point once and reports when
# it is within the helm's acceptance radius of it.
GOAL_PILOT = r'''
import math
from wavefoil_twin.autopilot import Autopilot, run_autopilot
GOAL = (5.0, 1.5)

class GoalPilot(Autopilot):
    def __init__(self, **kwargs):
        super().__init__('goal_pilot', **kwargs)
        self.sent, self.arrived = False, None

    def on_state(self, state):
        if not self.sent:
            self.goto(*GOAL)
            self.sent = True
        distance = math.hypot(state.east_m - GOAL[0], state.north_m - GOAL[1])
        if self.arrived is None and distance < 1.0:
            self.arrived = state.t_s
            self.get_logger().info(f'arrived at t={state.t_s:.2f} s, {distance:.2f} m off')

raise SystemExit(run_autopilot(GoalPilot))
'''
# a rudder big enough for FLEUR to turn within the run; the helm's radii at FLEUR's scale
HELM = ['rudder.x_m=-0.86', 'rudder.chord_m=0.15', 'rudder.span_m=0.3',
        'helm.acceptance_radius_m=1.0', 'helm.station_radius_m=1.5']


def test_an_outside_autopilot_sails_to_a_goal_the_same_way_twice(tmp_path):
    """goto(5, 1.5) at t = 0 (16.7 deg to port of the initial heading): the helm steers there;
    FLEUR passes within 1 m of the goal, where on its initial heading it would pass 1.5 m off.
    In lockstep the two runs are the same to the bit."""
    series = []
    for i in range(2):
        result, _ = graph_with_outside_node(tmp_path, ['-c', GOAL_PILOT], HELM, 20.0,
                                            f'goal{i}.log', ['goal_pilot'], bag=f'bag{i}')
        log = (tmp_path / f'goal{i}.log').read_text()
        assert 'arrived at t=' in log, log
        goals = [deserialize_message(d, PointStamped) for _, _, d in
                 iter_raw(tmp_path / f'bag{i}', ['/control/goal'])]
        assert [(g.point.x, g.point.y, g.header.frame_id) for g in goals] == [(5.0, 1.5, 'odom')]
        ts = result['timeseries']
        distance = np.hypot(ts['hull.east_m'] - 5.0, ts['hull.north_m'] - 1.5)
        assert distance.min() < 1.0 and ts['hull.yaw_rad'][-1] > 0.2
        assert ts['helm.outside_command'][-1] == 1.0
        series.append(ts)
    assert series[0].names == series[1].names
    assert series[0].values.tobytes() == series[1].values.tobytes()


NAV_PILOT = '''
from wavefoil_twin.autopilot import Autopilot, run_autopilot

class NavPilot(Autopilot):
    def __init__(self, **kwargs):
        super().__init__('nav_pilot', **kwargs)
        self.odom, self.fixes = [], 0

    def on_odometry(self, msg):
        self.odom.append((msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec,
                          msg.pose.pose.position.x))

    def on_fix(self, msg):
        self.fixes += 1

    def on_step(self, t_s):
        if t_s >= 0.995:
            self.get_logger().info(f'periods {self.odometry_period_steps} '
                                   f'{self.fix_period_steps} odom {len(self.odom)} '
                                   f'fixes {self.fixes} last {self.odom[-1]!r}')
            self.finish()

raise SystemExit(run_autopilot(NavPilot))
'''


def test_an_autopilot_learns_the_navigation_rates_and_gets_every_sample(tmp_path):
    """odom at 10 Hz and gps/fix at 1 Hz (the defaults at dt 0.01 s): the autopilot asks the
    navigation node for the periods (10 and 100 steps) while joining, so in lockstep each of
    its steps waits exactly for the samples that come: 11 odometry samples and 2 fixes in 1 s,
    the last one the hull's own east position at t = 1 s."""
    result, code = graph_with_outside_node(tmp_path, ['-c', NAV_PILOT], [], 1.0, 'nav.log',
                                           ['nav_pilot'])
    log = (tmp_path / 'nav.log').read_text()
    line = next(x for x in log.splitlines() if 'periods' in x)
    assert 'periods 10 100 odom 11 fixes 2' in line, log
    east = result['timeseries']['hull.east_m'][-1]
    assert f'last (1000000000, {float(east)!r})' in line, (line, east)
    assert code == 0
