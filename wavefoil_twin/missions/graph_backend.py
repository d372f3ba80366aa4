"""Missions through the ROS 2 node graph.

Each node builds its stepper from the mission file (``mission_steppers`` is the graph's model
factory), and the stepper carries the mission's schedule (``wavefoil_twin.missions.schedule``,
the engine runner's): at a leg's first step the control stepper takes the leg's command and the
sea-aware steppers (wave source, hull) cross-fade to the leg's sea state. The schedule is part
of the model, not a message, so the lockstep graph stays deterministic and reproduces the engine.
In a mission with a helm the legs switch when the helm's HELM.leg_index (a topic like any other
signal) changes, on the same step as in the engine; the legs as run are read back from the
recorded leg index. The graph runs every leg to its time limit (the clock's duration is fixed
when it starts); the steps after the helm ended the last leg are not part of the result.
"""
from __future__ import annotations

import signal
import time
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from wavefoil_twin.core.signals import HELM
from wavefoil_twin.errors import Interrupted, InterruptFlag
from wavefoil_twin.missions.report import leg_metrics
from wavefoil_twin.missions.runner import LegRecord, MissionResult, mission_vessel
from wavefoil_twin.missions.schedule import (
    LegFollower,
    Schedule,
    SeaSwitch,
    leg_windows,
    settle_s,
)
from wavefoil_twin.missions.spec import Mission, load_mission
from wavefoil_twin.missions.track import acceptance_radius_m
from wavefoil_twin.sim import validity
from wavefoil_twin.sim.engine import TimeSeries
from wavefoil_twin.sim.metrics import foil_ids

MODEL = 'wavefoil_twin.missions.graph_backend:mission_steppers'


class ScheduledStepper:
    """A stepper that applies the mission's legs to itself at each leg's first step (the
    schedule's, or when the helm's HELM.leg_index changes: ``schedule.LegFollower``)."""

    def __init__(self, inner, mission: Mission):
        self._inner = inner
        self._follower = LegFollower(mission)
        self._sea = SeaSwitch(mission)
        self._is_control = inner.name == 'control'
        if self._follower.follows_helm and HELM.leg_index not in inner.input_signals:
            self.input_signals = tuple(inner.input_signals) + (HELM.leg_index,)

    def __getattr__(self, name):
        return getattr(self._inner, name)

    def compiled_step(self) -> None:
        """None: the legs switch in ``step``, which the engine's compiled path would skip."""
        return None

    def initial_outputs(self) -> dict[str, float]:
        return self._inner.initial_outputs()

    def step(self, t_s: float, dt_s: float, inputs: Mapping[str, float]) -> dict[str, float]:
        leg = self._follower.switch_at(int(round(t_s / dt_s)) + 1, inputs)
        if leg is not None:
            if self._is_control:
                self._inner.command(**leg.command.kwargs())
            else:
                self._sea.apply(leg, t_s, self._inner.set_sea_state,
                                getattr(self._inner, 'set_current', None))
        return self._inner.step(t_s, dt_s, inputs)


def model_config(mission_file: str, overrides: Sequence[str] = ()) -> dict:
    """The vessel config the mission starts from (node physics parameters default to it)."""
    return load_mission(mission_file, list(overrides)).start_config()


def mission_steppers(mission_file: str, overrides: Sequence[str] = ()) -> list:
    """The graph's model factory: the mission's vessel with the leg schedule built in."""
    mission = load_mission(mission_file, list(overrides))
    steppers = mission_vessel(mission).steppers
    return [ScheduledStepper(s, mission)
            if s.name == 'control' or hasattr(s, 'set_sea_state') else s for s in steppers]


def result_from_timeseries(mission: Mission, ts: TimeSeries, *, wall_s: float,
                           error: str | None,
                           interrupt: KeyboardInterrupt | None = None) -> MissionResult:
    """Leg records and metrics from a whole-mission time series (the graph's bag), on the
    schedule the engine runs."""
    names, rows, t = ts.names, ts.values, ts.t_s
    steppers = mission_vessel(mission).steppers
    hull = validity.hull_stepper(steppers)
    acceptance = acceptance_radius_m(steppers)
    follow = mission.steers and HELM.leg_index in ts
    records = []
    for leg, t0, t1, done in leg_windows(mission, t, ts[HELM.leg_index] if follow else None):
        sel = (t > t0 + 1e-9) & (t <= t1 + 1e-9)
        i0 = int(np.searchsorted(t, t0 - 1e-9))
        rec = LegRecord(leg=leg, t_start_s=t0, t_end_s=t1, complete=done,
                        start_signals=dict(zip(names, rows[i0])),
                        end_signals=dict(zip(names, rows[sel][-1] if sel.any() else rows[i0])))
        rec.metrics = leg_metrics(rec, names, t[sel], rows[sel], settle_s(mission, leg), hull,
                                  dt_s=mission.dt_s, acceptance_radius_m=acceptance)
        records.append(rec)
    complete = bool(error is None and len(records) == len(mission.legs) and records[-1].complete)
    if records and records[-1].complete and len(records) == len(mission.legs):
        keep = t <= records[-1].t_end_s + 1e-9      # the steps after the mission's end
        t, rows = t[keep], rows[keep]
    series = TimeSeries(list(names), t, rows, complete=complete, error=error)
    vessel_foils = tuple(foil_ids(series))
    return MissionResult(mission=mission, timeseries=series, legs=records, complete=complete,
                         error=error, interrupted=interrupt is not None, wall_time_s=wall_s,
                         foils=vessel_foils, backend='graph', interrupt=interrupt)


def _graph_interrupt(flag: InterruptFlag, signal_name: str | None) -> KeyboardInterrupt | None:
    """The signal that ended the run: caught here, or by the graph's own handlers (the graph
    summary's ``interrupted``, the signal's name)."""
    if flag.is_set():
        return flag.exception()
    if signal_name:
        return Interrupted(signal.Signals[signal_name])
    return None


def run_mission_graph(mission_file: str | Path, overrides: Sequence[str] = (), *,
                      out_dir: Path, layout: str = 'processes', **graph_kwargs) -> tuple:
    """Run a mission through the lockstep node graph, recording ``out_dir/bag``.

    Returns (MissionResult, graph summary). The mission file is validated before any node
    starts; a run that fails or is interrupted part-way still leaves the bag and the legs run.
    """
    from wavefoil_twin.ros.graph.launcher import run_graph
    mission = load_mission(mission_file, list(overrides))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    with InterruptFlag() as flag:
        summary = run_graph(str(mission.source), list(overrides), layout=layout, model=MODEL,
                            duration_s=Schedule(mission).n_steps * mission.dt_s,
                            dt_s=mission.dt_s,
                            bag_dir=out_dir / 'bag', run_name=mission.name, stop=flag.event,
                            start_time=mission.start_time, **graph_kwargs)
        ts = summary.pop('timeseries', None)
        if ts is None:
            ts = TimeSeries([], np.zeros(0), np.zeros((0, 0)), complete=False,
                            error=summary.get('error'))
        interrupt = _graph_interrupt(flag, summary.get('interrupted'))
        if flag.is_set():           # the graph saw only its stop event
            summary['error'] = f'interrupted by {signal.Signals(flag.signum).name}'
        result = result_from_timeseries(mission, ts, wall_s=time.monotonic() - t0,
                                        error=summary.get('error'), interrupt=interrupt)
        result.graph_failed = bool(summary.get('error') and interrupt is None
                                   and not summary.get('non_finite'))
    return result, summary
