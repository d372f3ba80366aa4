"""Sim clock: publishes /clock tick t(n+1) once every node (and the recorder) holds step n.

The barrier for tick t(n+1): every stepper node has published its step-n output, the recorder
holds step n - RECORDER_WINDOW, and every outside node named in ``wait_for`` has published
control/ack stamped t(n). lockstep: ticks as fast as the barrier allows. realtime: the same
schedule paced to the wall clock (times ``rate``): a tick goes out when it is due AND the
barrier is met, so the physics is the lockstep run's; a tick that goes out more than
late_tolerance_s() (a step; at least two periods of the pace timer) behind the wall clock is
counted late, with the node the clock waited for last (``late_steps``, ``late_by``). Either
way a node that stops answering for step_timeout_s ends the run with a report naming it
(status_file).

The barrier watches each stepper node's first topic and each navigation topic
(nodes/navigation.py): a topic sampled every k-th step, seen at step m, says that its node has
done steps m .. m + k - 1 (it publishes nothing in between).
"""
from __future__ import annotations

import time
from collections import Counter
from typing import Mapping, Sequence

from rclpy.node import Node
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header

from wavefoil_twin.files import write_json
from wavefoil_twin.ros import cdr, qos
from wavefoil_twin.ros.nodes import navigation, params
from wavefoil_twin.ros.nodes.fast_paths import raw_publisher
from wavefoil_twin.ros.nodes.lockstep import declare_wait_for, message_class
from wavefoil_twin.ros.nodes.lockstep_core import dt_ns_of
from wavefoil_twin.ros.nodes.runner import run_node
from wavefoil_twin.ros.topics import (
    ACK_TOPIC,
    CLOCK_TOPIC,
    PROGRESS_TOPIC,
    build_topics,
    node_name,
)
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


def late_tolerance_s(dt_s: float, rate: float) -> float:
    """How far behind the wall clock a realtime tick may go out and still be on time [s]:
    one step, at least the pace timer's period twice."""
    return max(dt_s / rate, 2.0 * pace_period_s(dt_s, rate))


def pace_period_s(dt_s: float, rate: float) -> float:
    """The realtime pace timer's period [s]: half a step, within [1, 5] ms."""
    return min(max(0.5 * dt_s / rate, 0.001), 0.005)


