"""A Python autopilot for the twin: subclass Autopilot, override the callbacks you need.

    from wavefoil_twin.autopilot import Autopilot, run_autopilot

    class Pilot(Autopilot):
        def on_state(self, state):
            if state.surge_speed_m_s > 0.1 and state.mode == 'propulsion':
                self.set_mode('recovery')

    run_autopilot(Pilot, domain_id=17)           # the domain the graph printed as it started

The base class owns what msg_docs/topics.md ("Connecting an outside node") asks of an outside
node: the topics and their QoS, sim time, waiting for its command publishers to match before
the first step (a volatile command published earlier would be lost), calling the callbacks once
per step in a fixed order (on_odometry, on_fix, on_state, on_step) whatever order the samples
arrive in, and acknowledging each step on control/ack after them, so that with
``--wait-for NAME`` (NAME = the node's name) every command a callback publishes applies from the
next step and two runs give the same bag. Subscriptions are made for the overridden callbacks
only. Commands never block.
"""
from __future__ import annotations

import math
import os
import signal
import time
from collections import deque
from dataclasses import dataclass
from typing import Callable

import rclpy
from geometry_msgs.msg import PointStamped, PoseStamped, TwistStamped, Vector3Stamped
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter_client import AsyncParameterClient
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import JointState, NavSatFix
from std_msgs.msg import Float64, Header, String

from wavefoil_twin.core.control import MODES, mode_name
from wavefoil_twin.core.helm import STATION_METHODS
from wavefoil_twin.errors import EXIT_OK, TwinConfigError
from wavefoil_twin.ros import qos
from wavefoil_twin.ros.graph.domain import LOCAL_DISCOVERY, check_domain_id, check_namespace
from wavefoil_twin.ros.nodes.params import hold_sim_time, sim_time_parameters
from wavefoil_twin.ros.nodes.runner import CaughtSignals
from wavefoil_twin.ros.topics import (
    ACK_TOPIC,
    GOAL_FIX_TOPIC,
    GOAL_TOPIC,
    HEADING_TOPIC,
    MODE_TOPIC,
    NAVIGATION_NODE,
    ODOM_TOPIC,
    PTO_DAMPING_TOPIC,
    RUDDER_TOPIC,
    SPEED_SETPOINT_TOPIC,
)
from wavefoil_twin.ros.topics import GPS_TOPIC as FIX_TOPIC
from wavefoil_twin.ros.topics import STATION_KEEPING_TOPIC as STATION_TOPIC

# per-step state topics behind TwinState: (topic, message type)
STATE_TOPICS = (('control/state', JointState), ('hull/twist', TwistStamped),
                ('hull/attitude', Vector3Stamped), ('hull/pose', PoseStamped),
                ('hull/ground/position', PointStamped))
MARKER = 'control/state'          # published every step: the step's clock for the autopilot
SETTLE_S = 0.5                    # the graph must stay unchanged this long before step 0
# A service's request topic can match before its reply topic does, and a reply sent before
# that is lost: an unanswered request for the navigation periods is sent again after this long
PERIOD_RETRY_S = 2.0
# at the end, the longest wait for the graph to acknowledge the last commands and step ack
DELIVERY_TIMEOUT_S = 2.0


@dataclass(frozen=True)
class TwinState:
    """The twin at one step, from its per-step topics (units SI, frames as msg_docs)."""

    t_s: float
    mode: str                     # 'propulsion' | 'recovery' | 'hybrid'
    heave_lock: float             # 1 = foils locked in heave, 0 = free (ramps on a mode change)
    pto_damping_n_s_m: float      # commanded PTO damping; NaN: none
    speed_setpoint_m_s: float     # NaN: no speed hold
    rudder_command_rad: float     # commanded rudder angle, + turns to port
    surge_speed_m_s: float        # through the water, + forward
    sway_speed_m_s: float         # + to port
    yaw_rate_rad_s: float         # + counter-clockwise
    heave_m: float                # + up
    pitch_rad: float              # + bow down
    yaw_rad: float                # ENU, counter-clockwise from east
    east_m: float                 # over ground, from the start point
    north_m: float


