"""The helm: heading autopilot, line-of-sight guidance and station keeping (no ROS).

Three layers, each a small piece, driven by ``HelmStepper`` (stepper 'helm'):

* Heading hold: a PID on the heading error psi_d - psi wrapped to (-pi, pi], the derivative on
  the measured yaw rate (no kick when the setpoint jumps), the rudder command limited to the
  rudder's angle and rate limits, and conditional integration as the anti-windup: the integral
  only moves while the command is not clipped, or when moving it takes the command off the
  limit. For the first-order Nomoto model T r' + r = K delta (Fossen 2011, eq. 7.15) the loop
  with delta = kp e + ki int(e) - kd (r - r_ref) is third order (r_ref: the steady turn rate
  the guidance asks, U/R on a station circle, else 0); with the default gains on the 5 m
  vessel (K ~ 0.04 1/s, T ~ 1 s at 0.55 m/s, core/maneuvering.py turn_gains) the dominant pole
  is near -K kp / (1 + K kd) and the response is close to critically damped.

* Guidance: Fossen's lookahead-based line-of-sight law (Fossen 2011, eq. 10.73-10.76, Breivik &
  Fossen 2004): along the segment from waypoint a to b with path angle alpha and signed
  cross-track error e (+ to port of the track), the desired course is
  chi_d = alpha + atan(-e / Delta), Delta the lookahead. The LOS law steers the COURSE OVER
  GROUND: the heading setpoint is chi_d minus the crab angle beta = chi - psi measured from the
  low-passed velocity over ground (``drift_correction``), so a current across the track leaves
  no steady cross-track error. Without the correction the heading loop steers chi_d as a
  heading and a cross current Vc at speed U leaves e = Delta Vc / sqrt(U^2 - Vc^2) (the
  steady state of de/dt = U sin(psi - alpha) + Vc = 0). A waypoint is reached inside its
  acceptance radius; an intermediate one also when the vessel has passed it along the track.

* Station keeping at a point, by ``circle`` (the LOS law on the orbit, a circle of
  ``orbit_fraction`` times the station radius about the point, so that a drift or the turn's
  overshoot stays inside the radius; counter-clockwise: chi_d = theta + pi/2 + atan(e / Delta)
  with theta the bearing from the point and e = d - R_orbit), ``hold`` (thesis 5.6.6: head into
  the waves and let the controller's speed hold set the PTO damping; the speed setpoint comes from
  a proportional loop on the along-wave distance s from the point, u_set = clip(u_drift - k s, 0,
  u_max), where u_drift is the measured current against the waves (the vessel's velocity over
  ground minus through the water, low-passed), and the heading corrects the cross-wave offset by
  the LOS law), or ``auto``: hold while the sea allows it, circle otherwise. The criterion, taken
  when the vessel first reaches the station: hold when the measured current against the waves is
  at least ``auto_min_drift_ratio`` times the speed the vessel makes through the water (low-
  passed; and at least MIN_DRIFT_M_S). The PTO damping only trims the speed between its minimum-
  and maximum-damping values (on the 5 m vessel in its head sea 0.488 and 0.501 m/s in hybrid
  mode, 0.551 m/s with the foils locked), so a smaller drift cannot be balanced: the vessel would
  sail off upwave; in still water it cannot stop at all. Holding, auto turns to circling for the
  rest of the station if the vessel stays outside the station radius for ``auto_patience_s`` (it
  cannot make way against the sea at maximum damping, or cannot slow down enough).
  ``HELM.station_method`` and ``HelmStepper.station_log`` say which method steers.

Outside commands (``HelmStepper.command``: heading, rudder override, goal, station method)
take precedence over the plan while fresh; after ``command_timeout_s`` without one the helm
returns to the plan and counts a fallback. A goal is sailed to by the LOS law from where the
vessel was when it came, and station is kept at it (``station_method``, or the command's); a
station command alone keeps station where the vessel is. While outside commands steer, the plan's
legs keep their time (a leg still ends at its time limit) but do not arrive.

The plan: ``PlanLeg`` entries in order. A timed leg ends after ``max_steps`` steps, exactly as
a mission's schedule; a goto or route leg on arrival at its last waypoint, a station_keep leg
after ``station_steps`` steps once first inside the station radius, any leg at ``max_steps``.
``HELM.leg_index`` at step n is the leg in force from step n + 1, so every stepper that follows
the mission switches at the same step; ``HelmStepper.leg_log`` records (leg, step, reason).

The step is one compiled call, core/helm_kernel.whole_step, over the helm's state array (the
filter, the PID, the leg in force, the outside commands and those taken since the last step,
the station keeping under way), the plan as tables of legs and waypoints, and the logs.
"""
from __future__ import annotations

