"""The lockstep rule of one node, free of ROS so it can be tested on its own (DESIGN.md).

Step n (t(n-1) -> t(n)) runs once the node holds clock tick t(n) and, for every input topic, the
sample stamped t(n-1). Samples are buffered by stamp, so neither callback order nor DDS delivery
order matters. Tick t(0) publishes the initial outputs. Realtime mode is the same rule (the
clock paces the ticks), so a realtime run computes exactly what a lockstep run computes.

Outside commands (a node that takes them, e.g. mode_controller): with ``gates`` (the outside
nodes of --wait-for), step n + 1 also waits for every gate's ack of t(n), and a command
received while the slowest gate's newest ack is t(m) applies from step m + 2, i.e. from the
step after the ack that follows it: a command an outside node publishes before its ack of t(n)
applies from step n + 1 whatever the wall timing. Without gates a command applies from the next
step the node computes.
"""
from __future__ import annotations

from typing import Callable, Mapping, Sequence

from wavefoil_twin.core.stepper import Stepper, check_outputs
from wavefoil_twin.errors import TwinConfigError


def dt_ns_of(dt_s: float) -> int:
    """The macro step in integer ns; TwinConfigError if dt_s is not a whole number of ns."""
    if not dt_s > 0.0:
        raise TwinConfigError(f'dt_s must be > 0, got {dt_s!r}')
    dt_ns = round(dt_s * 1e9)
    if dt_ns < 1 or abs(dt_ns - dt_s * 1e9) > 1e-3:
        raise TwinConfigError(f'dt_s must be a whole number of ns, got {dt_s!r}')
    return dt_ns


class LockstepCore:
    """Buffers ticks, inputs, acks and commands for one stepper; says which steps can run."""

    def __init__(self, stepper: Stepper, dt_s: float, input_topics: Mapping[str, Sequence[str]],
                 *, gates: Sequence[str] = ()):
        self.stepper = stepper
        self.dt_s = dt_s
        self.dt_ns = dt_ns_of(dt_s)
        self.topics = {t: tuple(sigs) for t, sigs in input_topics.items()}
        self.own_inputs = tuple(s for s in stepper.input_signals if s in stepper.output_signals)
        self.n = -1                      # last step whose outputs were produced
        self.tick = -1                   # newest tick index held
        self.buffer: dict[str, dict[int, Mapping[str, float]]] = {t: {} for t in self.topics}
        self.acked = {g: -1 for g in gates}      # newest ack index of each outside node
        self.commands: list[tuple[int, Callable[[int], None]]] = []   # (first step, apply)
        self.outputs: dict[str, float] = {}

    def index(self, stamp_ns: int) -> int:
        k, rest = divmod(stamp_ns, self.dt_ns)
        if rest:
            raise ValueError(f'stamp {stamp_ns} ns is not a multiple of dt {self.dt_ns} ns')
        return k

    def on_tick(self, stamp_ns: int) -> list[tuple[int, dict[str, float]]]:
        """Register tick t(k); return the (step, outputs) that became computable."""
        self.tick = max(self.tick, self.index(stamp_ns))
        return self._advance()

    def on_input(self, topic: str, stamp_ns: int, values: Mapping[str, float]
                 ) -> list[tuple[int, dict[str, float]]]:
        """Register an input sample; return the (step, outputs) that became computable."""
        k = self.index(stamp_ns)
        if k >= self.n:
            self.buffer[topic][k] = values
        return self._advance()

    def on_ack(self, name: str, stamp_ns: int) -> list[tuple[int, dict[str, float]]]:
        """Register outside node ``name``'s ack of t(k) (names not gated are ignored)."""
        if name in self.acked:
            self.acked[name] = max(self.acked[name], self.index(stamp_ns))
            return self._advance()
        return []

    def command(self, apply: Callable[[int], None]) -> int:
        """Queue an outside command; ``apply(step)`` runs just before the step it applies from,
        which is returned."""
        first = min(self.acked.values()) + 2 if self.acked else self.n + 1
        self.commands.append((first, apply))
        return first

    def _inputs(self, k: int) -> dict[str, float] | None:
        inputs: dict[str, float] = {}
        for buf in self.buffer.values():
            sample = buf.get(k)
            if sample is None:
                return None
            inputs.update(sample)
        for s in self.own_inputs:
            inputs[s] = self.outputs[s]
        return inputs

    def _apply_commands(self, k: int) -> None:
        due = [c for c in self.commands if c[0] <= k]
        if due:
            self.commands = [c for c in self.commands if c[0] > k]
            for _, apply in due:
                apply(k)

    def _advance(self) -> list[tuple[int, dict[str, float]]]:
        done = []
        while self.tick > self.n:
            k = self.n + 1
            if k == 0:
                out = self.stepper.initial_outputs()
            else:
                inputs = self._inputs(k - 1)
                if inputs is None or (self.acked and min(self.acked.values()) < k - 1):
                    break
                self._apply_commands(k)
                t_prev = (k - 1) * self.dt_s
                out = self.stepper.step(t_prev, self.dt_s, inputs)
                check_outputs(self.stepper, t_prev + self.dt_s, out)
                for buf in self.buffer.values():
                    buf.pop(k - 1, None)
            self.outputs = dict(out)
            self.n = k
            done.append((k, self.outputs))
        return done
