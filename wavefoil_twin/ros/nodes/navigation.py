"""Navigation node: odom (nav_msgs/Odometry), imu/data (sensor_msgs/Imu) and gps/fix
(sensor_msgs/NavSatFix) from the hull's lockstep topics, plus live /tf where tf2_msgs exists.

It is no stepper (the engine does not run it): it reads the hull's samples of step n (stamped
t(n)) and, at the steps its rates pick (core/navigation.py periods), publishes each sensor's
sample stamped t(n), computed by core/navigation.py. Its messages are a pure function of the
step's hull outputs and the step index (the noise is seeded by it), so they are the same
whatever the timing or the layout. The sim clock counts it in its barrier through these topics
(sim_clock.primary_topics, `watch_periods`): a topic sampled every k-th step says at step m
that the node has done steps m .. m + k - 1.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

from rclpy.node import Node
from rclpy.task import Future

from wavefoil_twin.core import navigation as nav
from wavefoil_twin.files import write_json
from wavefoil_twin.ros import cdr, qos
from wavefoil_twin.ros.codec import NavigationCodec, TopicCodec
from wavefoil_twin.ros.nodes import params
from wavefoil_twin.ros.nodes.fast_paths import raw_publisher, sim_time_setter
from wavefoil_twin.ros.nodes.lockstep import message_class
from wavefoil_twin.ros.nodes.lockstep_core import dt_ns_of
from wavefoil_twin.ros.nodes.runner import run_node
from wavefoil_twin.ros.tf import TfBuilder, live_tf
from wavefoil_twin.ros.topics import (
    NAV_TOPICS,
    NAVIGATION_NODE,
    ODOM_TOPIC,
    TF_MESSAGE,
    TF_TOPIC,
    NavTopic,
    build_topics,
)


@dataclass(frozen=True)
class NavigationPlan:
    """The navigation of one run: its parameters and each sensor's period in steps."""

    params: nav.NavigationParams
    periods: dict[str, int]
    dt_ns: int

    def topics(self) -> list[tuple[NavTopic, int]]:
        """(topic, period) of each navigation topic."""
        return [(t, self.periods[t.sensor]) for t in NAV_TOPICS]


def navigation_plan(steppers: Sequence, model: str, config_file: str,
                    overrides: Sequence[str], dt_s: float) -> NavigationPlan | None:
    """The run's navigation, or None: a model whose steppers do not output the hull signals
    the sensors read (the toy model), one that does not say which config it builds from, or
    ``navigation.enabled: false``. TwinConfigError for a rate the step rate 1/dt_s does not
    allow."""
    from wavefoil_twin.ros.nodes.physics_params import model_config
    produced = {sig for s in steppers for sig in s.output_signals}
    if not config_file or not set(nav.INPUT_SIGNALS) <= produced:
        return None
    try:
        cfg = model_config(model, config_file, list(overrides))
    except ValueError as exc:
        if 'does not say which config' in str(exc):
            return None
        raise
    p = nav.navigation_params(cfg)
    if p is None:
        return None
    return NavigationPlan(p, nav.periods(p, dt_s), dt_ns_of(dt_s))


def common_plan(steppers: Sequence, common: Mapping) -> NavigationPlan | None:
    """navigation_plan from the launcher's common node parameters (ros/graph layouts): the
    layouts start the navigation node when this is not None."""
    return navigation_plan(steppers, common.get('model') or params.DEFAULT_MODEL,
                           common.get('config_file') or '', common.get('overrides') or [],
                           common['dt_s'])


def node_plan(node, steppers: Sequence) -> NavigationPlan | None:
    """navigation_plan from a graph node's common parameters."""
    g = node.get_parameter
    return navigation_plan(steppers, g('model').value, g('config_file').value,
                           params.overrides_of(node), g('dt_s').value)


def watch_periods(plan: NavigationPlan | None) -> dict[str, tuple[str, str, int]]:
    """{barrier entry: (topic, type, period)} the sim clock and the recorder count."""
    if plan is None:
        return {}
    return {f'{NAVIGATION_NODE}:{t.name}': (t.name, t.type_name, k) for t, k in plan.topics()}


