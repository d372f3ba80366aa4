"""Running a mission on the in-process engine: one continuous simulation, leg by leg.

``MissionRunner(mission).run()`` advances the engine's one Jacobi loop
(``wavefoil_twin.sim.engine.JacobiLoop``) through the legs of the schedule
(``wavefoil_twin.missions.schedule``). It applies a leg through two callbacks,
``send_command(command, t_s)`` (default: the control stepper's ``ControlStepper.command``) and
``set_sea_state(sea, t_s, transition_s)`` (default: every stepper with ``set_sea_state``, i.e.
the wave source and the hull). ``before_step(n, t_s)`` is the same schedule as an
``engine.run`` hook (timed legs only: it cannot see the helm).

A mission with a goto, route or station_keep leg (or a heading) runs with a helm
(``mission_vessel``) that sails the legs; a leg then ends on the step after which the helm's
HELM.leg_index moves on (arrival, station kept, or the time limit), the rule the node graph's
steppers follow too (``schedule.LegFollower``).

SIGINT and SIGTERM during a run are caught as a flag the step loop polls, so the run stops at a
step boundary and every leg that ran (the last one marked partial) is in the result; the
result carries the signal for the exit status (130 / 143).
"""
from __future__ import annotations

import operator
import signal
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np

from wavefoil_twin.core.signals import HELM
from wavefoil_twin.core.stepper import Stepper
from wavefoil_twin.core.waves import SeaState
from wavefoil_twin.errors import (
    EXIT_NON_FINITE,
    EXIT_OK,
    EXIT_WORKER_LOST,
    Interrupted,
    InterruptFlag,
    TwinConfigError,
    exit_status_of_interrupt,
)
from wavefoil_twin.missions.report import leg_metrics, mission_summary
from wavefoil_twin.missions.schedule import (
    Schedule,
    SeaSwitch,
    helm_plan,
    leg_steps,
    settle_s,
)
from wavefoil_twin.missions.spec import Command, Leg, Mission, load_mission
from wavefoil_twin.missions.track import acceptance_radius_m
from wavefoil_twin.progress import ProgressLine
from wavefoil_twin.sim import validity
from wavefoil_twin.sim.engine import KEEP_ROWS, JacobiLoop, RowStore, TimeSeries
from wavefoil_twin.sim.model import build_vessel

PROGRESS_EVERY = 200              # steps between progress-line updates


def interrupt_name(exc: KeyboardInterrupt) -> str:
    return signal.Signals(exc.signum).name if isinstance(exc, Interrupted) \
        else 'KeyboardInterrupt'


@dataclass
class LegRecord:
    """A leg as run: its time window, the signals at both ends and its metrics."""

    leg: Leg
    t_start_s: float
    t_end_s: float
    complete: bool
    start_signals: dict
    end_signals: dict
    metrics: dict = field(default_factory=dict)


@dataclass
class MissionResult:
    """Everything a mission run produced (also when it stopped early)."""

    mission: Mission
    timeseries: TimeSeries
    legs: list[LegRecord]
    complete: bool
    error: str | None
    interrupted: bool
    wall_time_s: float
    foils: tuple[str, ...]
    backend: str = 'engine'
    interrupt: KeyboardInterrupt | None = None
    graph_failed: bool = False          # the graph lost a node (not a non-finite run)

    def summary(self) -> dict:
        """summary.json's content (without predictions or file names)."""
        return mission_summary(self)

    @property
    def exit_status(self) -> int:
        """0 done, 130 / 143 interrupted (SIGINT / SIGTERM), 4 the graph lost a node, 3 stopped
        early otherwise (non-finite)."""
        if self.interrupted:
            return exit_status_of_interrupt(self.interrupt or KeyboardInterrupt())
        if self.complete:
            return EXIT_OK
        return EXIT_WORKER_LOST if self.graph_failed else EXIT_NON_FINITE


SendCommand = Callable[[Command, float], None]
SetSeaState = Callable[[SeaState, float, float], None]


def mission_vessel(mission: Mission, *, strip=None):
    """The mission's vessel (``sim.model.build_vessel`` of its start config), with a helm
    that sails the mission's legs when a leg navigates."""
    plan = helm_plan(mission) if mission.steers else None
    return build_vessel(mission.start_config(), strip=strip, plan=plan)


