"""The generic lockstep node: one core stepper, its topics from the one map, raw CDR in and out.

Every stepper executable (wave_source, hull_dynamics, foil, pto_generator, mode_controller) is
this node with a fixed stepper name and, where it has them, its own physics parameters.
"""
from __future__ import annotations

import importlib
from typing import Callable, Sequence

from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header

from wavefoil_twin.errors import IntegrationError
from wavefoil_twin.files import write_json
from wavefoil_twin.ros import cdr, qos
from wavefoil_twin.ros.codec import TopicCodec
from wavefoil_twin.ros.nodes import params
from wavefoil_twin.ros.nodes.fast_paths import raw_publisher, sim_time_setter
from wavefoil_twin.ros.nodes.lockstep_core import LockstepCore
from wavefoil_twin.ros.topics import ACK_TOPIC, CLOCK_TOPIC, build_topics, node_name

_CLASSES: dict[str, type] = {}


def message_class(type_name: str) -> type:
    """'pkg/msg/Name' -> the rclpy message class."""
    if type_name not in _CLASSES:
        pkg, kind, name = type_name.split('/')
        _CLASSES[type_name] = getattr(importlib.import_module(f'{pkg}.{kind}'), name)
    return _CLASSES[type_name]


def declare_wait_for(node) -> None:
    """The outside nodes whose control/ack each step waits for (--wait-for)."""
    node.declare_parameter('wait_for', Parameter.Type.STRING_ARRAY, params.start_up(
        'outside node names: each step waits for their control/ack (empty: none)'))


class LockstepNode(Node):
    """Runs one stepper on the sim clock (see lockstep_core for the rule).

    A node that takes outside commands sets ``takes_commands`` and hands each command to
    ``take_command(apply)``: with --wait-for it then holds step n + 1 until it holds every
    outside node's ack of t(n), and applies the commands received before those acks first.
    """

    takes_commands = False

    def __init__(self, stepper_name: str, node_name_: str | None = None, *,
                 steppers: Sequence | None = None, **kwargs):
        kwargs['parameter_overrides'] = params.sim_time_parameters(
            kwargs.get('parameter_overrides'))
        super().__init__(node_name_ or node_name(stepper_name), **kwargs)
        params.hold_sim_time(self)
        self.add_on_set_parameters_callback(self._check_params)
        params.declare_common(self)
        declare_wait_for(self)
        self.declare_physics()
        stepper_name = self.stepper_name_from_params(stepper_name)
        self.stepper_name = stepper_name
        self.failed: str | None = None
        self.non_finite = False          # failed because its state went non-finite
        self.finished = Future()
        all_steppers = list(steppers) if steppers is not None else params.build_from_params(
            self, self.physics_overrides())
        self.stepper = self._pick(all_steppers, stepper_name)
        specs = build_topics(all_steppers)
        mine = [s for s in specs if s.publisher == stepper_name]
        needed = set(self.stepper.input_signals) - set(self.stepper.output_signals)
        inputs = {s.name: [f for f in s.signals if f in needed] for s in specs
                  if s.publisher != stepper_name and needed & set(s.signals)}
        gates = params.string_array(self, 'wait_for') if self.takes_commands else []
        self.core = LockstepCore(self.stepper, self.get_parameter('dt_s').value, inputs,
                                 gates=gates)
        self._out = [(TopicCodec(s), raw_publisher(self.create_publisher(
            message_class(s.type_name), s.name, qos.BY_NAME[s.qos]))) for s in mine]
        for s in specs:
            if s.name in inputs:
                codec = TopicCodec(s)
                self.create_subscription(message_class(s.type_name), s.name,
                                         self._input_callback(s.name, codec),
                                         qos.BY_NAME[s.qos], raw=True)
        self.create_subscription(Clock, CLOCK_TOPIC, self._on_tick, qos.CLOCK, raw=True)
        if self.takes_commands:
            self.create_subscription(Header, ACK_TOPIC, self._on_ack, qos.ACK, raw=True)
        # The node's clock follows the ticks (use_sim_time): set by each tick where rclpy lets
        # the node drop its TimeSource's own /clock subscription, else by that TimeSource.
        self._set_time = sim_time_setter(self)
        self.get_logger().debug(f'{stepper_name}: inputs {sorted(inputs)}, '
                                f'outputs {[s.name for s in mine]}')

    # hooks for nodes with physics parameters
    def stepper_name_from_params(self, default: str) -> str:
        """The stepper this node runs (nodes with an id parameter derive it)."""
        return default

    def declare_physics(self) -> None:
        """Declare node-specific physics parameters (none here)."""

    def physics_overrides(self) -> list[str]:
        """Config overrides implied by the physics parameters (none here)."""
        return []

    def check_physics(self, param) -> str | None:
        """Reason a physics parameter value is rejected, or None."""
        return None

    def _check_params(self, parameters):
        result = params.check_common(parameters)
        if result.successful:
            for p in parameters:
                reason = self.check_physics(p)
                if reason:
                    result.successful, result.reason = False, reason
                    break
        return result

    @staticmethod
    def _pick(steppers: Sequence, name: str):
        for s in steppers:
            if s.name == name:
                return s
        raise ValueError(f'model has no stepper {name!r}; have {[s.name for s in steppers]}')

    def _input_callback(self, topic: str, codec: TopicCodec):
        def callback(data: bytes) -> None:
            if self.failed is None:
                stamp, values = codec.decode(data)
                self._run(self.core.on_input, topic, stamp, values)
        return callback

    def take_command(self, apply: Callable[[int], None]) -> int:
        """Queue an outside command: ``apply(step)`` runs just before the step it applies from
        (returned; lockstep_core says which)."""
        return self.core.command(apply)

    def _on_ack(self, data: bytes) -> None:
        if self.failed is None:
            self._run(self.core.on_ack, cdr.frame_id(data), cdr.stamp_ns(data))

    def _on_tick(self, data: bytes) -> None:
        if self.failed is None:
            stamp = cdr.stamp_ns(data)
            if self._set_time is not None:
                self._set_time(stamp)
            self._run(self.core.on_tick, stamp)

    def _run(self, fn, *args) -> None:
        try:
            done = fn(*args)
        except (ArithmeticError, RuntimeError, ValueError, KeyError) as exc:
            self.non_finite = isinstance(exc, IntegrationError)
            self.failed = (f'node {self.get_name()} (stepper {self.stepper_name}) failed at step '
                           f'{self.core.n + 1}: {exc}')
            self.get_logger().error(self.failed)
            if not self.finished.done():
                self.finished.set_result(False)
            return
        dt_ns = self.core.dt_ns
        for k, outputs in done:
            for codec, publish in self._out:
                publish(codec.encode(k * dt_ns, outputs))

    def status(self) -> dict:
        """Steps done and error (for the run summary)."""
        return {'node': self.get_name(), 'stepper': self.stepper_name, 'steps': self.core.n,
                'error': self.failed,
                'non_finite': self.non_finite}

    def write_status(self) -> None:
        path = self.get_parameter('status_file').value
        if path:
            write_json(path, self.status())
