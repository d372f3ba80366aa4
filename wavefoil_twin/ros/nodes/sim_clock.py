"""Sim clock: publishes /clock tick t(n+1) once every node (and the recorder) holds step n.

lockstep: as fast as the graph allows, deterministic. realtime: ticks paced to the wall clock
(times `rate`); nodes then hold late inputs instead of waiting, and the clock waits only when a
node or the recorder falls qos.REALTIME_SLACK steps behind (an overloaded machine runs slower
than real time rather than lose samples). Either way a node that stops
answering for step_timeout_s ends the run with a report naming it (status_file).

The barrier watches each stepper node's first topic and each navigation topic
(nodes/navigation.py): a topic sampled every k-th step, seen at step m, says that its node has
done steps m .. m + k - 1 (it publishes nothing in between).
"""
from __future__ import annotations

import time
from typing import Sequence

from rclpy.node import Node
from rclpy.task import Future
from rosgraph_msgs.msg import Clock

from wavefoil_twin.files import write_json
from wavefoil_twin.ros import cdr, qos
from wavefoil_twin.ros.nodes import navigation, params
from wavefoil_twin.ros.nodes.fast_paths import raw_publisher
from wavefoil_twin.ros.nodes.lockstep import message_class
from wavefoil_twin.ros.nodes.lockstep_core import dt_ns_of
from wavefoil_twin.ros.nodes.runner import run_node
from wavefoil_twin.ros.topics import CLOCK_TOPIC, PROGRESS_TOPIC, build_topics, node_name
from wavefoil_twin.sim.config import MAX_DURATION_S, check_run_settings

RECORDER = 'recorder'
# parameter: (launcher option, description with unit, low, high); the launcher checks its
# arguments against the same ranges before any node starts
CLOCK_RANGES = {
    'duration_s': ('--duration', 'sim time to run [s]', 1e-6, MAX_DURATION_S),
    'rate': ('--rate', 'realtime mode: sim seconds per wall second', 1e-3, 1e3),
    'step_timeout_s': ('--step-timeout', 'a node silent this long [s] wall time ends the run',
                       0.05, 3600.0),
    'startup_timeout_s': ('--startup-timeout', 'time allowed for every node to publish t=0 '
                          '[s] wall time', 0.1, 3600.0),
}


def primary_topics(steppers: Sequence) -> dict[str, str]:
    """{node name: the first topic it publishes}: its step-n sample says the node did step n."""
    out: dict[str, str] = {}
    for spec in build_topics(steppers):
        out.setdefault(node_name(spec.publisher), spec.name)
    return out


