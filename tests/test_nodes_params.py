"""Nodes in-process with a private Context: parameter descriptors/validation and commands."""
import subprocess
import sys
import time

import pytest
import rclpy
from geometry_msgs.msg import TwistStamped
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.exceptions import InvalidParameterValueException
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64, String

from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.ros import qos
from wavefoil_twin.ros.graph.domain import domain_lock, graph_env
from wavefoil_twin.ros.nodes.foil import FoilNode
from wavefoil_twin.ros.nodes.mode_controller import ModeControllerNode
from wavefoil_twin.ros.nodes.params import load_model

CONFIG = 'config/fleur.yaml'


def config_params(**extra):
    return [Parameter('config_file', value=CONFIG)] + [
        Parameter(k, value=v) for k, v in extra.items()]


def test_foil_spring_defaults_to_config_and_is_validated(ctx, steppers):
    node = FoilNode('aft', context=ctx, steppers=steppers, parameter_overrides=config_params())
    try:
        assert node.stepper.name == 'foil.aft'
        assert node.get_parameter('spring_constant_nm_per_rad').value == 10.0
        desc = node.describe_parameter('spring_constant_nm_per_rad')
        assert 'N m/rad' in desc.description
        assert desc.floating_point_range[0].to_value == 1.0e4
        assert desc.read_only
        assert node.physics_overrides() == []
    finally:
        node.destroy_node()


def test_a_start_up_spring_builds_the_stepper_with_it(ctx):
    node = FoilNode('aft', context=ctx, parameter_overrides=config_params(
        spring_constant_nm_per_rad=20.0))
    try:
        assert node.physics_overrides() == ['foils.aft.spring_constant_nm_per_rad=20.0']
        assert node.stepper.p.spring_constant_nm_per_rad == 20.0
    finally:
        node.destroy_node()


def call(executor, client, request, timeout_s=20.0):
    """A service call from the probe node, spun to its answer (bounded)."""
    deadline = time.monotonic() + timeout_s
    while not client.service_is_ready() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    future = client.call_async(request)
    while not future.done() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    assert future.done(), f'no answer from {client.srv_name} within {timeout_s} s'
    return future.result()


@pytest.mark.parametrize('name, value', [
    ('spring_constant_nm_per_rad', 20.0), ('dt_s', 0.005), ('config_file', 'other.yaml'),
    ('mode', 'realtime'), ('use_sim_time', False)])
def test_start_up_parameters_refuse_a_change_at_run_time(ctx, steppers, name, value):
    """Set from another node through the parameter service, as `ros2 param set` does: the
    change is refused (read-only) and the node keeps its value, and use_sim_time is true."""
    node = FoilNode('fwd', context=ctx, steppers=steppers, parameter_overrides=config_params())
    probe = rclpy.create_node('param_probe', context=ctx)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    executor.add_node(probe)
    try:
        before = node.get_parameter(name).value
        setter = probe.create_client(SetParameters, '/foil_fwd/set_parameters')
        result = call(executor, setter, SetParameters.Request(
            parameters=[Parameter(name, value=value).to_parameter_msg()])).results[0]
        assert not result.successful
        assert 'read-only' in result.reason or 'read only' in result.reason, result.reason
        assert node.get_parameter(name).value == before
        getter = probe.create_client(GetParameters, '/foil_fwd/get_parameters')
        got = call(executor, getter, GetParameters.Request(names=['use_sim_time']))
        assert got.values[0].bool_value is True
    finally:
        executor.shutdown(timeout_sec=1.0)
        probe.destroy_node()
        node.destroy_node()


def test_out_of_range_start_parameter_refuses_to_start(ctx, steppers):
    with pytest.raises(InvalidParameterValueException):
        FoilNode('fwd', context=ctx, steppers=steppers, parameter_overrides=config_params(
            spring_constant_nm_per_rad=-5.0))


