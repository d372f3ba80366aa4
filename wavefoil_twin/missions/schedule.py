"""A mission's schedule on the macro-step grid, the one both backends (engine, node graph) run.

Leg i starts before macro step ``first_step`` (the step that advances from (first_step - 1) dt)
and lasts ``n_steps`` = round(duration_s / dt_s) steps (at least one). At a leg's first step the
controller takes the leg's command and, when the leg's sea differs from the one in force, the
sea-aware steppers (wave source, hull) cross-fade to it over ``sea_transition_s`` (at t = 0 the
first sea is in force at once). A leg's averages ("settled") start ``settle_s`` into it: the
leg's own ``settle_s``, else the mission's, else 20 s x sqrt(hull.scale) (the Froude-scaled
20 s a tank-scale vessel needs), and never more than half the leg.

A mission with a helm (a goto, route or station_keep leg, or a heading) runs the same legs, but
the helm decides when each ends (on arrival, or at its time limit ``n_steps``): its output
HELM.leg_index after step n is the leg in force from step n + 1, and every stepper that follows
the mission switches when it changes (``LegFollower``). The slots are then the longest
schedule; the legs as run are read back from the recorded HELM.leg_index (``leg_windows``).
Timed legs end on the same steps either way.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from wavefoil_twin.core.helm import PlanLeg
from wavefoil_twin.core.signals import HELM
from wavefoil_twin.core.waves import SeaState
from wavefoil_twin.missions.legs import waves_from_yaw_rad
from wavefoil_twin.missions.spec import Leg, Mission
from wavefoil_twin.sim.model import current_m_s

DEFAULT_SETTLE_S = 20.0          # at model scale; x sqrt(hull.scale)


def leg_steps(leg: Leg, dt_s: float) -> int:
    """Macro steps of a leg: round(duration / dt), at least one."""
    return max(1, int(round(leg.duration_s / dt_s)))


def settle_s(mission: Mission, leg: Leg) -> float:
    """When the leg's averages start, from its start [s] (see the module docstring)."""
    settle = leg.settle_s if leg.settle_s is not None else mission.settle_s
    if settle is None:
        scale = dict(mission.vessel_cfg.get('hull') or {}).get('scale', 1.0)
        settle = DEFAULT_SETTLE_S * math.sqrt(scale)
    return min(float(settle), 0.5 * leg.duration_s)


@dataclass(frozen=True)
class Slot:
    """One leg on the step grid: steps first_step .. first_step + n_steps - 1."""

    leg: Leg
    first_step: int
    n_steps: int
    dt_s: float
    settle_s: float

    @property
    def t_start_s(self) -> float:
        return (self.first_step - 1) * self.dt_s

    @property
    def t_end_s(self) -> float:
        return (self.first_step - 1 + self.n_steps) * self.dt_s


class Schedule:
    """Every leg's slot, in order."""

    def __init__(self, mission: Mission):
        self.mission = mission
        self.slots: list[Slot] = []
        n = 1
        for leg in mission.legs:
            steps = leg_steps(leg, mission.dt_s)
            self.slots.append(Slot(leg, n, steps, mission.dt_s, settle_s(mission, leg)))
            n += steps
        self._by_start = {s.first_step: s.leg for s in self.slots}

    def starting_at(self, n: int) -> Leg | None:
        """The leg whose first step is ``n``, if any."""
        return self._by_start.get(n)

    @property
    def n_steps(self) -> int:
        return sum(s.n_steps for s in self.slots)


def helm_plan(mission: Mission) -> list[PlanLeg]:
    """The mission's legs as the helm's plan (core/helm.py): points, radii, the step limits
    of the schedule and the direction each leg's waves come from."""
    plan = []
    for leg in mission.legs:
        nav = leg.navigation
        plan.append(PlanLeg(
            kind=nav.kind, waypoints_m=nav.waypoints_m, max_steps=leg_steps(leg, mission.dt_s),
            station_steps=int(round(nav.station_duration_s / mission.dt_s)),
            acceptance_radius_m=nav.acceptance_radius_m, station_radius_m=nav.station_radius_m,
            station_method=nav.station_method, heading_rad=nav.heading_rad,
            waves_from_yaw_rad=waves_from_yaw_rad(leg.sea)))
    return plan


class LegFollower:
    """The leg to switch to before each step, for a stepper that follows the mission: by the
    schedule's steps, or (``mission.steers``) when the helm's HELM.leg_index changes."""

    def __init__(self, mission: Mission):
        self.schedule = Schedule(mission)
        self.legs = mission.legs
        self.follows_helm = mission.steers
        self.current = -1

    def switch_at(self, n: int, inputs: Mapping[str, float]) -> Leg | None:
        """The leg that starts at step ``n`` (``inputs``: the signals of step n - 1), if any;
        None also once the helm has ended the last leg."""
        if not self.follows_helm:
            return self.schedule.starting_at(n)
        i = int(inputs[HELM.leg_index])
        if i == self.current or not 0 <= i < len(self.legs):
            return None
        self.current = i
        return self.legs[i]


def leg_windows(mission: Mission, t_s: np.ndarray,
                leg_index: np.ndarray | None) -> list[tuple[Leg, float, float, bool]]:
    """(leg, start [s], end [s], ended) of each leg a recorded run reached, from a series of
    every step (``leg_index``: its HELM.leg_index column, None for a mission without a helm);
    a leg the run stopped in ends at the last sample, not ``ended``."""
    out = []
    if t_s.size == 0:
        return out
    if leg_index is None:
        for slot in Schedule(mission).slots:
            if t_s[-1] < slot.t_start_s + 0.5 * mission.dt_s:
                break
            done = bool(t_s[-1] >= slot.t_end_s - 1e-9)
            out.append((slot.leg, slot.t_start_s, min(slot.t_end_s, float(t_s[-1])), done))
            if not done:
                break
        return out
    idx = np.rint(leg_index).astype(int)
    for leg in mission.legs:
        starts = np.flatnonzero(idx >= leg.index)
        if leg.index > 0 and (starts.size == 0 or starts[0] == t_s.size - 1):
            break                           # the run ended before this leg's first step
        t0 = 0.0 if leg.index == 0 else float(t_s[starts[0]])
        ends = np.flatnonzero(idx > leg.index)
        done = bool(ends.size)
        out.append((leg, t0, float(t_s[ends[0]]) if done else float(t_s[-1]), done))
        if not done:
            break
    return out


SetSeaState = Callable[[SeaState, float, float], None]
SetCurrent = Callable[[tuple[float, float], float], None]


class SeaSwitch:
    """The sea state and the current in force, switched only when a leg's differ (the sea
    cross-faded, the current at once: the position over ground stays continuous)."""

    def __init__(self, mission: Mission):
        self._spec = mission.legs[0].sea_spec
        self._current = mission.legs[0].current_spec
        self._transition_s = mission.sea_transition_s

    def apply(self, leg: Leg, t_s: float, set_sea_state: SetSeaState,
              set_current: SetCurrent | None = None) -> None:
        """Call ``set_sea_state(sea, t_s, transition_s)`` if ``leg``'s sea is a new one, and
        ``set_current((east, north) [m/s], t_s)`` if its current is."""
        if leg.sea_spec != self._spec:          # a seeded spec always gives the same sea
            set_sea_state(leg.sea, t_s, self._transition_s if t_s > 0 else 0.0)
            self._spec = leg.sea_spec
        if leg.current_spec != self._current and set_current is not None:
            set_current(current_m_s({'current': leg.current_spec}), t_s)
        self._current = leg.current_spec