class NavigationNode(Node):
    """Publishes the navigation topics from the hull's topics; fails loudly on bad input."""

    def __init__(self, *, steppers: Sequence | None = None, **kwargs):
        kwargs['parameter_overrides'] = params.sim_time_parameters(
            kwargs.get('parameter_overrides'))
        super().__init__(kwargs.pop('node_name', NAVIGATION_NODE), **kwargs)
        params.hold_sim_time(self)
        self.add_on_set_parameters_callback(params.check_common)
        params.declare_common(self)
        all_steppers = list(steppers) if steppers is not None else params.build_from_params(self)
        self.plan = plan = node_plan(self, all_steppers)
        self.failed: str | None = None
        self.finished = Future()
        self.published = {t.name: 0 for t in NAV_TOPICS}
        self._tf = None
        if plan is None:       # as the launchers decide: this run has no navigation
            self.get_logger().info('no navigation in this run (navigation.enabled is false or '
                                   'the model has no hull): nothing to publish')
            self.finished.set_result(True)
            return
        for sensor, period in plan.periods.items():
            # read by outside nodes (wavefoil_twin.autopilot) to know which steps carry a sample
            self.declare_parameter(f'{sensor}_period_steps', int(period), params.start_up(
                f'macro steps between two {sensor} samples (navigation.{sensor}_rate_hz at dt)'))
        self._set_time = sim_time_setter(self)
        model = nav.SensorModel(plan.params)
        self._out = [(k, t.name, NavigationCodec(t, model), raw_publisher(self.create_publisher(
            message_class(t.type_name), t.name, qos.BY_NAME[t.qos]))) for t, k in plan.topics()]
        self._inputs = self._subscribe(all_steppers)
        self._pending: dict[int, dict[str, float]] = {}
        if live_tf():
            self._tf = TfBuilder(all_steppers, plan.dt_ns, plan.periods['odom'])
            self._publish_tf = raw_publisher(self.create_publisher(
                message_class(TF_MESSAGE), TF_TOPIC, qos.LOCKSTEP))
            for spec in build_topics(all_steppers):
                if spec.name in self._tf.topics and spec.name not in self._inputs:
                    self.create_subscription(message_class(spec.type_name), spec.name,
                                             self._tf_input(spec.name), qos.BY_NAME[spec.qos],
                                             raw=True)

    def _subscribe(self, steppers: Sequence) -> dict[str, int]:
        """Subscribe to the hull topics the sensors read: {topic: signals it brings}."""
        needed = set(nav.INPUT_SIGNALS)
        inputs = {}
        for spec in build_topics(steppers):
            wanted = needed & set(spec.signals)
            if not wanted:
                continue
            inputs[spec.name] = len(wanted)
            self.create_subscription(message_class(spec.type_name), spec.name,
                                     self._input(spec, TopicCodec(spec), wanted),
                                     qos.BY_NAME[spec.qos], raw=True)
        self._n_inputs = len(nav.INPUT_SIGNALS)
        return inputs

    def _due(self, k: int) -> bool:
        return any(k % period == 0 for period, *_ in self._out)

    def _input(self, spec, codec: TopicCodec, wanted: set[str]):
        dt_ns = self.plan.dt_ns
        tf_topic = self._tf is not None and spec.name in self._tf.topics

        def callback(data: bytes) -> None:
            if self.failed is not None:
                return
            if tf_topic:
                self._feed_tf(spec.name, data)
            k = cdr.stamp_ns(data) // dt_ns
            if not self._due(k):
                return
            try:
                _, values = codec.decode(data)
            except ValueError as exc:
                self._fail(f'{spec.name}: {exc}')
                return
            held = self._pending.setdefault(k, {})
            held.update((s, values[s]) for s in wanted)
            if len(held) == self._n_inputs:
                del self._pending[k]
                self._publish(k, held)
        return callback

    def _tf_input(self, topic: str):
        def callback(data: bytes) -> None:
            if self.failed is None:
                self._feed_tf(topic, data)
        return callback

    def _feed_tf(self, topic: str, data) -> None:
        for _, message in self._tf.feed(topic, data):
            self._publish_tf(message)

    def _publish(self, k: int, signals: Mapping[str, float]) -> None:
        stamp = k * self.plan.dt_ns
        if self._set_time is not None:
            self._set_time(stamp)
        for period, name, codec, publish in self._out:
            if k % period == 0:
                try:
                    data = codec.encode(stamp, k, signals)
                except (ArithmeticError, ValueError) as exc:
                    self._fail(f'{name} at step {k}: {exc}')
                    return
                publish(data)
                self.published[name] += 1
                if self._tf is not None and name == ODOM_TOPIC:
                    self._feed_tf(name, data)

    def _fail(self, why: str) -> None:
        self.failed = f'node {self.get_name()} failed: {why}'
        self.get_logger().error(self.failed)
        if not self.finished.done():
            self.finished.set_result(False)

    def status(self) -> dict:
        return {'node': self.get_name(), 'published': dict(self.published),
                'periods': dict(self.plan.periods) if self.plan else {},
                'live_tf': self._tf is not None,
                'error': self.failed, 'late_inputs': {}}

    def write_status(self) -> None:
        path = self.get_parameter('status_file').value
        if path:
            write_json(path, self.status())


def main(args=None) -> int:
    return run_node(NavigationNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
