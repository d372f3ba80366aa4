"""In-process co-simulation of the core steppers on the thesis' hybrid schedule (section 3.3).

Jacobi order: at macro step n every stepper advances from t(n-1) to t(n) with the outputs of all
steppers from t(n-1) held. This is exactly what the lockstep node graph does with messages, so the
engine is the graph's reference: same steppers, same inputs, same floats.
"""
from __future__ import annotations

import math
import operator
import struct
from dataclasses import dataclass, field
from typing import Callable, Iterable, Mapping, Sequence

import numpy as np

from wavefoil_twin.core.stepper import Stepper, check_outputs
from wavefoil_twin.errors import IntegrationError, TwinConfigError
from wavefoil_twin.sim.config import check_run_settings
from wavefoil_twin.sim.fused import CHUNK_STEPS, DONE, FAILED, LEFT, FusedSteps

INTERRUPTED = 'interrupted'      # the error of a run that stop() ended early
# Rows a run keeps in memory before thinning (RowStore): 2**19 rows of ~111 signals are ~0.47 GB;
# every shipped run and mission stays below it, so their rows and summaries are all the steps'.
KEEP_ROWS = 2 ** 19
CHUNK_ROWS = 4096                # rows per block the store grows by


@dataclass
class TimeSeries:
    """Every signal of a run, one column per signal, one row per macro step (t = 0 included)."""

    names: list[str]
    t_s: np.ndarray
    values: np.ndarray              # shape (len(t_s), len(names))
    complete: bool = True
    error: str | None = None
    _index: dict[str, int] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        self._index = {name: i for i, name in enumerate(self.names)}

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.values[:, self._index[name]]
        except KeyError:
            raise KeyError(f'no signal {name!r}; have {sorted(self.names)}') from None

    def __contains__(self, name: str) -> bool:
        return name in self._index