import math
import operator
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from wavefoil_twin.core import helm_kernel as hk
from wavefoil_twin.core.geodesy import GeoOrigin, enu_from_geodetic
from wavefoil_twin.core.helm_kernel import wrap_angle
from wavefoil_twin.core.signals import HELM, HULL
from wavefoil_twin.core.stepper import load_kernel
from wavefoil_twin.errors import TwinConfigError, is_number, shown

STATION_METHODS = ('circle', 'hold', 'auto')
LEG_KINDS = ('timed', 'goto', 'route', 'station_keep')
# HELM.station_method codes: which method steers now
STATION_CODES = {'none': 0.0, 'circle': 1.0, 'hold': 2.0}
# why a plan leg ended (HelmStepper.leg_log), in helm_kernel's reason codes' order
ARRIVED, KEPT, TIME_LIMIT, DURATION = 'arrived', 'kept', 'time limit', 'duration'
LEG_END_REASONS = (ARRIVED, KEPT, TIME_LIMIT, DURATION)
# the station methods a leg or a command asks, as helm_kernel codes them
_METHOD_CODES = {'circle': hk.CIRCLE, 'hold': hk.HOLD, 'auto': hk.AUTO}
__all__ = ['STATION_METHODS', 'LEG_KINDS', 'LEG_END_REASONS', 'HelmParams', 'PlanLeg',
           'HelmStepper', 'wrap_angle', 'los_course', 'circle_course', 'station_code_name']


def station_code_name(code: float) -> str:
    """The method name a HELM.station_method value stands for."""
    for name, value in STATION_CODES.items():
        if value == code:
            return name
    raise ValueError(f'helm.station_method signal {code!r} is no method code; codes: '
                     f'{STATION_CODES}')


def _positive(key: str, value, *, allow_zero: bool = False) -> None:
    ok = is_number(value, finite=True) and (value >= 0.0 if allow_zero else value > 0.0)
    if not ok:
        raise TwinConfigError(f'helm.{key} must be a finite number {">=" if allow_zero else ">"}'
                              f' 0, got {shown(value)}')


def _method(key: str, value) -> None:
    if value not in STATION_METHODS:
        raise TwinConfigError(f'{key} must be one of {STATION_METHODS}, got {shown(value)}')