def test_mode_controller_rejects_invalid_commands_and_keeps_the_previous(ctx):
    steppers = load_model(CONFIG, [])
    node = ModeControllerNode(context=ctx, steppers=steppers, parameter_overrides=config_params())
    pub_node = rclpy.create_node('autopilot_probe', context=ctx)
    mode_pub = pub_node.create_publisher(String, 'control/mode', qos.COMMAND)
    damping_pub = pub_node.create_publisher(Float64, 'control/pto_damping', qos.COMMAND)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    executor.add_node(pub_node)

    def spin_until(cond, timeout_s=10.0):
        deadline = time.monotonic() + timeout_s
        while not cond() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        return cond()
    clock_pub = pub_node.create_publisher(Clock, '/clock', qos.CLOCK)
    twist_pub = pub_node.create_publisher(TwistStamped, 'hull/twist', qos.LOCKSTEP)

    def step(n):
        """Tick t(n) and the hull's step n-1 sample: the controller computes step n."""
        twist = TwistStamped()
        twist.header.stamp.nanosec = 10_000_000 * (n - 1)
        twist.twist.linear.x = 0.3
        twist_pub.publish(twist)
        tick = Clock()
        tick.clock.nanosec = 10_000_000 * n
        clock_pub.publish(tick)
        return spin_until(lambda: node.core.n == n)
    try:
        assert spin_until(lambda: mode_pub.get_subscription_count() == 1)
        clock_pub.publish(Clock())                     # t = 0: the initial outputs
        assert spin_until(lambda: node.core.n == 0)
        mode_pub.publish(String(data='recovery'))
        assert spin_until(lambda: node.accepted)
        assert node.stepper.mode == 'propulsion'       # taken between steps: from step 1
        assert step(1) and node.stepper.mode == 'recovery'
        mode_pub.publish(String(data='warp'))
        damping_pub.publish(Float64(data=-3.0))
        assert spin_until(lambda: len(node.rejected) == 2)   # refused on arrival
        assert step(2) and node.stepper.mode == 'recovery'
        assert {r[0] for r in node.rejected} == {'mode', 'pto_damping_n_s_m'}
        assert all(r[2] for r in node.rejected)       # every rejection carries its reason
    finally:
        executor.shutdown(timeout_sec=1.0)
        pub_node.destroy_node()
        node.destroy_node()


def test_mode_controller_refuses_the_old_no_command_sentinel(ctx):
    """-1 no longer means "no command": a node given it as an override does not start, and
    -1 on the command topic is rejected like any negative damping."""
    with pytest.raises(TwinConfigError, match='control.pto_damping_n_s_m must be a finite '
                                              'number >= 0 N s/m .*got -1'):
        ModeControllerNode(context=ctx, parameter_overrides=config_params(
            overrides=['control.mode=hybrid', 'control.pto_damping_n_s_m=-1']))
    node = ModeControllerNode(context=ctx, steppers=load_model(CONFIG, []),
                              parameter_overrides=config_params())
    try:
        node._command('pto_damping_n_s_m', -1.0)
        assert [r[:2] for r in node.rejected] == [('pto_damping_n_s_m', -1.0)]
        assert node.stepper.damping_command is None
    finally:
        node.destroy_node()


def test_node_clock_follows_the_sim_ticks(ctx, steppers):
    """A lockstep node's ROS clock reads the newest tick (what use_sim_time gives a node)."""
    from rosgraph_msgs.msg import Clock

    from wavefoil_twin.ros import cdr
    node = FoilNode('fwd', context=ctx, steppers=steppers, parameter_overrides=config_params())
    probe = rclpy.create_node('clock_probe', context=ctx)
    tick = probe.create_publisher(Clock, 'clock', qos.CLOCK)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    executor.add_node(probe)
    try:
        deadline = time.monotonic() + 10.0
        while tick.get_subscription_count() < 1 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        tick.publish(cdr.clock_encoder().encode(0, ()))
        while node.core.tick < 0 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        assert node.get_clock().now().nanoseconds == 0
        tick.publish(cdr.clock_encoder().encode(10_000_000, ()))
        while node.core.tick < 1 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        assert node.core.tick == 1
        assert node.get_clock().now().nanoseconds == 10_000_000
    finally:
        executor.shutdown(timeout_sec=1.0)
        probe.destroy_node()
        node.destroy_node()


@pytest.mark.parametrize('module, args, message', [
    ('sim_clock', ['duration_s:=0.005'], 'simulation.duration_s=0.005 s is shorter than one '
     'step of simulation.dt_s=0.01 s'),
    ('sim_clock', ['duration_s:=1e12'], 'out of range'),
    ('foil', ['dt_s:=0.5'], 'dt_s out of range Min: 1e-06, Max: 0.05, value: 0.5'),
])
def test_a_node_launched_with_bad_run_settings_says_so_in_one_line(tmp_path, module, args,
                                                                   message):
    """What `ros2 launch` passes as node parameters meets the checks `simulate` applies."""
    params = [a for arg in [f'config_file:={CONFIG}', *args] for a in ('-p', arg)]
    with domain_lock() as domain:
        proc = subprocess.run(
            [sys.executable, '-m', f'wavefoil_twin.ros.nodes.{module}', '--ros-args', *params],
            env=graph_env(domain), capture_output=True, text=True, timeout=60,
            stdin=subprocess.DEVNULL)
    assert proc.returncode == 2                       # bad input (errors.EXIT_BAD_INPUT)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], proc.stderr