class SimClockNode(Node):
    """The lockstep barrier, the realtime pacing and the run's watchdog."""

    def __init__(self, *, steppers: Sequence | None = None, **kwargs):
        kwargs['parameter_overrides'] = params.sim_time_parameters(
            kwargs.get('parameter_overrides'), on_sim_time=False)   # it publishes /clock
        super().__init__(kwargs.pop('node_name', 'sim_clock'), **kwargs)
        params.hold_sim_time(self, on_sim_time=False)
        self.add_on_set_parameters_callback(params.check_common)
        params.declare_common(self)
        for name, default in (('duration_s', 20.0), ('rate', 1.0), ('step_timeout_s', 5.0),
                              ('startup_timeout_s', 60.0)):
            _, description, low, high = CLOCK_RANGES[name]
            self.declare_parameter(name, default, params.float_descriptor(description, low, high))
        self.declare_parameter('wait_for_recorder', True, params.start_up(
            'hold each tick until the recorder holds the step before last'))
        declare_wait_for(self)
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
        self.outside = params.string_array(self, 'wait_for')
        self.seen = {n: -1 for n in [*self.watch, *nav_watch, *self.outside]}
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
        self.late_steps = 0
        self.late_by: Counter = Counter()
        self._tolerance_s = late_tolerance_s(self.dt_s, self.rate)
        self._completed_by, self._met_at = 'sim_clock', 0.0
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
        self._ack_callbacks = {n: self._seen_callback(n) for n in self.outside}
        self.create_subscription(Header, ACK_TOPIC, self._on_ack, qos.ACK, raw=True)
        self.create_timer(0.05, self._watchdog)
        if self.realtime:
            self.create_timer(pace_period_s(self.dt_s, self.rate), self._advance)
        self._tick(0)

    def _tick(self, n: int) -> None:
        now = time.monotonic()
        if self.realtime and n > 0:
            lag = now - self._due(n)
            if lag > self._tolerance_s:
                self.late_steps += 1
                held = self._met_at - self._due(n) > self._tolerance_s
                self.late_by[self._completed_by if held else 'sim_clock'] += 1
        self.n = n
        # the barrier for tick n + 1, kept as a count so that each sample costs O(1)
        self._behind = sum(1 for name, k in self.seen.items() if k < n - self._window[name])
        self._completed_by, self._met_at = 'sim_clock', now
        self._last_tick = now
        self._publish(self._encoder.encode(n * self.dt_ns, ()))

    def _due(self, n: int) -> float:
        """Wall time [s, monotonic] tick n is due in realtime mode (tick 1 one step after
        every node held t = 0)."""
        return self.wall_first_step + n * self.dt_s / self.rate

    def _on_ack(self, data: bytes) -> None:
        callback = self._ack_callbacks.get(cdr.frame_id(data))
        if callback is not None:
            callback(data)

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
                    if self._behind == 0:
                        self._completed_by, self._met_at = name, self.changed[name]
                self._advance()
        return callback

    def _advance(self) -> None:
        if self.finished.done():
            return
        if self.wall_first_step is None:
            if min(self.seen.values()) < 0:
                return            # every node, the recorder too, must hold t=0 first
            self.wall_first_step = time.monotonic()
        if self.realtime:
            now = time.monotonic()
            while self.n < self.n_steps and self._behind == 0 and now >= self._due(self.n + 1):
                self._tick(self.n + 1)
        else:
            while self.n < self.n_steps and self._behind == 0:
                self._tick(self.n + 1)
        if self.n == self.n_steps and min(self.seen.values()) >= self.n_steps:
            self._finish(None)

    def _watchdog(self) -> None:
        if self.finished.done():
            return
        now = time.monotonic()
        if self.wall_first_step is None:
            if now - self.wall_start > self.startup_timeout_s:
                self._fail(self.waiting_for(), f'no t=0 output within {self.startup_timeout_s} s')
            return
        late = self.waiting_for() if now - self._last_tick > self.step_timeout_s else []
        if late:
            self._fail(late, f'no step output for {self.step_timeout_s} s at step {self.n}')

    def _fail(self, nodes: list[str], why: str) -> None:
        self.missing = sorted(nodes)
        names = ', '.join(self._describe(n) for n in self.missing)
        self._finish(f'{why}: {names} stopped answering')
        self.get_logger().error(self.failed)

    def _describe(self, name: str) -> str:
        if name not in self.outside:
            return name
        k = max(self.seen[name] + 1, 0)
        return (f"{name} (outside node of --wait-for: no {self.resolve_topic_name(ACK_TOPIC)} "
                f"stamped t={k * self.dt_s:.3f} s)")
    def _finish(self, error: str | None) -> None:
        self.failed = error
        self.wall_end = time.monotonic()
        self.finished.set_result(error is None)

    def waiting_for(self) -> list[str]:
        """The nodes the clock waits for now: before the first step, those without a t = 0
        output; then those the barrier for the next tick (or, after the last, for the run's
        end) still lacks. Empty while a realtime clock only waits for the wall clock."""
        if self.wall_first_step is None:
            return sorted(n for n, k in self.seen.items() if k < 0)
        return sorted(n for n, k in self.seen.items() if k < self.n - self._window[n]
                      or (self.n == self.n_steps and k < self.n))

    def status(self) -> dict:
        """Steps done, wall time of the stepping, failure and missing nodes, and where the
        clock stands: the last tick it sent, whether every node held t = 0 (``started``) and
        the nodes it was waiting for (``waiting_for``)."""
        start = self.wall_first_step or self.wall_start
        wall = (self.wall_end or time.monotonic()) - start
        steps = min(min(self.seen.values(), default=0), self.n_steps)
        return {'node': self.get_name(), 'steps': max(steps, 0), 'n_steps': self.n_steps,
                'tick': self.n, 'started': self.wall_first_step is not None,
                'waiting_for': self.waiting_for(),
                'dt_s': self.dt_s, 'sim_s': max(steps, 0) * self.dt_s, 'wall_s': wall,
                'completed': self.failed is None and steps >= self.n_steps,
                'error': self.failed, 'missing': self.missing, 'mode':
                'realtime' if self.realtime else 'lockstep', 'wait_for': self.outside,
                'late_steps': self.late_steps, 'late_by': dict(self.late_by)}

    def write_status(self) -> None:
        path = self.get_parameter('status_file').value
        if path:
            write_json(path, self.status())


def wall_limit_error(max_wall_s: float, status: Mapping) -> str:
    """The error of a run the launcher ended at its wall-time limit ``max_wall_s`` [s], saying
    where the clock stood from its status (``SimClockNode.status``; empty: none written)."""
    error = f'run exceeded max_wall_s={max_wall_s} s'
    if not status:
        return error + '; the sim clock wrote no status (it was still starting, or was killed)'
    waiting = ', '.join(status['waiting_for']) or 'no node (pacing to the wall clock)'
    if not status['started']:
        return error + f'; the clock had not started: no t=0 output from {waiting}'
    return error + f"; the clock had sent tick {status['tick']} and was waiting for {waiting}"


def main(args=None) -> int:
    return run_node(SimClockNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