@dataclass(frozen=True, kw_only=True)
class HelmParams:
    """Helm settings, SI units (the config's ``helm:`` section; the rudder limits come from
    the ``rudder:`` section, the timeout from ``control.command_timeout_s``)."""

    max_rudder_rad: float                       # the rudder's angle limit
    max_rudder_rate_rad_s: float                # its rate limit
    heading_kp_rad_per_rad: float = 3.0         # rudder per heading error
    heading_ki_per_s: float = 0.03              # rudder per integrated error [rad / (rad s)]
    heading_kd_s: float = 4.0                   # rudder per yaw rate [rad / (rad/s)]
    lookahead_m: float = 25.0                   # LOS lookahead Delta (5 L: a slow vessel)
    acceptance_radius_m: float = 5.0            # a waypoint is reached inside it
    station_radius_m: float = 40.0              # station keeping: circle / hold radius (the
                                                # 5 m vessel turns on 22 m at full rudder)
    station_method: str = 'circle'              # circle | hold | auto
    orbit_fraction: float = 0.8                 # circle: orbit radius / station radius, so a
                                                # drift or a turn's overshoot stays inside
    drift_correction: bool = True               # LOS steers the course over ground
    course_filter_s: float = 20.0               # low-pass of the current and the speed
    max_crab_deg: float = 30.0                  # largest crab angle the correction applies
    hold_kp_m_s_per_m: float = 0.02             # hold: speed setpoint per m upwave offset
    hold_max_speed_m_s: float = 1.0             # hold: largest speed setpoint
    auto_min_drift_ratio: float = 0.8           # auto: hold from this current against the
                                                # waves per speed through the water
    auto_patience_s: float = 120.0              # auto: outside the radius this long -> circle
    waves_from_yaw_rad: float = math.pi         # ENU yaw the waves come from (the config's)
    command_timeout_s: float | None = None      # watchdog (None: outside commands stay)
    origin: GeoOrigin = field(default_factory=GeoOrigin)   # odom's WGS-84 origin

    def __post_init__(self) -> None:
        for key in ('max_rudder_rad', 'max_rudder_rate_rad_s', 'lookahead_m',
                    'acceptance_radius_m', 'station_radius_m', 'course_filter_s',
                    'hold_max_speed_m_s', 'auto_patience_s'):
            _positive(key, getattr(self, key))
        for key in ('heading_kp_rad_per_rad', 'heading_ki_per_s', 'heading_kd_s',
                    'hold_kp_m_s_per_m', 'auto_min_drift_ratio'):
            _positive(key, getattr(self, key), allow_zero=True)
        if not (is_number(self.max_crab_deg, finite=True) and 0.0 <= self.max_crab_deg < 90.0):
            raise TwinConfigError(f'helm.max_crab_deg must be in [0, 90), got '
                                  f'{shown(self.max_crab_deg)}')
        if not (is_number(self.orbit_fraction, finite=True) and 0.1 <= self.orbit_fraction <= 1.0):
            raise TwinConfigError(f'helm.orbit_fraction must be in [0.1, 1], got '
                                  f'{shown(self.orbit_fraction)}')
        if not isinstance(self.drift_correction, bool):
            raise TwinConfigError(f'helm.drift_correction must be true or false, got '
                                  f'{shown(self.drift_correction)}')
        _method('helm.station_method', self.station_method)
        if not is_number(self.waves_from_yaw_rad, finite=True):
            raise TwinConfigError(f'helm: the waves\' direction must be finite, got '
                                  f'{shown(self.waves_from_yaw_rad)}')
        if self.command_timeout_s is not None and not (
                is_number(self.command_timeout_s, finite=True) and self.command_timeout_s > 0):
            raise TwinConfigError(f'control.command_timeout_s must be > 0 s (null: no '
                                  f'watchdog), got {shown(self.command_timeout_s)}')


@dataclass(frozen=True, kw_only=True)
class PlanLeg:
    """One mission leg as the helm sees it (points in ``odom``, ENU, from the start [m])."""

    kind: str                                   # LEG_KINDS
    waypoints_m: tuple[tuple[float, float], ...] = ()
    max_steps: int                              # the leg ends here at the latest
    station_steps: int = 0                      # station_keep: steps kept once inside
    acceptance_radius_m: float | None = None    # None: HelmParams'
    station_radius_m: float | None = None
    station_method: str | None = None
    heading_rad: float | None = None            # timed leg: heading to hold (None: no steering)
    waves_from_yaw_rad: float | None = None     # ENU yaw the leg's waves come from

    def __post_init__(self) -> None:
        if self.kind not in LEG_KINDS:
            raise TwinConfigError(f'plan leg kind must be one of {LEG_KINDS}, got '
                                  f'{shown(self.kind)}')
        if not (isinstance(self.max_steps, int) and self.max_steps >= 1):
            raise TwinConfigError(f'plan leg max_steps must be an integer >= 1, got '
                                  f'{shown(self.max_steps)}')
        if not (isinstance(self.station_steps, int) and self.station_steps >= 0):
            raise TwinConfigError(f'plan leg station_steps must be an integer >= 0, got '
                                  f'{shown(self.station_steps)}')
        need = {'timed': (0, 0), 'goto': (1, 1), 'route': (1, 10 ** 6),
                'station_keep': (1, 1)}[self.kind]
        if not need[0] <= len(self.waypoints_m) <= need[1]:
            raise TwinConfigError(f'plan leg {self.kind}: needs {need[0]}'
                                  f'{"" if need[0] == need[1] else " or more"} waypoints, got '
                                  f'{len(self.waypoints_m)}')
        for p in self.waypoints_m:
            if not (len(p) == 2 and all(is_number(c, finite=True) for c in p)):
                raise TwinConfigError(f'plan leg waypoint must be (east_m, north_m), got '
                                      f'{shown(p)}')
        for key in ('acceptance_radius_m', 'station_radius_m'):
            value = getattr(self, key)
            if value is not None and not (is_number(value, finite=True) and value > 0.0):
                raise TwinConfigError(f'plan leg {key} must be > 0 m, got {shown(value)}')
        if self.station_method is not None:
            _method('plan leg station_method', self.station_method)
        for key in ('heading_rad', 'waves_from_yaw_rad'):
            value = getattr(self, key)
            if value is not None and not is_number(value, finite=True):
                raise TwinConfigError(f'plan leg {key} must be finite, got {shown(value)}')