class _LegRows:
    """The samples a leg records: every ``every``-th step, into the leg's own store (for its
    metrics) and the mission's (bounded: ``engine.RowStore``)."""

    def __init__(self, every: int, names: Sequence[str], mission: RowStore, keep_rows: int):
        self.every, self.mission = every, mission
        self.leg = RowStore(names, keep_rows)
        self.pick = operator.itemgetter(*names)

    def __call__(self, n: int, signals: Mapping[str, float], dt_s: float) -> None:
        if n % self.every == 0:
            row, t = self.pick(signals), n * dt_s
            self.leg.append(t, row)
            self.mission.append(t, row)

    def rows(self, first: int, times: np.ndarray, values: np.ndarray) -> None:
        """The steps ``first``, ``first + 1``, ... of a compiled run (``JacobiLoop.
        advance_compiled``): the every-th as ``__call__`` takes them."""
        take = slice((-first) % self.every, None, self.every)
        self.leg.extend(times[take], values[take])
        self.mission.extend(times[take], values[take])

    def taken(self) -> tuple[np.ndarray, np.ndarray]:
        return self.leg.arrays()


class MissionRunner:
    """Runs a Mission leg by leg on the in-process engine (see the module docstring).

    Parameters
    ----------
    mission : Mission
        From ``load_mission`` or ``mission_from_dict``.
    progress : callable(sim_s, label) or None
        Called every ``PROGRESS_EVERY`` steps (a ``ProgressLine`` draws it on a terminal).
    send_command, set_sea_state : callable or None
        The per-leg callbacks; default: the engine's control stepper and sea-aware steppers.
    extra_steppers : sequence of Stepper
        Appended to the vessel's steppers (instrumentation, fault injection in tests).
    strip : StripTheory or None
        The hull's strip-theory table to reuse (it takes seconds to build).
    keep_rows : int
        Recorded rows held in memory, for the mission and for each leg (``engine.RowStore``):
        a longer record keeps every 2nd, 4th, ... row, so memory stays bounded.
    """

    def __init__(self, mission: Mission, *, progress: Callable[[float, str], None] | None = None,
                 send_command: SendCommand | None = None,
                 set_sea_state: SetSeaState | None = None,
                 extra_steppers: Sequence[Stepper] = (), strip=None,
                 keep_rows: int = KEEP_ROWS):
        self.mission = mission
        self.vessel = mission_vessel(mission, strip=strip)
        self._check_seas(mission.legs)
        self.steppers: list[Stepper] = list(self.vessel.steppers) + list(extra_steppers)
        self.send_command = send_command or self._engine_command
        self.set_sea_state = set_sea_state or self._engine_sea_state
        self.progress = progress
        self.dt_s = mission.dt_s
        self.record_every = max(1, int(round(mission.record_interval_s / self.dt_s)))
        self.error: str | None = None
        self.interrupted = False
        self.interrupt: KeyboardInterrupt | None = None
        self.records: list[LegRecord] = []
        self.loop: JacobiLoop | None = None
        self._flag: InterruptFlag | None = None
        self._names: list[str] = []
        self._store: RowStore | None = None
        self.keep_rows = keep_rows
        self._schedule = Schedule(mission)
        self._sea = SeaSwitch(mission)
        self._wall = 0.0
        self._acceptance_m = acceptance_radius_m(self.steppers)

    @property
    def n(self) -> int:
        return self.loop.n if self.loop is not None else 0

    @property
    def t_s(self) -> float:
        return self.n * self.dt_s

    def _check_seas(self, legs: Sequence[Leg]) -> None:
        """Every leg's sea against the hull's coefficient table, before anything runs."""
        for leg in legs:
            for om in leg.sea.omegas_rad_s:
                try:
                    self.vessel.strip.check_frequency(float(om), f'legs[{leg.index}].sea')
                except TwinConfigError as exc:
                    raise TwinConfigError(f'{self.mission.source}: {exc}') from None

    # -- per-leg callbacks (engine defaults) --------------------------------------------------
    def _engine_command(self, command: Command, t_s: float) -> None:
        self.vessel.control.command(**command.kwargs())

    def _engine_sea_state(self, sea: SeaState, t_s: float, transition_s: float) -> None:
        for s in self.steppers:
            if hasattr(s, 'set_sea_state'):
                s.set_sea_state(sea, t_s, transition_s)

    def _engine_current(self, current_m_s: tuple[float, float], t_s: float) -> None:
        for s in self.steppers:
            if hasattr(s, 'set_current'):
                s.set_current(current_m_s, t_s)

    def apply_leg(self, leg: Leg, t_s: float) -> None:
        """Send the leg's command and, if they differ, its sea state (crossfaded in) and
        current."""
        self.send_command(leg.command, t_s)
        self._sea.apply(leg, t_s, self.set_sea_state, self._engine_current)

    def extend(self, legs: Sequence[Mapping]) -> list[Leg]:
        """Append legs (mappings as in a mission file) to the mission being run; returns them.

        For scripts that decide the next leg from the results so far (chained runs)."""
        if len(legs) == 0:
            return []
        mission = self.mission.extended(legs)
        if mission.steers:
            raise TwinConfigError('extend: the helm sails the plan it was built with; chain '
                                  'timed legs without a heading only, or write the legs into '
                                  'the mission file')
        new = list(mission.legs[len(self.mission.legs):])
        self._check_seas(new)
        self.mission = mission
        self._schedule = Schedule(mission)
        return new

    def schedule(self) -> list[tuple[int, Leg]]:
        """(n, leg): leg starts before macro step n (which advances from (n-1) dt)."""
        return [(s.first_step, s.leg) for s in self._schedule.slots]

    def before_step(self, n: int, t_s: float) -> None:
        """``engine.run``-style hook: apply a leg when step ``n`` is its first step."""
        leg = self._schedule.starting_at(n)
        if leg is not None:
            self.apply_leg(leg, t_s)

    def leg_steps(self, leg: Leg) -> int:
        return leg_steps(leg, self.dt_s)

    # -- the run --------------------------------------------------------------------------------
    def start(self) -> JacobiLoop:
        """The engine loop with the signals at t = 0 (made by the first ``run_leg``)."""
        if self.loop is None:
            self.loop = JacobiLoop(self.steppers, self.dt_s)
            self._names = sorted(self.loop.signals)
            self._store = RowStore(self._names, self.keep_rows)
            self._store.append(0.0, [self.loop.signals[k] for k in self._names])
        return self.loop

    def run_leg(self, leg: Leg) -> LegRecord:
        """Advance through one leg; returns its record (``complete`` False if it failed).

        A failing stepper (non-finite state) ends the leg and the mission: later calls raise
        RuntimeError. SIGINT / SIGTERM (or a KeyboardInterrupt from a stepper) stop the leg at
        a step boundary; its record is kept (partial), then the interrupt is raised.
        """
        if self.error is not None:
            raise RuntimeError(f'mission stopped: {self.error}; no further legs can run')
        if self._flag is not None:              # inside run(): its flag sees every signal
            record, interrupt = self._advance_leg(leg, self._flag)
        else:
            with InterruptFlag() as flag:
                record, interrupt = self._advance_leg(leg, flag)
                if interrupt is None and flag.is_set():   # after the leg's last step
                    interrupt = flag.exception()
                    self._note_interrupt(interrupt, f' after leg {leg.index + 1}')
        if interrupt is not None:
            raise interrupt
        return record

    def _advance_leg(self, leg: Leg, flag: InterruptFlag):
        loop = self.start()
        wall0 = time.perf_counter()
        n_steps, first = self.leg_steps(leg), loop.n + 1
        take = _LegRows(self.record_every, self._names, self._store, self.keep_rows)
        t0, start_signals = self.t_s, dict(loop.signals)
        label = f'leg {leg.index + 1}/{len(self.mission.legs)} {leg.name}'
        dt, progress = self.dt_s, self.progress
        follow = self.mission.steers        # the helm ends the leg (schedule.LegFollower)
        if follow and int(loop.signals[HELM.leg_index]) != leg.index:
            raise RuntimeError(f'leg {leg.index + 1} ({leg.name!r}) run out of order: the helm '
                               f'is on leg {int(loop.signals[HELM.leg_index]) + 1}')

        def after_step(n: int, signals: dict) -> None:
            take(n, signals, dt)
            if progress is not None and n % PROGRESS_EVERY == 0:
                progress(n * dt, label)

        def after_steps(first: int, times: np.ndarray, values: np.ndarray) -> None:
            take.rows(first, times, values)
            if progress is not None:
                start = -(-first // PROGRESS_EVERY) * PROGRESS_EVERY
                for n in range(start, first + len(times), PROGRESS_EVERY):
                    progress(n * dt, label)

        error = interrupt = None
        try:
            self.apply_leg(leg, t0)
            error = loop.advance_compiled(
                n_steps, self._names, row=after_step, rows=after_steps, stop=flag.is_set,
                until=(HELM.leg_index, float(leg.index)) if follow else None)
        except KeyboardInterrupt as exc:      # from a stepper, or outside the main thread
            interrupt = exc
        interrupt = interrupt or flag.exception()
        ended = follow and loop.signals[HELM.leg_index] != leg.index
        done = error is None and (ended if follow else loop.n == first + n_steps - 1)
        if follow and error is None and interrupt is None and not ended:
            error = (f'internal error (a bug): the helm did not end leg {leg.index + 1} at '
                     f'its time limit ({n_steps} steps)')
        if error is not None:
            self.error = f'{leg.name!r} (leg {leg.index + 1}): {error}'
        elif interrupt is not None:
            self._note_interrupt(interrupt, f' in leg {leg.index + 1} ({leg.name!r})')
        times, rows = take.taken()
        self._wall += time.perf_counter() - wall0
        record = LegRecord(leg=leg, t_start_s=t0, t_end_s=self.t_s, complete=done,
                           start_signals=start_signals, end_signals=dict(loop.signals))
        record.metrics = leg_metrics(record, self._names, times, rows,
                                     settle_s(self.mission, leg),
                                     validity.hull_stepper(self.vessel.steppers), dt_s=dt,
                                     acceptance_radius_m=self._acceptance_m)
        self.records.append(record)
        if progress is not None:
            progress(self.t_s, label)
        return record, interrupt

    def _note_interrupt(self, exc: KeyboardInterrupt, where: str = '') -> None:
        if self.error is None:
            self.error = f'interrupted ({interrupt_name(exc)}) at t={self.t_s:.2f} s{where}'
        self.interrupted, self.interrupt = True, exc

    def run(self) -> MissionResult:
        """All legs in order; stops at the first failed leg or on an interrupt."""
        with InterruptFlag() as flag:
            self._flag = flag
            try:
                for leg in self.mission.legs[len(self.records):]:
                    if flag.is_set():
                        raise flag.exception()
                    if not self.run_leg(leg).complete:
                        break
            except KeyboardInterrupt as exc:
                self._note_interrupt(exc)
            finally:
                self._flag = None
                close = getattr(self.progress, 'close', None)
                if close is not None:
                    close()
            result = self.finish()
            if flag.is_set() and not self.interrupted:     # after the last leg's last step
                self._note_interrupt(flag.exception())
                result = self.finish()
            return result

    def finish(self) -> MissionResult:
        """The result so far: time series, leg records; incomplete unless every leg ran."""
        self.start()
        done = len(self.records) == len(self.mission.legs) and self.error is None
        ts = self._store.timeseries(complete=done, error=self.error)
        return MissionResult(mission=self.mission, timeseries=ts, legs=list(self.records),
                             complete=done, error=self.error, interrupted=self.interrupted,
                             wall_time_s=self._wall, foils=tuple(self.vessel.foils),
                             interrupt=self.interrupt)


def mission_progress(mission: Mission, enabled: bool | None = None) -> ProgressLine:
    """The progress line of a mission run (sim seconds; on a terminal only by default)."""
    return ProgressLine(mission.duration_s, unit='s', what='mission', enabled=enabled)


def run_mission(mission: Mission | str | Path, *, progress: bool | None = None,
                **runner_kwargs) -> MissionResult:
    """Load (if given a path) and run a mission; ``progress`` None: a line on a TTY only."""
    if not isinstance(mission, Mission):
        mission = load_mission(mission)
    return MissionRunner(mission, progress=mission_progress(mission, progress),
                         **runner_kwargs).run()