def _stamp_ns(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def _state(t_s: float, samples: dict) -> TwinState:
    control = dict(zip(samples['control/state'].name, samples['control/state'].position))
    twist = samples['hull/twist'].twist
    return TwinState(
        t_s=t_s, mode=mode_name(control['mode']), heave_lock=control['heave_lock'],
        pto_damping_n_s_m=control.get('pto_damping_n_s_m', math.nan),
        speed_setpoint_m_s=control.get('speed_setpoint_m_s', math.nan),
        rudder_command_rad=control.get('rudder_angle_rad', 0.0),
        surge_speed_m_s=twist.linear.x, sway_speed_m_s=twist.linear.y,
        yaw_rate_rad_s=twist.angular.z, heave_m=samples['hull/pose'].pose.position.z,
        pitch_rad=samples['hull/attitude'].vector.y, yaw_rad=samples['hull/attitude'].vector.z,
        east_m=samples['hull/ground/position'].point.x,
        north_m=samples['hull/ground/position'].point.y)


class Autopilot(Node):
    """Base class of an outside autopilot; the node's name is the one to give ``--wait-for``.

    Override any of on_odometry, on_fix, on_state, on_step; call the command helpers from them.
    ``odometry_period_steps``, ``fix_period_steps``: the steps between two samples of odom and
    of gps/fix, so that a step waits for a sample only where one comes; None (the default):
    asked of the navigation node (its read-only parameters ``odom_period_steps``,
    ``gps_period_steps``) while joining.
    """

    odometry_period_steps: int | None = None
    fix_period_steps: int | None = None

    def __init__(self, node_name: str = 'autopilot', **kwargs):
        kwargs['parameter_overrides'] = sim_time_parameters(kwargs.get('parameter_overrides'))
        super().__init__(node_name, **kwargs)
        hold_sim_time(self)
        self.dt_ns: int | None = None
        self.steps_handled = 0
        self.last_step_wall = time.monotonic()
        self.finished = False
        self._pub: dict[str, object] = {}
        for topic, kind in ((MODE_TOPIC, String), (SPEED_SETPOINT_TOPIC, Float64),
                            (PTO_DAMPING_TOPIC, Float64), (RUDDER_TOPIC, Float64),
                            (HEADING_TOPIC, Float64), (GOAL_TOPIC, PointStamped),
                            (GOAL_FIX_TOPIC, NavSatFix), (STATION_TOPIC, String)):
            self._pub[topic] = self.create_publisher(kind, topic, qos.COMMAND)
        self._ack = self.create_publisher(Header, ACK_TOPIC, qos.ACK)
        self._every_step = [MARKER] + ([t for t, _ in STATE_TOPICS[1:]]
                                       if self._overrides('on_state') else [])
        self._navigation = [t for t, name in ((ODOM_TOPIC, 'on_odometry'),
                                              (FIX_TOPIC, 'on_fix')) if self._overrides(name)]
        self._samples: dict[int, dict[str, object]] = {}    # stamp -> topic -> message
        self._marks: deque[int] = deque()    # steps (MARKER stamps) still to handle, in order
        self._handled = -1                   # stamp of the last step handled
        self._last_mark: int | None = None
        self._period_request = None          # the pending request for the navigation periods
        self._period_client = None
        self._period_asked = 0.0             # time.monotonic() of the request

    # -- callbacks to override -------------------------------------------------------------
    def on_odometry(self, msg: Odometry) -> None:
        """nav_msgs/Odometry of the step (frame odom, child base_link)."""

    def on_fix(self, msg: NavSatFix) -> None:
        """sensor_msgs/NavSatFix of the step."""

    def on_state(self, state: TwinState) -> None:
        """The twin's state at the step (TwinState)."""

    def on_step(self, t_s: float) -> None:
        """Called once per step after the other callbacks, before the acknowledgement."""

    # -- commands (published at once; with --wait-for they apply from the next step) --------
    def set_mode(self, mode: str) -> None:
        """'propulsion' (foils locked in heave), 'recovery' or 'hybrid'."""
        if mode not in MODES:
            raise TwinConfigError(f'mode must be one of {MODES}, got {mode!r}')
        self._pub[MODE_TOPIC].publish(String(data=mode))

    def set_speed_setpoint(self, speed_m_s: float) -> None:
        """Hybrid mode: hold this speed [m/s] (0 = station keeping by damping)."""
        self._pub[SPEED_SETPOINT_TOPIC].publish(Float64(data=float(speed_m_s)))

    def set_pto_damping(self, damping_n_s_m: float) -> None:
        """Hybrid mode: the PTO damping [N s/m]."""
        self._pub[PTO_DAMPING_TOPIC].publish(Float64(data=float(damping_n_s_m)))

    def set_rudder(self, angle_rad: float) -> None:
        """Rudder angle [rad], + turns to port; overrides the helm."""
        self._pub[RUDDER_TOPIC].publish(Float64(data=float(angle_rad)))

    def set_heading(self, yaw_rad: float) -> None:
        """Heading for the helm to hold: ENU yaw [rad], counter-clockwise from east."""
        self._pub[HEADING_TOPIC].publish(Float64(data=float(yaw_rad)))

    def goto(self, east_m: float | None = None, north_m: float | None = None, *,
             latitude_deg: float | None = None, longitude_deg: float | None = None) -> None:
        """Send the helm to a point: (east, north) in odom [m] or a latitude/longitude."""
        if latitude_deg is not None and longitude_deg is not None:
            msg = NavSatFix(latitude=float(latitude_deg), longitude=float(longitude_deg))
            msg.header.frame_id = 'wgs84'
            self._pub[GOAL_FIX_TOPIC].publish(msg)
            return
        if east_m is None or north_m is None:
            raise TwinConfigError('goto needs east_m and north_m, or latitude_deg and '
                                  'longitude_deg')
        msg = PointStamped()
        msg.header.frame_id = 'odom'
        msg.point.x, msg.point.y = float(east_m), float(north_m)
        self._pub[GOAL_TOPIC].publish(msg)

    def keep_station(self, method: str = 'auto', east_m: float | None = None,
                     north_m: float | None = None) -> None:
        """Keep station by ``method`` ('circle', 'hold', 'auto') at (east, north) [m], else at
        the goal (or where the vessel is, if it has none)."""
        if method not in STATION_METHODS:
            raise TwinConfigError(f'station method must be one of {STATION_METHODS}, got '
                                  f'{method!r}')
        if east_m is not None and north_m is not None:
            self.goto(east_m, north_m)
        self._pub[STATION_TOPIC].publish(String(data=method))

    def finish(self) -> None:
        """Stop run_autopilot after this step (acknowledged first)."""
        self.finished = True

    def wait_delivered(self, timeout_s: float = DELIVERY_TIMEOUT_S) -> bool:
        """Wait, at most ``timeout_s`` [s], until the graph's subscribers have acknowledged
        every command and step ack this autopilot published (reliable QoS). A node destroyed
        right after its last ack can lose it, and the clock would then wait for that step
        until its step timeout. True if all were acknowledged in time."""
        deadline = time.monotonic() + timeout_s
        for pub in [*self._pub.values(), self._ack]:
            left = max(deadline - time.monotonic(), 0.0)
            if not pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))):
                return False
        return True

    # -- the lockstep side -------------------------------------------------------------------
    def _overrides(self, name: str) -> bool:
        return getattr(type(self), name) is not getattr(Autopilot, name)

    def wanted_topics(self) -> list[str]:
        """The topics this autopilot reads (relative names)."""
        return self._every_step + self._navigation

    def _learn_periods(self) -> str | None:
        """Ask the navigation node for the sample periods this autopilot needs (again when no
        reply came within PERIOD_RETRY_S); None when they are known, else what it still waits
        for."""
        wanted = {ODOM_TOPIC: ('odometry_period_steps', 'odom_period_steps'),
                  FIX_TOPIC: ('fix_period_steps', 'gps_period_steps')}
        missing = [wanted[t] for t in self._navigation if getattr(self, wanted[t][0]) is None]
        if not missing:
            return None
        if self._period_request is None:
            client = self._period_client or AsyncParameterClient(self, NAVIGATION_NODE)
            self._period_client = client
            if not client.services_are_ready():
                return f'the {NAVIGATION_NODE} node\'s parameter service'
            self._period_request = client.get_parameters([p for _, p in missing])
            self._period_asked = time.monotonic()
            return f'the {NAVIGATION_NODE} node\'s sample periods'
        if not self._period_request.done():
            if time.monotonic() - self._period_asked > PERIOD_RETRY_S:
                self._period_request = None              # ask again (PERIOD_RETRY_S)
            return f'the {NAVIGATION_NODE} node\'s sample periods'
        values = self._period_request.result().values
        for (attr, name), value in zip(missing, values):
            if value.integer_value < 1:
                raise TwinConfigError(f'{NAVIGATION_NODE} parameter {name} is '
                                      f'{value.integer_value!r}: not a period in steps')
            setattr(self, attr, value.integer_value)
        return None

    def ready_to_join(self) -> str | None:
        """None once every topic it reads has a publisher, every command publisher has
        matched the subscribers discovered for it and the navigation sample periods it needs are
        known; else what it still waits for."""
        waiting = self._learn_periods()
        if waiting is not None:
            return waiting
        for topic in self.wanted_topics():
            if self.count_publishers(self.resolve_topic_name(topic)) == 0:
                return f'a publisher of {self.resolve_topic_name(topic)}'
        for topic, pub in [*self._pub.items(), (ACK_TOPIC, self._ack)]:
            wanted = self.count_subscribers(self.resolve_topic_name(topic))
            if topic in (MODE_TOPIC, ACK_TOPIC):
                wanted = max(wanted, 1)
            if pub.get_subscription_count() < wanted:
                return f'its {self.resolve_topic_name(topic)} publisher to match'
        return None

    def start(self) -> None:
        """Subscribe to the topics the overridden callbacks read (after joining)."""
        kinds = dict(STATE_TOPICS) | {ODOM_TOPIC: Odometry, FIX_TOPIC: NavSatFix}
        for topic in self.wanted_topics():
            self.create_subscription(kinds[topic], topic, self._sample_callback(topic),
                                     qos.LOCKSTEP)

    def _sample_callback(self, topic: str) -> Callable:
        def callback(msg) -> None:
            stamp = _stamp_ns(msg)
            if stamp <= self._handled:
                return                       # a transient-local repeat of a step handled
            if topic == MARKER:
                if self._last_mark is not None and self.dt_ns is None:
                    self.dt_ns = stamp - self._last_mark     # two steps in a row give dt
                self._last_mark = stamp
                self._marks.append(stamp)    # one publisher, reliable: in step order
            self._samples.setdefault(stamp, {})[topic] = msg
            self._handle_ready()
        return callback

    def _needed(self, stamp: int) -> list[str]:
        periods = {ODOM_TOPIC: self.odometry_period_steps, FIX_TOPIC: self.fix_period_steps}
        return self._every_step + [t for t in self._navigation if periods[t] == 1 or stamp == 0
                                   or (self.dt_ns is not None
                                       and (stamp // self.dt_ns) % periods[t] == 0)]

    def _handle_ready(self) -> None:
        while self._marks and not self.finished:
            stamp = self._marks[0]
            samples = self._samples[stamp]
            if any(t not in samples for t in self._needed(stamp)):
                return
            self._marks.popleft()
            del self._samples[stamp]
            self._handled = stamp
            self._handle(stamp, samples)

    def _handle(self, stamp: int, samples: dict) -> None:
        t_s = stamp * 1e-9
        if ODOM_TOPIC in samples:
            self.on_odometry(samples[ODOM_TOPIC])
        if FIX_TOPIC in samples:
            self.on_fix(samples[FIX_TOPIC])
        if self._overrides('on_state'):
            self.on_state(_state(t_s, samples))
        self.on_step(t_s)
        ack = Header(frame_id=self.get_name())
        ack.stamp = samples[MARKER].header.stamp
        self._ack.publish(ack)                      # after the step's commands
        self.steps_handled += 1
        self.last_step_wall = time.monotonic()


def run_autopilot(cls: type[Autopilot], *, domain_id: int | None = None, namespace: str = '',
                  args: list[str] | None = None, join_timeout_s: float = 60.0,
                  idle_timeout_s: float = 10.0, max_wall_s: float | None = None,
                  **node_kwargs) -> int:
    """Run ``cls`` against a graph in this process until the graph stops stepping (no step for
    ``idle_timeout_s`` once it has begun), the autopilot calls finish(), ``max_wall_s``, or
    SIGINT/SIGTERM; returns an exit status (0, or 130/143 for a signal).

    domain_id: the graph's domain (default: ROS_DOMAIN_ID); namespace: its --namespace.
    Discovery is kept on this machine unless ROS_AUTOMATIC_DISCOVERY_RANGE says otherwise.
    Joining (publishers of the topics it reads discovered, command publishers matched) is
    bounded by ``join_timeout_s``: TimeoutError naming what was missing.
    """
    for key, value in LOCAL_DISCOVERY.items():
        os.environ.setdefault(key, value)
    init = {} if domain_id is None else {'domain_id': check_domain_id(domain_id)}
    ns = check_namespace(namespace)
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO, **init)
    node = executor = None
    try:
        with CaughtSignals() as signals:
            node = cls(**({'namespace': ns} if ns else {}), **node_kwargs)
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            _join(node, executor, signals, join_timeout_s)
            node.start()
            deadline = None if max_wall_s is None else time.monotonic() + max_wall_s
            while signals.received is None and rclpy.ok() and not node.finished:
                executor.spin_once(timeout_sec=0.1)
                idle = time.monotonic() - node.last_step_wall
                if (node.steps_handled and idle > idle_timeout_s) or (
                        deadline is not None and time.monotonic() > deadline):
                    break
            if signals.received:
                return 128 + signal.Signals[signals.received].value
    except (KeyboardInterrupt, ExternalShutdownException):
        return 130
    finally:
        if node is not None and rclpy.ok():
            node.wait_delivered()
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return EXIT_OK


def _join(node: Autopilot, executor, signals, timeout_s: float) -> None:
    """Spin until node.ready_to_join() has held for SETTLE_S (bounded)."""
    deadline = time.monotonic() + timeout_s
    ready_since = None
    while signals.received is None:
        executor.spin_once(timeout_sec=0.05)
        waiting = node.ready_to_join()
        now = time.monotonic()
        ready_since = (ready_since or now) if waiting is None else None
        if ready_since is not None and now - ready_since >= SETTLE_S:
            return
        if now > deadline:
            raise TimeoutError(f'{node.get_name()}: did not join the graph within {timeout_s} s '
                               f'(waiting for {waiting or "the graph to settle"}; is the graph '
                               'running on this ROS domain and namespace?)')