def los_course(pos: tuple[float, float], a: tuple[float, float], b: tuple[float, float],
               lookahead_m: float) -> tuple[float, float, float, float]:
    """Fossen's lookahead LOS on the segment a -> b (helm_kernel.los_course, points as
    (east, north) [m]).

    Returns
    -------
    (chi_d [rad], cross-track e [m, + to port of a -> b], along-track s [m from a],
    segment length [m]). A degenerate segment (a == b), or a vessel beyond b, steers
    straight at b.
    """
    return hk.los_course(pos[0], pos[1], a[0], a[1], b[0], b[1], lookahead_m)


def circle_course(pos: tuple[float, float], centre: tuple[float, float], radius_m: float,
                  lookahead_m: float) -> tuple[float, float]:
    """LOS on the circle of ``radius_m`` about ``centre``, counter-clockwise
    (helm_kernel.circle_course).

    Returns (chi_d [rad], radial error d - R [m, + outside]).
    """
    return hk.circle_course(pos[0], pos[1], centre[0], centre[1], radius_m, lookahead_m)


@dataclass(frozen=True)
class _Outside:
    """The outside commands in force (None: none of that kind), as ``HelmStepper.outside``
    reads them from the helm's state."""

    heading_rad: float | None = None
    rudder_angle_rad: float | None = None
    goal_m: tuple[float, float] | None = None
    goal_from_m: tuple[float, float] | None = None      # where the vessel was when it came
    station_method: str | None = None
    station_point_m: tuple[float, float] | None = None  # 'here' of a station command
    since_steps: int = 0                                 # steps since the last command


def _nan_as_none(value: float) -> float | None:
    return None if value != value else float(value)


def _point(state, east: int, flag: int | None = None) -> tuple[float, float] | None:
    """The point (east, north) [m] at ``state[east]``, ``state[east + 1]``; None when
    ``state[flag]`` is 0 (without a flag: when the point is NaN)."""
    unset = state[east] != state[east] if flag is None else state[flag] == 0.0
    return None if unset else (float(state[east]), float(state[east + 1]))


def _plan_tables(plan: Sequence[PlanLeg], p: HelmParams) -> tuple[np.ndarray, np.ndarray]:
    """The plan as helm_kernel's tables: legs (helm_kernel.LEG_COLUMNS), waypoints (east,
    north) [m]; a leg's missing radii, method and waves are the params'."""
    legs = np.zeros((len(plan), hk.LEG_COLUMNS))
    points = [pt for leg in plan for pt in leg.waypoints_m]
    waypoints = np.array(points, dtype=float).reshape(len(points), 2)
    first = 0
    for row, leg in zip(legs, plan):
        row[hk.LEG_KIND] = LEG_KINDS.index(leg.kind)
        row[hk.LEG_MAX_STEPS] = leg.max_steps
        row[hk.LEG_KEEP_STEPS] = max(leg.station_steps, 1)
        row[hk.LEG_ACCEPTANCE_M] = leg.acceptance_radius_m or p.acceptance_radius_m
        row[hk.LEG_RADIUS_M] = leg.station_radius_m or p.station_radius_m
        row[hk.LEG_METHOD] = _METHOD_CODES[leg.station_method or p.station_method]
        row[hk.LEG_HEADING] = math.nan if leg.heading_rad is None else leg.heading_rad
        row[hk.LEG_WAVES_FROM] = (leg.waves_from_yaw_rad if leg.waves_from_yaw_rad is not None
                                  else p.waves_from_yaw_rad)
        row[hk.LEG_FIRST_POINT], row[hk.LEG_POINTS] = first, len(leg.waypoints_m)
        first += len(leg.waypoints_m)
    return legs, waypoints