class SimClockNode(Node):
    """The lockstep barrier and the run's watchdog."""

    def __init__(self, *, steppers: Sequence | None = None, **kwargs):
        super().__init__(kwargs.pop('node_name', 'sim_clock'), **kwargs)
        self.add_on_set_parameters_callback(params.check_common)
        params.declare_common(self)
        for name, default in (('duration_s', 20.0), ('rate', 1.0), ('step_timeout_s', 5.0),
                              ('startup_timeout_s', 60.0)):
            _, description, low, high = CLOCK_RANGES[name]
            self.declare_parameter(name, default, params.float_descriptor(description, low, high))
        self.declare_parameter('wait_for_recorder', True, params.start_up(
            'hold each tick until the recorder holds the step before last'))
        all_steppers = list(steppers) if steppers is not None else params.build_from_params(self)
        g = self.get_parameter
        self.dt_s = g('dt_s').value
        self.dt_ns = dt_ns_of(self.dt_s)
        self.n_steps = check_run_settings(dt_s=self.dt_s, duration_s=g('duration_s').value)
        self.realtime = g('mode').value == 'realtime'
        self.rate = g('rate').value
        self.step_timeout_s = g('step_timeout_s').value
        self.startup_timeout_s = g('startup_timeout_s').value
        self.watch = primary_topics(all_steppers)
        # the navigation node's topics, each sampled every k-th step (nodes/navigation.py)
        nav_watch = navigation.watch_periods(navigation.node_plan(self, all_steppers))
        self.seen = {n: -1 for n in [*self.watch, *nav_watch]}
        if g('wait_for_recorder').value:
            self.seen[RECORDER] = -1
        self.changed = {n: time.monotonic() for n in self.seen}
        self._window = {n: qos.RECORDER_WINDOW if n == RECORDER else 0 for n in self.seen}
        self.n = 0
        self.failed: str | None = None
        self.missing: list[str] = []
        self.finished = Future()
        self.wall_start = time.monotonic()
        self.wall_first_step: float | None = None
        self.wall_end: float | None = None
        self._encoder = cdr.clock_encoder()
        self._publish = raw_publisher(self.create_publisher(Clock, CLOCK_TOPIC, qos.CLOCK))
        for name, topic in self.watch.items():
            spec = next(s for s in build_topics(all_steppers) if s.name == topic)
            self.create_subscription(message_class(spec.type_name), topic,
                                     self._seen_callback(name), qos.BY_NAME[spec.qos], raw=True)
        for name, (topic, type_name, period) in nav_watch.items():
            self.create_subscription(message_class(type_name), topic,
                                     self._seen_callback(name, period), qos.LOCKSTEP, raw=True)
        if RECORDER in self.seen:
            self.create_subscription(Clock, PROGRESS_TOPIC, self._seen_callback(RECORDER),
                                     qos.LOCKSTEP, raw=True)
        self.create_timer(0.05, self._watchdog)
        if self.realtime:
            self.create_timer(min(self.dt_s / self.rate, 0.01), self._pace)
        self._tick(0)

    def _tick(self, n: int) -> None:
        self.n = n
        # the barrier for tick n + 1, kept as a count so that each sample costs O(1)
        self._behind = sum(1 for name, k in self.seen.items() if k < n - self._window[name])
        self._last_tick = time.monotonic()
        self._publish(self._encoder.encode(n * self.dt_ns, ()))

    def _seen_callback(self, name: str, period: int = 1):
        window = self._window[name]
        offset = period - 1          # a sample every `period` steps: done through k + offset

        def callback(data: bytes) -> None:
            k = cdr.stamp_ns(data) // self.dt_ns + offset
            old = self.seen[name]
            if k > old:
                self.seen[name] = k
                self.changed[name] = time.monotonic()
                if old < self.n - window <= k:
                    self._behind -= 1
                self._advance()
        return callback

    def _advance(self) -> None:
        if self.finished.done():
            return
        if self.wall_first_step is None:
            if min(self.seen.values()) < 0:
                return            # every node, the recorder too, must hold t=0 first
            self.wall_first_step = time.monotonic()
        if not self.realtime:
            while self.n < self.n_steps and self._behind == 0:
                self._tick(self.n + 1)
        if self.n == self.n_steps and min(self.seen.values()) >= self.n_steps:
            self._finish(None)

    def _pace(self) -> None:
        if self.finished.done() or self.wall_first_step is None:
            return
        due = int((time.monotonic() - self.wall_first_step) * self.rate / self.dt_s)
        limit = min(due, self.n_steps, min(self.seen.values()) + qos.REALTIME_SLACK)
        while self.n < limit:
            self._tick(self.n + 1)
        self._advance()

    def _watchdog(self) -> None:
        if self.finished.done():
            return
        now = time.monotonic()
        if self.wall_first_step is None:
            if now - self.wall_start > self.startup_timeout_s:
                late = [n for n, k in self.seen.items() if k < 0]
                self._fail(late, f'no t=0 output within {self.startup_timeout_s} s')
            return
        if self.realtime:
            late = [n for n, k in self.seen.items()
                    if k < self.n and now - self.changed[n] > self.step_timeout_s]
        elif now - self._last_tick > self.step_timeout_s:
            late = [n for n, k in self.seen.items() if k < self.n - self._window[n]
                    or (self.n == self.n_steps and k < self.n)]
        else:
            late = []
        if late:
            self._fail(late, f'no step output for {self.step_timeout_s} s at step {self.n}')

    def _fail(self, nodes: list[str], why: str) -> None:
        self.missing = sorted(nodes)
        self._finish(f'{why}: {", ".join(self.missing)} stopped answering')
        self.get_logger().error(self.failed)

    def _finish(self, error: str | None) -> None:
        self.failed = error
        self.wall_end = time.monotonic()
        self.finished.set_result(error is None)

    def status(self) -> dict:
        """Steps done, wall time of the stepping, failure and missing nodes."""
        start = self.wall_first_step or self.wall_start
        wall = (self.wall_end or time.monotonic()) - start
        steps = min(min(self.seen.values(), default=0), self.n_steps)
        return {'node': self.get_name(), 'steps': max(steps, 0), 'n_steps': self.n_steps,
                'dt_s': self.dt_s, 'sim_s': max(steps, 0) * self.dt_s, 'wall_s': wall,
                'completed': self.failed is None and steps >= self.n_steps,
                'error': self.failed, 'missing': self.missing, 'mode':
                'realtime' if self.realtime else 'lockstep'}

    def write_status(self) -> None:
        path = self.get_parameter('status_file').value
        if path:
            write_json(path, self.status())


def main(args=None) -> int:
    return run_node(SimClockNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