class RowStore:
    """The rows of a run as they come, in blocks of ``CHUNK_ROWS`` (nothing is allocated for
    the whole run), in bounded memory.

    Up to ``keep_rows`` rows every row is kept. When the store fills, it keeps every other row
    and from then on only every 2nd (then 4th, ...) row it is given: ``stride`` is the spacing
    of the rows kept, counted in rows given, the first (t = 0) always kept. The newest row is
    kept too, so a series always ends at the run's last step. Memory stays below about
    ``keep_rows`` rows plus one block, whatever the run's length.

    A row goes into its block with one ``struct`` call straight into the block's memory
    (cheaper than a numpy row assignment).
    """

    def __init__(self, names: Sequence[str], keep_rows: int = KEEP_ROWS,
                 chunk_rows: int = CHUNK_ROWS):
        if keep_rows < 2 or chunk_rows < 1:
            raise ValueError(f'keep_rows must be >= 2 and chunk_rows >= 1, got {keep_rows}, '
                             f'{chunk_rows}')
        self.names, self.keep_rows, self.chunk_rows = list(names), keep_rows, chunk_rows
        self.stride, self.given = 1, 0
        self._times: list[np.ndarray] = []
        self._blocks: list[np.ndarray] = []
        self._k = 0                             # rows used of the newest block
        self._room = 0                          # rows the newest block holds
        self._kept = 0
        self._last: tuple[float, tuple] | None = None
        self._row = struct.Struct(f'{len(self.names)}d')    # native doubles: a row's bytes
        self._bytes: memoryview | None = None   # the newest block's memory

    def append(self, t_s: float, row: Sequence[float]) -> None:
        """One row (``row`` in the order of ``names``) at time ``t_s`` [s]."""
        given = self.given
        self.given = given + 1
        if given % self.stride:
            self._last = (t_s, tuple(row))
            return
        self._last = None
        k = self._k
        if k == self._room:
            self._open_block()
            k = 0
        self._times[-1][k] = t_s
        self._row.pack_into(self._bytes, k * self._row.size, *row)
        self._k = k + 1
        self._kept += 1
        if self._kept >= self.keep_rows:
            self._thin()

    def extend(self, times: np.ndarray, rows: np.ndarray) -> None:
        """The rows ``rows`` (m, len(names)) at ``times`` (m,) [s], as m calls of ``append``
        would keep them, copied block by block."""
        m, i, last_kept = len(times), 0, -1
        if m == 0:
            return
        while i < m:
            first = i + (-self.given) % self.stride     # the next row ``append`` would keep
            if first >= m:
                self.given += m - i
                break
            if self._k == self._room:
                self._open_block()
            take = min(-(-(m - first) // self.stride), self._room - self._k,
                       self.keep_rows - self._kept)
            end = first + (take - 1) * self.stride + 1
            k = self._k
            self._times[-1][k:k + take] = times[first:end:self.stride]
            self._blocks[-1][k:k + take] = rows[first:end:self.stride]
            self._k, self._kept = k + take, self._kept + take
            self.given += end - i
            i, last_kept = end, end - 1
            if self._kept >= self.keep_rows:
                self._thin()
        self._last = None if last_kept == m - 1 else (float(times[-1]), tuple(rows[-1]))

    def _open_block(self) -> None:
        self._times.append(np.empty(self.chunk_rows))
        self._blocks.append(np.empty((self.chunk_rows, len(self.names))))
        self._bytes = memoryview(self._blocks[-1]).cast('B')
        self._k, self._room = 0, self.chunk_rows

    def _thin(self) -> None:
        """Keep every other row kept so far (the rows given at multiples of 2 x stride)."""
        t, v = self._arrays()
        self._times, self._blocks = [t[::2].copy()], [v[::2].copy()]
        self._kept = self._k = self._room = self._times[0].size   # full: the next row opens one
        self._bytes = None
        self.stride *= 2

    def _arrays(self) -> tuple[np.ndarray, np.ndarray]:
        if not self._blocks:
            return np.zeros(0), np.zeros((0, len(self.names)))
        if len(self._blocks) == 1:            # no copy (a short run's rows as they are)
            return self._times[0][:self._k], self._blocks[0][:self._k]
        return (np.concatenate(self._times[:-1] + [self._times[-1][:self._k]]),
                np.concatenate(self._blocks[:-1] + [self._blocks[-1][:self._k]], axis=0))

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(times [s], rows) kept, the newest row included."""
        t, v = self._arrays()
        if self._last is not None:
            t = np.append(t, self._last[0])
            v = np.concatenate([v, np.array([self._last[1]], dtype=float)], axis=0)
        return t, v

    def timeseries(self, *, complete: bool = True, error: str | None = None) -> TimeSeries:
        t, v = self.arrays()
        return TimeSeries(list(self.names), t, v, complete=complete, error=error)


def merged_initial(steppers: Sequence[Stepper]) -> dict[str, float]:
    """The signal dictionary at t = 0: every stepper's initial outputs, names checked unique."""
    signals: dict[str, float] = {}
    for s in steppers:
        out = s.initial_outputs()
        clash = signals.keys() & out.keys()
        if clash:
            raise TwinConfigError(f'signals {sorted(clash)} are produced by two steppers')
        signals.update(out)
    missing = {name for s in steppers for name in s.input_signals} - signals.keys()
    if missing:
        raise TwinConfigError(f'inputs {sorted(missing)} are produced by no stepper')
    return signals


class OutputCheck:
    """One finiteness test over all the outputs of a macro step (stepper.check_finite's rule).

    The values of the steppers without ``optional_signals`` are summed in C calls (any inf or
    NaN makes the sum non-finite); a stepper with optional outputs, which may be NaN but not
    infinite, gets its own test. Only when that fails are the steppers' outputs checked one by
    one (``check_outputs``), which names the first stepper and key that failed, as a check
    after each stepper would.
    """

    def __init__(self, steppers: Sequence[Stepper]):
        self._optional = tuple(_OptionalTest(i, s) for i, s in enumerate(steppers)
                               if getattr(s, 'optional_signals', ()))
        skip = {test.index for test in self._optional}
        self._plain = tuple(i for i in range(len(steppers)) if i not in skip)

    def passes(self, outputs: Sequence[Mapping[str, float]]) -> bool:
        """Whether every output is finite, the optional ones NaN or finite; ``outputs`` in the
        order of the steppers."""
        total = sum(map(sum, map(_values, map(outputs.__getitem__, self._plain))))
        if not math.isfinite(total):
            return False
        return all(test.passes(outputs[test.index]) for test in self._optional)


class _OptionalTest:
    """check_finite's rule for one stepper with optional outputs, as a test: its other
    outputs summed in one C call, the optional ones tested for inf."""

    def __init__(self, index: int, stepper: Stepper):
        self.index = index
        self.optional = frozenset(stepper.optional_signals)
        names = tuple(stepper.output_signals)
        self.size = len(names)
        self.required = _picker([n for n in names if n not in self.optional])
        self.optionals = _picker([n for n in names if n in self.optional])

    def passes(self, out: Mapping[str, float]) -> bool:
        if len(out) == self.size:
            try:
                return math.isfinite(sum(self.required(out))) and \
                    not any(map(math.isinf, self.optionals(out)))
            except KeyError:            # not the declared outputs: every value tested below
                pass
        return all(math.isfinite(value) or (value != value and key in self.optional)
                   for key, value in out.items())


def _picker(names: Sequence[str]) -> Callable[[Mapping[str, float]], tuple]:
    """``signals -> tuple of signals[name]`` in one C call (itemgetter: a scalar for one)."""
    if len(names) > 1:
        return operator.itemgetter(*names)
    return lambda signals: tuple(signals[name] for name in names)


_values = operator.methodcaller('values')


def check_each(steppers: Sequence[Stepper], t_s: float,
               outputs: Sequence[Mapping[str, float]]) -> None:
    """check_outputs on each stepper's outputs at ``t_s`` in order: the first failure raises."""
    for s, out in zip(steppers, outputs):
        check_outputs(s, t_s, out)


def step_all(steppers: Sequence[Stepper], t_s: float, dt_s: float,
             signals: Mapping[str, float], check: OutputCheck | None = None) -> dict[str, float]:
    """One Jacobi macro step: each stepper sees only the previous step's signals.

    The outputs are checked finite once for the whole step (``OutputCheck``; built here when
    not given). A stepper that raises while an earlier one's outputs are non-finite reports
    the earlier one, as checking after every stepper would.
    """
    if check is None:
        check = OutputCheck(steppers)
    new: dict[str, float] = {}
    outputs = []
    try:
        for s in steppers:
            out = s.step(t_s, dt_s, signals)
            outputs.append(out)
            new.update(out)
    except Exception:
        check_each(steppers, t_s + dt_s, outputs)
        raise
    if not check.passes(outputs):
        check_each(steppers, t_s + dt_s, outputs)
    return new


class JacobiLoop:
    """The macro-step loop, the one every runner drives: the steppers, the signals of the last
    completed step and its index ``n`` (t = n dt).

    ``advance`` runs up to ``n_steps`` steps in Python, ``advance_compiled`` through the
    compiled path where it can; a mission runs the latter leg by leg, ``run`` in one go.
    """

    def __init__(self, steppers: Sequence[Stepper], dt_s: float):
        self.steppers = list(steppers)
        self.dt_s = dt_s
        self.n = 0
        self.signals = merged_initial(self.steppers)
        self._check = OutputCheck(self.steppers)

    def advance(self, n_steps: int, *, before_step: Callable[[int, float], None] | None = None,
                after_step: Callable[[int, dict], None] | None = None,
                stop: Callable[[], bool] | None = None) -> str | None:
        """Advance ``n_steps`` macro steps; returns a failing stepper's message, else None.

        ``before_step(n, t_s)`` runs before step n (which advances from ``t_s``),
        ``after_step(n, signals)`` after it; ``stop()`` true ends the loop before a step.
        On failure ``n`` and ``signals`` stay those of the last good step.
        """
        steppers, dt_s, check = self.steppers, self.dt_s, self._check
        for n in range(self.n + 1, self.n + n_steps + 1):
            if stop is not None and stop():
                return None
            t_prev = (n - 1) * dt_s
            if before_step is not None:
                before_step(n, t_prev)
            try:
                signals = step_all(steppers, t_prev, dt_s, self.signals, check)
            except (ArithmeticError, RuntimeError, ValueError) as exc:
                return str(exc)
            self.signals, self.n = signals, n
            if after_step is not None:
                after_step(n, signals)
        return None

    def advance_compiled(self, n_steps: int, names: Sequence[str], *,
                         row: Callable[[int, dict], None],
                         rows: Callable[[int, np.ndarray, np.ndarray], None],
                         stop: Callable[[], bool] | None = None,
                         until: tuple[str, float] | None = None) -> str | None:
        """``advance`` without a hook before the steps, in runs of up to ``CHUNK_STEPS``
        steps through the compiled path (sim/fused.py) while every stepper's step is
        compiled, one Python step at a time otherwise: the same doubles either way.

        ``rows(n, times, values)`` gets each compiled run's rows from step n on (signals in
        ``names`` order; buffers the next run overwrites), ``row(n, signals)`` each Python
        step's signals; ``stop()`` is asked between runs. ``until`` = (signal, value): the
        steps end after the first whose signal is not the value. A kernel that raises ends
        the steps like a failing stepper: the steps before it are kept, its message returned.
        """
        fused = FusedSteps.of(self.steppers, names)
        end = self.n + n_steps

        def halt() -> bool:
            return (stop is not None and stop()) or \
                (until is not None and self.signals[until[0]] != until[1])
        times, values = np.empty(CHUNK_STEPS), np.empty((CHUNK_STEPS, len(names)))
        while self.n < end:
            if halt():
                return None
            chunk = min(end, (self.n // CHUNK_STEPS + 1) * CHUNK_STEPS) - self.n
            args = fused.args() if fused is not None else None
            done = status = 0
            if args is not None:
                vector = np.array([self.signals[name] for name in names])
                first = self.n + 1
                times[:chunk] = np.nan          # a step's time is written once it is done
                failure = None
                try:
                    done, status = fused.advance(args, first, chunk, self.dt_s, vector, times,
                                                 values, until)
                except (ArithmeticError, RuntimeError, ValueError) as exc:
                    failure = str(exc)
                    unfinished = np.isnan(times[:chunk])
                    done = int(np.argmax(unfinished)) if unfinished.any() else chunk
                if done:
                    self.signals = dict(zip(names, vector.tolist()))
                    self.n += done
                    rows(first, times[:done], values[:done])
                if failure is not None:
                    return failure
                if status == FAILED:
                    return _failure(self.steppers, self.n * self.dt_s + self.dt_s,
                                    fused.failed_outputs())
                if status in (DONE, LEFT):
                    continue
            error = self.advance(1 if args is not None else chunk, after_step=row, stop=halt)
            if error is not None:
                return error
        return None


def _failure(steppers: Sequence[Stepper], t_s: float,
             outputs: Sequence[Mapping[str, float]]) -> str:
    """The message of a compiled step whose outputs failed ``OutputCheck``: check_each's."""
    try:
        check_each(steppers, t_s, outputs)
    except IntegrationError as exc:
        return str(exc)
    raise AssertionError('the compiled check failed a step that check_each passes')


def run(steppers: Sequence[Stepper], duration_s: float, dt_s: float, *,
        before_step: Callable[[int, float], None] | None = None,
        progress: Callable[[float], None] | None = None,
        stop: Callable[[], bool] | None = None, sink=None,
        keep_rows: int = KEEP_ROWS) -> TimeSeries:
    """Run the steppers for ``duration_s`` seconds of sim time at macro step ``dt_s``.

    Parameters
    ----------
    steppers : sequence of Stepper
        The subsystems; their order does not matter (Jacobi schedule).
    duration_s : float
        Sim time to run [s], > 0; ``round(duration_s / dt_s)`` steps.
    dt_s : float
        Macro step [s], > 0.
    before_step : callable, optional
        ``before_step(n, t_s)`` runs before step n, which advances from ``t_s``: a mission
        changes commands or the sea state there.
    progress : callable, optional
        ``progress(t_s)`` every ``CHUNK_STEPS`` (500) steps.
    stop : callable, optional
        ``stop()`` true ends the run before the next step (an interrupt), asked before every
        step of the Python loop and between the compiled path's runs of up to ``CHUNK_STEPS``
        steps: the rows so far, ``complete=False`` and the error ``'interrupted'``.
    sink : object, optional
        Given every row as it is made: ``sink.header(names)`` once, then ``sink.row(t_s,
        values)`` per step, t = 0 included (``sim.runs.CsvRows`` streams them to a CSV).
    keep_rows : int
        Rows kept in memory before the returned series thins out (``RowStore``).

    Returns
    -------
    TimeSeries
        Every signal at t = 0 and after each step (every ``RowStore.stride``-th step once a
        run outgrows ``keep_rows``). If a stepper fails, the rows so far with
        ``complete=False`` and the error message, so nothing computed is lost.
    """
    n_steps = check_run_settings(dt_s=dt_s, duration_s=duration_s)
    loop = JacobiLoop(steppers, dt_s)
    names = sorted(loop.signals)
    store = RowStore(names, keep_rows)
    pick = operator.itemgetter(*names)          # one C call per row instead of a comprehension
    append = store.append
    if sink is not None:
        sink.header(names)
        to_sink = sink.row
        to_sink(0.0, pick(loop.signals))
    append(0.0, pick(loop.signals))

    def record(n: int, signals: dict) -> None:
        row, t = pick(signals), n * dt_s
        append(t, row)
        if sink is not None:
            to_sink(t, row)
        if progress is not None and n % CHUNK_STEPS == 0:
            progress(t)

    def record_rows(first: int, times: np.ndarray, rows: np.ndarray) -> None:
        store.extend(times, rows)
        if sink is not None:
            for t, row in zip(times.tolist(), rows.tolist()):
                to_sink(t, row)
        if progress is not None and loop.n % CHUNK_STEPS == 0:
            progress(float(times[-1]))

    if before_step is None:
        error = loop.advance_compiled(n_steps, names, row=record, rows=record_rows, stop=stop)
    else:
        error = loop.advance(n_steps, before_step=before_step, after_step=record, stop=stop)
    if error is None and loop.n < n_steps:
        error = INTERRUPTED
    return store.timeseries(complete=error is None, error=error)


def iter_signal_names(steppers: Iterable[Stepper]) -> list[str]:
    """All output signal names of the given steppers, sorted."""
    return sorted(name for s in steppers for name in s.output_signals)