def _constants(p: HelmParams) -> np.ndarray:
    """helm_kernel's constants (CONSTANTS_SIZE floats) of ``p``."""
    k = np.zeros(hk.CONSTANTS_SIZE)
    k[hk.KP], k[hk.KI], k[hk.KD] = (p.heading_kp_rad_per_rad, p.heading_ki_per_s,
                                    p.heading_kd_s)
    k[hk.MAX_RUDDER], k[hk.MAX_RUDDER_RATE] = p.max_rudder_rad, p.max_rudder_rate_rad_s
    k[hk.LOOKAHEAD] = p.lookahead_m
    k[hk.STATION_RADIUS] = p.station_radius_m
    k[hk.STATION_METHOD_ASKED] = _METHOD_CODES[p.station_method]
    k[hk.ORBIT_FRACTION] = p.orbit_fraction
    k[hk.DRIFT_CORRECTION] = 1.0 if p.drift_correction else 0.0
    k[hk.COURSE_FILTER_S] = p.course_filter_s
    k[hk.MAX_CRAB] = math.radians(p.max_crab_deg)
    k[hk.HOLD_KP], k[hk.HOLD_MAX_SPEED] = p.hold_kp_m_s_per_m, p.hold_max_speed_m_s
    k[hk.AUTO_RATIO], k[hk.AUTO_PATIENCE_S] = p.auto_min_drift_ratio, p.auto_patience_s
    k[hk.WAVES_FROM] = p.waves_from_yaw_rad
    k[hk.WATCHDOG] = 0.0 if p.command_timeout_s is None else 1.0
    k[hk.COMMAND_TIMEOUT_S] = 0.0 if p.command_timeout_s is None else p.command_timeout_s
    return k


# the output signals, looked up once
(_RUDDER, _HEADING, _SPEED, _CROSS, _DISTANCE, _LEG, _OUTSIDE, _FALLBACKS, _METHOD) = (
    HELM.rudder_angle_rad, HELM.heading_setpoint_rad, HELM.speed_setpoint_m_s,
    HELM.cross_track_m, HELM.distance_to_target_m, HELM.leg_index, HELM.outside_command,
    HELM.fallbacks, HELM.station_method)


