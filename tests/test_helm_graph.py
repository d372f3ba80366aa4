"""The helm through the node graph: engine == graph bit for bit with the helm steering and
switching legs, and the helm node's command topics."""
import time

import numpy as np
import pytest
import rclpy
from geometry_msgs.msg import PointStamped
from helm_model import HEADING_STEPS
from helm_model import steppers as helm_steppers
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from sensor_msgs.msg import NavSatFix
from std_msgs.msg import Float64, String
from test_graph_engine import assert_no_children

from wavefoil_twin.core.signals import HELM, HULL
from wavefoil_twin.ros import qos
from wavefoil_twin.ros.graph.launcher import run_graph
from wavefoil_twin.ros.nodes.helm import HelmNode
from wavefoil_twin.ros.nodes.mode_controller import ModeControllerNode
from wavefoil_twin.ros.topics import (
    GOAL_FIX_TOPIC,
    GOAL_TOPIC,
    HEADING_TOPIC,
    RUDDER_TOPIC,
    STATION_KEEPING_TOPIC,
)
from wavefoil_twin.sim import engine

# processes-layout graphs start their nodes as the console script does (node_forker.py)
pytestmark = pytest.mark.usefixtures('forked_nodes')

CONFIG = 'config/autonaut5m.yaml'
OBLIQUE = ['hull.horizontal_plane=free', 'waves.relative_heading_deg=150',
           'current.speed_m_s=0.1', 'current.direction_to_deg=45']


def test_helm_graph_reproduces_engine(tmp_path):
    """A timed heading leg then a goto leg in an oblique sea and a current: the helm's rudder,
    the controller following it, the hull's rudder and yaw, and the leg switch at step 300
    cross the graph (one process per node) bit for bit."""
    ref = engine.run(helm_steppers(CONFIG, OBLIQUE), 7.5, 0.015)
    s = run_graph(CONFIG, overrides=OBLIQUE, layout='processes', model='helm_model:steppers',
                  duration_s=7.5, dt_s=0.015, bag_dir=tmp_path / 'bag', run_dir=tmp_path / 'run',
                  max_wall_s=150)
    assert s['error'] is None, s['error']
    ts = s['timeseries']
    assert ts.names == ref.names and HELM.leg_index in ts.names
    index = ref[HELM.leg_index]
    assert index[HEADING_STEPS - 1] == 0.0 and index[HEADING_STEPS] == 1.0
    assert np.abs(ref[HULL.rudder_angle_rad]).max() > 0.1
    assert ts.values.tobytes() == ref.values.tobytes()
    helm = next(n for n in s['nodes'] if n['node'] == 'helm')
    assert helm['leg_log'] == [[0, HEADING_STEPS, 'duration']]
    assert_no_children(s)


def _spin_until(executor, cond, timeout_s=10.0):
    deadline = time.monotonic() + timeout_s
    while not cond() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    return cond()


def test_helm_node_takes_the_command_topics_and_mode_controller_leaves_it_the_rudder(ctx):
    steppers = helm_steppers(CONFIG, ['hull.horizontal_plane=free'])
    overrides = [Parameter('config_file', value=CONFIG), Parameter('dt_s', value=0.015)]
    helm = HelmNode(context=ctx, steppers=steppers, parameter_overrides=overrides)
    control = ModeControllerNode(context=ctx, steppers=steppers, parameter_overrides=overrides)
    probe = rclpy.create_node('autopilot_probe', context=ctx)
    pubs = {t: probe.create_publisher(k, t, qos.COMMAND) for t, k in (
        (HEADING_TOPIC, Float64), (RUDDER_TOPIC, Float64), (GOAL_TOPIC, PointStamped),
        (GOAL_FIX_TOPIC, NavSatFix), (STATION_KEEPING_TOPIC, String))}
    executor = SingleThreadedExecutor(context=ctx)
    for node in (helm, control, probe):
        executor.add_node(node)
    try:
        assert _spin_until(executor, lambda: all(p.get_subscription_count() == 1
                                                 for p in pubs.values()))
        assert pubs[RUDDER_TOPIC].get_subscription_count() == 1     # the helm's, not both
        pubs[HEADING_TOPIC].publish(Float64(data=0.5))
        pubs[RUDDER_TOPIC].publish(Float64(data=0.1))
        goal = PointStamped()
        goal.header.frame_id = 'odom'
        goal.point.x, goal.point.y = 100.0, -20.0
        pubs[GOAL_TOPIC].publish(goal)
        fix = NavSatFix()
        fix.latitude, fix.longitude = 50.7, -0.8
        pubs[GOAL_FIX_TOPIC].publish(fix)
        pubs[STATION_KEEPING_TOPIC].publish(String(data='hold'))
        assert _spin_until(executor, lambda: len(helm.accepted) == 5)
        assert [a[0] for a in sorted(helm.accepted)] == [
            'goal_fix_deg', 'goal_m', 'heading_rad', 'rudder_angle_rad', 'station_method']
        goal.header.frame_id = 'base_link'
        pubs[GOAL_TOPIC].publish(goal)
        pubs[STATION_KEEPING_TOPIC].publish(String(data='anchor'))
        pubs[HEADING_TOPIC].publish(Float64(data=float('nan')))
        assert _spin_until(executor, lambda: len(helm.rejected) == 3)
        assert all(r[2] for r in helm.rejected)
        assert control.accepted == []
    finally:
        executor.shutdown(timeout_sec=1.0)
        for node in (helm, control, probe):
            node.destroy_node()