class HelmStepper:
    """Stepper 'helm': follows a plan of legs and outside commands; outputs the HELM signals.

    The step is the compiled core/helm_kernel.whole_step over the helm's state array, the
    plan's tables and the logs; ``command`` writes the state between steps.

    Parameters
    ----------
    params : HelmParams
    plan : sequence of PlanLeg
        The mission's legs in order (empty: only outside commands steer).
    dt_s : float
        The macro step [s] (the watchdog and the auto patience count steps).
    """

    name = 'helm'
    input_signals = (HULL.east_m, HULL.north_m, HULL.yaw_rad, HULL.yaw_rate_rad_s,
                     HULL.velocity_east_m_s, HULL.velocity_north_m_s, HULL.surge_speed_m_s,
                     HULL.sway_speed_m_s)
    output_signals = (_RUDDER, _HEADING, _SPEED, _CROSS, _DISTANCE, _LEG, _OUTSIDE,
                      _FALLBACKS, _METHOD)
    optional_signals = (HELM.rudder_angle_rad, HELM.heading_setpoint_rad,
                        HELM.speed_setpoint_m_s, HELM.cross_track_m, HELM.distance_to_target_m)

    def __init__(self, params: HelmParams, plan: Sequence[PlanLeg] = (), *, dt_s: float):
        if not (is_number(dt_s, finite=True) and dt_s > 0.0):
            raise TwinConfigError(f'helm: dt_s must be > 0 s, got {shown(dt_s)}')
        self.p = params
        self._plan = tuple(plan)
        for leg in self._plan:
            if not isinstance(leg, PlanLeg):
                raise TwinConfigError(f'helm: a plan holds PlanLeg entries, got {shown(leg)}')
        s = self._state = np.zeros(hk.STATE_SIZE)
        s[hk.DT] = dt_s
        s[hk.STATION_KEY] = math.nan                 # no stretch of station keeping yet
        s[hk.STATION_METHOD] = s[hk.STATION_STEERING] = hk.CIRCLE
        for i in (hk.OUT_HEADING, hk.OUT_RUDDER, hk.OUT_GOAL_E, hk.OUT_GOAL_N):
            s[i] = math.nan
        hk.clear_new_commands(s)
        self._legs, self._waypoints = _plan_tables(self._plan, params)
        self._leg_log = np.zeros((len(self._plan), 3))
        self._station_log = np.zeros((0, 3))
        self._constants = _constants(params)
        self._make_room_in_station_log()
        self._pick_inputs = operator.itemgetter(*self.input_signals)
        self._inputs = np.zeros(len(self.input_signals))
        self._outputs = np.zeros(len(self.output_signals))
        load_kernel(hk.whole_step, self._args, len(self.input_signals), len(self.output_signals))

    def _make_room_in_station_log(self) -> None:
        """Grow the station log to hold what can come before Python's next command: two rows
        (the method picked, auto's turn to circle) for the stretch under way, an outside
        command's, the leg's after a fallback and every leg still to come."""
        s = self._state
        rows = int(s[hk.STATION_LOG_ROWS])
        need = rows + 2 * (3 + len(self._plan) - int(s[hk.LEG]))
        if need > self._station_log.shape[0]:
            grown = np.zeros((max(need, 2 * self._station_log.shape[0]), 3))
            grown[:rows] = self._station_log[:rows]
            self._station_log = grown
        self._args = (s, self._legs, self._waypoints, self._leg_log, self._station_log,
                      self._constants)

    # -- what others read ---------------------------------------------------------------------
    @property
    def plan(self) -> tuple[PlanLeg, ...]:
        """The legs in order."""
        return self._plan

    @property
    def dt_s(self) -> float:
        """The step the watchdog and auto patience count [s] (the last step's)."""
        return float(self._state[hk.DT])

    @property
    def leg(self) -> int:
        """The leg in force (len(plan): the plan is done)."""
        return int(self._state[hk.LEG])

    @property
    def leg_steps(self) -> int:
        """Steps done in the leg in force."""
        return int(self._state[hk.LEG_STEPS])

    @property
    def leg_start_m(self) -> tuple[float, float] | None:
        """Where the vessel was (east, north) [m] at the leg's first step (None: before it)."""
        return _point(self._state, hk.LEG_START_E, hk.LEG_START_SET)

    @property
    def waypoint(self) -> int:
        """The active waypoint of a route."""
        return int(self._state[hk.WAYPOINT])

    @property
    def fallbacks(self) -> int:
        """Times the watchdog returned to the plan."""
        return int(self._state[hk.FALLBACKS])

    @property
    def integral(self) -> float:
        """The heading loop's integral term [rad of rudder]."""
        return float(self._state[hk.INTEGRAL])

    @property
    def leg_log(self) -> list[tuple[int, int, str]]:
        """(leg, step, reason) of every leg ended so far (ARRIVED, KEPT, ...)."""
        rows = self._leg_log[:int(self._state[hk.LEG_LOG_ROWS])].tolist()
        return [(int(leg), int(n), LEG_END_REASONS[int(why)]) for leg, n, why in rows]

    @property
    def station_log(self) -> list[tuple[int, int, str]]:
        """(leg or -1 for an outside command's station, step, method) of every method picked
        to keep station with."""
        rows = self._station_log[:int(self._state[hk.STATION_LOG_ROWS])].tolist()
        return [(int(leg), int(n), station_code_name(code)) for leg, n, code in rows]

    @property
    def outside(self) -> _Outside:
        """The outside commands in force."""
        s = self._state
        method = s[hk.OUT_METHOD]
        return _Outside(heading_rad=_nan_as_none(s[hk.OUT_HEADING]),
                       rudder_angle_rad=_nan_as_none(s[hk.OUT_RUDDER]),
                       goal_m=_point(s, hk.OUT_GOAL_E),
                       goal_from_m=_point(s, hk.OUT_FROM_E, hk.OUT_FROM_SET),
                       station_method=STATION_METHODS[int(method) - 1] if method else None,
                       station_point_m=_point(s, hk.OUT_POINT_E, hk.OUT_POINT_SET),
                       since_steps=int(s[hk.OUT_SINCE]))

    # -- outside commands ---------------------------------------------------------------
    def command(self, **commands) -> None:
        """Take outside commands (``checked_command``'s keywords); they apply from the next
        step. Invalid ones raise and change nothing. A heading or goal replaces a rudder
        override and the other way round."""
        new = self.checked_command(**commands)
        if not new:
            return
        s = self._state
        if 'heading_rad' in new:
            s[hk.NEW_HEADING] = new['heading_rad']
        if 'rudder_angle_rad' in new:
            s[hk.NEW_RUDDER] = new['rudder_angle_rad']
        if 'goal_m' in new:
            s[hk.NEW_GOAL_E], s[hk.NEW_GOAL_N] = new['goal_m']
        if 'station_method' in new:
            s[hk.NEW_METHOD] = _METHOD_CODES[new['station_method']]
        s[hk.NEW_ANY] = 1.0
        self._make_room_in_station_log()


    def checked_command(self, *, heading_rad: float | None = None,
                        rudder_angle_rad: float | None = None,
                        goal_m: tuple[float, float] | None = None,
                        goal_fix_deg: tuple[float, float] | None = None,
                        station_method: str | None = None) -> dict:
        """The outside commands given, checked (TwinConfigError naming the bad one) and in
        the helm's units, as a dict; nothing changes.

        ``heading_rad`` is an ENU yaw, ``rudder_angle_rad`` an override of the steering,
        ``goal_m`` is (east, north) in odom [m]; ``goal_fix_deg`` the same goal as WGS-84
        (latitude, longitude) [deg], converted about ``HelmParams.origin``.
        """
        if goal_fix_deg is not None:
            try:
                lat, lon = (float(goal_fix_deg[0]), float(goal_fix_deg[1]))
            except (TypeError, ValueError, IndexError):
                raise TwinConfigError(f'goal fix command must be (latitude_deg, '
                                      f'longitude_deg), got {shown(goal_fix_deg)}') from None
            east, north, _ = enu_from_geodetic(self.p.origin, lat, lon)
            goal_m = (east, north)
        if heading_rad is not None and not is_number(heading_rad, finite=True):
            raise TwinConfigError(f'heading command must be a finite yaw [rad], got '
                                  f'{shown(heading_rad)}')
        if rudder_angle_rad is not None and not (
                is_number(rudder_angle_rad, finite=True)
                and abs(rudder_angle_rad) <= 0.5 * math.pi):
            raise TwinConfigError(f'rudder angle command must be in [-90, 90] deg, got '
                                  f'{shown(rudder_angle_rad)} rad')
        if goal_m is not None:
            try:
                goal_m = (float(goal_m[0]), float(goal_m[1]))
            except (TypeError, ValueError, IndexError):
                raise TwinConfigError(f'goal command must be (east_m, north_m), got '
                                      f'{shown(goal_m)}') from None
            if not all(math.isfinite(c) for c in goal_m):
                raise TwinConfigError(f'goal command must be finite, got {shown(goal_m)}')
        if station_method is not None:
            _method('station keeping command', station_method)
        return {k: v for k, v in (('heading_rad', heading_rad),
                                  ('rudder_angle_rad', rudder_angle_rad), ('goal_m', goal_m),
                                  ('station_method', station_method)) if v is not None}

    # -- the stepper ---------------------------------------------------------------------------
    def initial_outputs(self) -> dict[str, float]:
        nan = math.nan
        return {HELM.rudder_angle_rad: nan, HELM.heading_setpoint_rad: nan,
                HELM.speed_setpoint_m_s: nan, HELM.cross_track_m: nan,
                HELM.distance_to_target_m: nan, HELM.leg_index: 0.0,
                HELM.outside_command: 0.0, HELM.fallbacks: 0.0,
                HELM.station_method: STATION_CODES['none']}

    def compiled_step(self) -> tuple[str, tuple] | None:
        """``('helm', args)`` for helm_kernel.whole_step (core/stepper.py): the helm has no
        Python-only step."""
        return 'helm', self._args

    def step(self, t_s: float, dt_s: float, inputs) -> dict[str, float]:
        """Advance from ``t_s`` to ``t_s + dt_s`` [s] with ``inputs`` held: whole_step."""
        self._inputs[:] = self._pick_inputs(inputs)
        hk.whole_step(t_s, dt_s, self._inputs, self._outputs, self._args)
        rudder, heading, speed, cross, distance, leg, outside, fallbacks, method = \
            self._outputs.tolist()
        return {_RUDDER: rudder, _HEADING: heading, _SPEED: speed, _CROSS: cross,
                _DISTANCE: distance, _LEG: leg, _OUTSIDE: outside, _FALLBACKS: fallbacks,
                _METHOD: method}
