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
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

from wavefoil_twin.core.geodesy import GeoOrigin, enu_from_geodetic
from wavefoil_twin.core.signals import HELM, HULL
from wavefoil_twin.errors import TwinConfigError, is_number, shown

STATION_METHODS = ('circle', 'hold', 'auto')
LEG_KINDS = ('timed', 'goto', 'route', 'station_keep')
# HELM.station_method codes: which method steers now
STATION_CODES = {'none': 0.0, 'circle': 1.0, 'hold': 2.0}
# why a plan leg ended (HelmStepper.leg_log)
ARRIVED, KEPT, TIME_LIMIT, DURATION = 'arrived', 'kept', 'time limit', 'duration'
TWO_PI = 2.0 * math.pi
MIN_DRIFT_M_S = 0.05        # auto: no hold against a drift below this [m/s]
__all__ = ['STATION_METHODS', 'LEG_KINDS', 'HelmParams', 'PlanLeg', 'HeadingPid',
           'HelmStepper', 'wrap_angle', 'los_course', 'circle_course', 'station_code_name']


def wrap_angle(angle_rad: float) -> float:
    """An angle [rad] wrapped to (-pi, pi]."""
    a = math.fmod(angle_rad, TWO_PI)
    if a > math.pi:
        a -= TWO_PI
    elif a <= -math.pi:
        a += TWO_PI
    return a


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


class HeadingPid:
    """Heading hold: PID on the wrapped error, derivative on the measured yaw rate, angle and
    rate limited, conditional integration (anti-windup)."""

    def __init__(self, p: HelmParams):
        self.p = p
        self.integral = 0.0              # the integral term [rad of rudder]
        self.command = 0.0               # the last rudder command [rad]

    def reset(self, command_rad: float) -> None:
        """Start afresh from a rudder at ``command_rad`` (after an override or no steering)."""
        self.integral = 0.0
        self.command = command_rad

    def rudder(self, error_rad: float, yaw_rate_rad_s: float, dt_s: float,
               rate_ref_rad_s: float = 0.0) -> float:
        """The rudder command [rad] for heading error ``error_rad`` (already wrapped), the
        measured yaw rate and the setpoint's own steady rate ``rate_ref_rad_s`` (a turn the
        guidance asks for, U/R on a station circle; 0 on a heading or a straight track)."""
        p = self.p
        base = (p.heading_kp_rad_per_rad * error_rad
                - p.heading_kd_s * (yaw_rate_rad_s - rate_ref_rad_s))
        proposal = self.integral + p.heading_ki_per_s * error_rad * dt_s
        unclipped = base + proposal
        limit = p.max_rudder_rad
        clipped = min(max(unclipped, -limit), limit)
        # integrate only while the angle limit does not clip, or when the integration takes
        # the command back (the rate limit is left out: the wave-frequency part of the yaw
        # rate meets it briefly all the time, and would stop the integral for good)
        if clipped == unclipped or (proposal - self.integral) * (unclipped - clipped) < 0.0:
            self.integral = proposal
        self.command = self._limit(base + self.integral, dt_s)
        return self.command

    def _limit(self, wanted: float, dt_s: float) -> float:
        p = self.p
        target = min(max(wanted, -p.max_rudder_rad), p.max_rudder_rad)
        step = p.max_rudder_rate_rad_s * dt_s
        return self.command + min(max(target - self.command, -step), step)

    def hold(self, command_rad: float, dt_s: float) -> float:
        """Follow an override ``command_rad`` within the limits; the integral rests."""
        self.command = self._limit(command_rad, dt_s)
        return self.command


def los_course(pos: tuple[float, float], a: tuple[float, float], b: tuple[float, float],
               lookahead_m: float) -> tuple[float, float, float, float]:
    """Fossen's lookahead LOS on the segment a -> b.

    Returns
    -------
    (chi_d [rad], cross-track e [m, + to port of a -> b], along-track s [m from a],
    segment length [m]). A degenerate segment (a == b), or a vessel beyond b, steers
    straight at b.
    """
    dx, dy = b[0] - a[0], b[1] - a[1]
    length = math.hypot(dx, dy)
    if length < 1e-9:
        return math.atan2(b[1] - pos[1], b[0] - pos[0]), 0.0, 0.0, 0.0
    alpha = math.atan2(dy, dx)
    c, s = dx / length, dy / length
    rx, ry = pos[0] - a[0], pos[1] - a[1]
    along = rx * c + ry * s
    cross = -rx * s + ry * c
    if along > length:              # beyond b (missed it): turn back to it, not along the line
        return math.atan2(b[1] - pos[1], b[0] - pos[0]), cross, along, length
    return wrap_angle(alpha + math.atan2(-cross, lookahead_m)), cross, along, length


def circle_course(pos: tuple[float, float], centre: tuple[float, float], radius_m: float,
                  lookahead_m: float) -> tuple[float, float]:
    """LOS on the circle of ``radius_m`` about ``centre``, counter-clockwise.

    Returns (chi_d [rad], radial error d - R [m, + outside]).
    """
    rx, ry = pos[0] - centre[0], pos[1] - centre[1]
    theta = math.atan2(ry, rx)
    error = math.hypot(rx, ry) - radius_m
    return wrap_angle(theta + 0.5 * math.pi + math.atan2(error, lookahead_m)), error


@dataclass
class _Target:
    """What the helm steers by in a step: a heading, a path, a station or a rudder."""

    heading_rad: float | None = None
    rudder_rad: float | None = None
    path: tuple[tuple[float, float], tuple[float, float]] | None = None
    station: tuple[float, float] | None = None
    station_radius_m: float = 0.0
    station_method: str = 'circle'
    waves_from_yaw_rad: float = math.pi


@dataclass
class _Outside:
    """The outside commands in force (None: none of that kind)."""

    heading_rad: float | None = None
    rudder_angle_rad: float | None = None
    goal_m: tuple[float, float] | None = None
    goal_from_m: tuple[float, float] | None = None      # where the vessel was when it came
    station_method: str | None = None
    station_point_m: tuple[float, float] | None = None  # 'here' of a station command
    since_steps: int = 0                                 # steps since the last command

    def any(self) -> bool:
        return any(v is not None for v in (self.heading_rad, self.rudder_angle_rad,
                                           self.goal_m, self.station_method))


@dataclass
class _Station:
    """State of one stretch of station keeping (a leg's, or an outside command's)."""

    method: str = 'circle'               # the method asked
    steering: str = 'circle'             # the one in use (auto: hold or circle)
    inside: bool = False                 # reached the radius once
    inside_steps: int = 0
    outside_steps: int = 0               # auto: consecutive steps outside while holding
    decided: bool = False                # auto: picked at the first step inside


class HelmStepper:
    """Stepper 'helm': follows a plan of legs and outside commands; outputs the HELM signals.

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
    output_signals = (HELM.rudder_angle_rad, HELM.heading_setpoint_rad,
                      HELM.speed_setpoint_m_s, HELM.cross_track_m, HELM.distance_to_target_m,
                      HELM.leg_index, HELM.outside_command, HELM.fallbacks,
                      HELM.station_method)
    optional_signals = (HELM.rudder_angle_rad, HELM.heading_setpoint_rad,
                        HELM.speed_setpoint_m_s, HELM.cross_track_m, HELM.distance_to_target_m)

    def __init__(self, params: HelmParams, plan: Sequence[PlanLeg] = (), *, dt_s: float):
        if not (is_number(dt_s, finite=True) and dt_s > 0.0):
            raise TwinConfigError(f'helm: dt_s must be > 0 s, got {shown(dt_s)}')
        self.p = params
        self.plan = tuple(plan)
        for leg in self.plan:
            if not isinstance(leg, PlanLeg):
                raise TwinConfigError(f'helm: a plan holds PlanLeg entries, got {shown(leg)}')
        self.dt_s = dt_s
        self.pid = HeadingPid(params)
        self.leg = 0                             # the leg in force
        self.leg_steps = 0                       # steps done in it
        self.leg_start_m: tuple[float, float] | None = None
        self.waypoint = 0                        # active waypoint of a route
        self.leg_log: list[tuple[int, int, str]] = []
        self.station_log: list[tuple[int, int, str]] = []   # (leg or -1, step, method used)
        self.fallbacks = 0
        self.outside = _Outside()
        self._pending: dict = {}
        self._station = _Station()
        self._station_key: object = None         # which stretch _station belongs to
        self._steering = False                   # the last step's rudder came from the helm
        self._n = 0
        self._pos = (0.0, 0.0)
        self._current: list[float] | None = None    # low-passed ground - water velocity
        self._speed = 0.0                            # low-passed surge speed [m/s]
        self._sway = 0.0                             # low-passed sway speed [m/s]
        self._rate_ref = 0.0                         # yaw rate the guidance asks [rad/s]

    # -- outside commands ---------------------------------------------------------------
    def command(self, **commands) -> None:
        """Take outside commands (``checked_command``'s keywords); they apply from the next
        step. Invalid ones raise and change nothing. A heading or goal replaces a rudder
        override and the other way round."""
        self._pending.update(self.checked_command(**commands))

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

    def _apply_pending(self, pos: tuple[float, float]) -> None:
        if not self._pending:
            return
        o, new = self.outside, self._pending
        self._pending = {}
        if 'rudder_angle_rad' in new:
            o.rudder_angle_rad = new['rudder_angle_rad']
            o.heading_rad = o.goal_m = o.station_method = None
        if 'heading_rad' in new:
            o.heading_rad, o.rudder_angle_rad = wrap_angle(new['heading_rad']), None
            o.goal_m = o.station_method = None
        # an autopilot may repeat its commands every step: the same goal keeps its track, the
        # same station its point ('here' is where the vessel was when the station began)
        if 'goal_m' in new:
            if new['goal_m'] != o.goal_m:
                o.goal_m, o.goal_from_m = new['goal_m'], pos
                if o.station_method is not None:
                    o.station_point_m = o.goal_m
            o.heading_rad = o.rudder_angle_rad = None
        if 'station_method' in new:
            if o.station_method is None:
                o.station_point_m = o.goal_m if o.goal_m is not None else pos
            o.station_method = new['station_method']
            o.heading_rad = o.rudder_angle_rad = None
        o.since_steps = 0

    def _watchdog(self) -> None:
        """Drop stale outside commands after command_timeout_s (counted in steps)."""
        o = self.outside
        if not o.any() or self.p.command_timeout_s is None:
            return
        o.since_steps += 1
        if o.since_steps > round(self.p.command_timeout_s / self.dt_s):
            self.outside = _Outside()
            self.fallbacks += 1

    # -- what to steer by ------------------------------------------------------------------
    def _outside_target(self, pos) -> _Target | None:
        o, p = self.outside, self.p
        if o.rudder_angle_rad is not None:
            return _Target(rudder_rad=o.rudder_angle_rad)
        if o.heading_rad is not None:
            return _Target(heading_rad=o.heading_rad)
        if o.station_method is not None or o.goal_m is not None:
            point = o.goal_m if o.station_method is None else o.station_point_m
            return _Target(path=(o.goal_from_m or pos, point), station=point,
                           station_radius_m=p.station_radius_m,
                           station_method=o.station_method or p.station_method,
                           waves_from_yaw_rad=p.waves_from_yaw_rad)
        return None

    def _plan_target(self, pos) -> _Target | None:
        if self.leg >= len(self.plan):
            return None
        leg, p = self.plan[self.leg], self.p
        if self.leg_start_m is None:
            self.leg_start_m = pos
        if leg.kind == 'timed':
            return _Target(heading_rad=leg.heading_rad) if leg.heading_rad is not None else None
        waves = leg.waves_from_yaw_rad if leg.waves_from_yaw_rad is not None \
            else p.waves_from_yaw_rad
        pts = leg.waypoints_m
        a = self.leg_start_m if self.waypoint == 0 else pts[self.waypoint - 1]
        target = _Target(path=(a, pts[self.waypoint]), waves_from_yaw_rad=waves)
        if leg.kind == 'station_keep':
            target.station = pts[0]
            target.station_radius_m = leg.station_radius_m or p.station_radius_m
            target.station_method = leg.station_method or p.station_method
        return target

    # -- the stepper ---------------------------------------------------------------------------
    def _initial(self) -> dict[str, float]:
        nan = math.nan
        return {HELM.rudder_angle_rad: nan, HELM.heading_setpoint_rad: nan,
                HELM.speed_setpoint_m_s: nan, HELM.cross_track_m: nan,
                HELM.distance_to_target_m: nan, HELM.leg_index: 0.0,
                HELM.outside_command: 0.0, HELM.fallbacks: 0.0,
                HELM.station_method: STATION_CODES['none']}

    def initial_outputs(self) -> dict[str, float]:
        return self._initial()

    def step(self, t_s: float, dt_s: float, inputs) -> dict[str, float]:
        if dt_s != self.dt_s:
            self.dt_s = dt_s            # the step counts follow the run's step
        self._n += 1
        pos = self._pos = (inputs[HULL.east_m], inputs[HULL.north_m])
        self._filter(inputs, dt_s)
        self._apply_pending(pos)
        self._watchdog()
        outside = self._outside_target(pos)
        target = outside if outside is not None else self._plan_target(pos)
        out = self._steer(target, pos, inputs, dt_s, key=('outside', self.fallbacks)
                          if outside is not None else ('leg', self.leg))
        out[HELM.outside_command] = 1.0 if outside is not None else 0.0
        self._advance_plan(outside is not None, out)
        out[HELM.leg_index] = float(self.leg)
        out[HELM.fallbacks] = float(self.fallbacks)
        return out

    def _filter(self, inputs, dt_s: float) -> None:
        """Low-pass the speed through the water and the current (the velocity over ground
        minus that through the water) over course_filter_s."""
        ve, vn = inputs[HULL.velocity_east_m_s], inputs[HULL.velocity_north_m_s]
        psi, u, v = inputs[HULL.yaw_rad], inputs[HULL.surge_speed_m_s], inputs[HULL.sway_speed_m_s]
        c, s = math.cos(psi), math.sin(psi)
        ce, cn = ve - (u * c - v * s), vn - (u * s + v * c)
        if self._current is None:
            self._current, self._speed, self._sway = [ce, cn], u, v
            return
        k = dt_s / (self.p.course_filter_s + dt_s)
        cur = self._current
        cur[0] += (ce - cur[0]) * k
        cur[1] += (cn - cur[1]) * k
        self._speed += (u - self._speed) * k
        self._sway += (v - self._sway) * k

    def _crab_rad(self, chi_rad: float) -> float:
        """The crab angle [rad], heading minus course, that makes good the course ``chi_rad``:
        the vessel's own drift angle through the water, atan2(v, u) of the low-passed surge
        and sway (a turn's sideslip, the leeway of a sea on the beam), plus asin(Vc / U) of
        the measured current Vc across the course (+ to port) at the speed U through the
        water; within +-max_crab_deg. Both are taken in frames that do not turn with the
        course made good (body axes, the world-fixed current), so the correction does not
        lag the vessel's turns."""
        cur, u, v = self._current, self._speed, self._sway
        speed = math.hypot(u, v)
        if not self.p.drift_correction or cur is None or speed < 0.05:
            return 0.0
        across = -cur[0] * math.sin(chi_rad) + cur[1] * math.cos(chi_rad)
        limit = math.radians(self.p.max_crab_deg)
        beta = math.atan2(v, u) + math.asin(min(max(across / speed, -1.0), 1.0))
        return min(max(beta, -limit), limit)

    def _steer(self, target: _Target | None, pos, inputs, dt_s: float, key) -> dict:
        nan = math.nan
        out = {HELM.rudder_angle_rad: nan, HELM.heading_setpoint_rad: nan,
               HELM.speed_setpoint_m_s: nan, HELM.cross_track_m: nan,
               HELM.distance_to_target_m: nan, HELM.station_method: STATION_CODES['none']}
        psi, r = inputs[HULL.yaw_rad], inputs[HULL.yaw_rate_rad_s]
        if target is None:
            self._steering = False
            return out
        if not self._steering:
            self.pid.reset(self.pid.command)
        self._steering = True
        if target.rudder_rad is not None:
            self.pid.integral = 0.0
            out[HELM.rudder_angle_rad] = self.pid.hold(target.rudder_rad, dt_s)
            return out
        heading = target.heading_rad
        self._rate_ref = 0.0
        if heading is None:
            heading = self._guidance(target, pos, psi, out, key)
        out[HELM.heading_setpoint_rad] = heading
        out[HELM.rudder_angle_rad] = self.pid.rudder(wrap_angle(heading - psi), r, dt_s,
                                                     self._rate_ref)
        return out

    def _guidance(self, target: _Target, pos, psi: float, out: dict, key) -> float:
        """The heading setpoint of a path or a station (and its guidance outputs)."""
        p = self.p
        if target.station is not None:
            d = math.hypot(pos[0] - target.station[0], pos[1] - target.station[1])
            out[HELM.distance_to_target_m] = d
            st = self._station_state(key, target)
            if not st.inside and d <= target.station_radius_m:
                st.inside = True
            if st.inside:
                return self._keep_station(target, st, pos, psi, d, out)
        a, b = target.path
        chi, cross, _, _ = los_course(pos, a, b, p.lookahead_m)
        out[HELM.cross_track_m] = cross
        if target.station is None:
            out[HELM.distance_to_target_m] = math.hypot(pos[0] - b[0], pos[1] - b[1])
        return wrap_angle(chi - self._crab_rad(chi))

    def _station_state(self, key, target: _Target) -> _Station:
        if key != self._station_key:
            self._station_key = key
            self._station = _Station(method=target.station_method)
        return self._station

    def _keep_station(self, target: _Target, st: _Station, pos, psi: float, d: float,
                      out: dict) -> float:
        p = self.p
        st.inside_steps += 1
        if st.method == 'auto' and not st.decided:
            st.decided = True
            drift = self._drift_against(target)
            st.steering = 'hold' if drift >= max(p.auto_min_drift_ratio * self._speed,
                                                 MIN_DRIFT_M_S) else 'circle'
            self.station_log.append((self._key_leg(), self._n, st.steering))
        elif st.method != 'auto' and not st.decided:
            st.decided, st.steering = True, st.method
            self.station_log.append((self._key_leg(), self._n, st.steering))
        if st.method == 'auto' and st.steering == 'hold':
            st.outside_steps = st.outside_steps + 1 if d > target.station_radius_m else 0
            if st.outside_steps > round(p.auto_patience_s / self.dt_s):
                st.steering = 'circle'
                self.station_log.append((self._key_leg(), self._n, 'circle'))
        out[HELM.station_method] = STATION_CODES[st.steering]
        if st.steering == 'circle':
            orbit = p.orbit_fraction * target.station_radius_m
            chi, error = circle_course(pos, target.station, orbit, p.lookahead_m)
            out[HELM.cross_track_m] = -error        # + inside the orbit (to port, ccw)
            self._rate_ref = self._speed / (orbit + max(error, 0.0) + 1e-9)
            return wrap_angle(chi - self._crab_rad(chi))
        return self._hold(target, pos, out)

    def _key_leg(self) -> int:
        return self._station_key[1] if self._station_key[0] == 'leg' else -1

    def _drift_against(self, target: _Target) -> float:
        """The measured current's component against the waves [m/s] (+ sets downwave)."""
        if self._current is None:
            return 0.0
        w = target.waves_from_yaw_rad
        return -(self._current[0] * math.cos(w) + self._current[1] * math.sin(w))

    def _hold(self, target: _Target, pos, out: dict) -> float:
        """Head into the waves; the speed setpoint from the along-wave offset (module doc)."""
        p = self.p
        w = target.waves_from_yaw_rad
        cw, sw = math.cos(w), math.sin(w)
        rx, ry = pos[0] - target.station[0], pos[1] - target.station[1]
        upwave = rx * cw + ry * sw                   # + upwave of the point
        lateral = -rx * sw + ry * cw                 # + to port of the wave direction
        speed = self._drift_against(target) - p.hold_kp_m_s_per_m * upwave
        out[HELM.speed_setpoint_m_s] = min(max(speed, 0.0), p.hold_max_speed_m_s)
        out[HELM.cross_track_m] = lateral
        return wrap_angle(w + math.atan2(-lateral, p.lookahead_m))

    # -- the plan ----------------------------------------------------------------------------
    def _advance_plan(self, outside: bool, out: dict) -> None:
        """Count the step in the leg in force; end it on arrival, when kept or at its limit."""
        if self.leg >= len(self.plan):
            return
        leg = self.plan[self.leg]
        self.leg_steps += 1
        reason = None
        if not outside and leg.kind in ('goto', 'route'):
            reason = self._waypoint_progress(leg, out)
        if not outside and leg.kind == 'station_keep' and self._station_key == (
                'leg', self.leg) and self._station.inside_steps >= max(leg.station_steps, 1):
            reason = KEPT
        if reason is None and self.leg_steps >= leg.max_steps:
            reason = DURATION if leg.kind == 'timed' else TIME_LIMIT
        if reason is not None:
            self.leg_log.append((self.leg, self._n, reason))
            self.leg += 1
            self.leg_steps, self.leg_start_m, self.waypoint = 0, None, 0

    def _waypoint_progress(self, leg: PlanLeg, out: dict) -> str | None:
        d = out[HELM.distance_to_target_m]
        radius = leg.acceptance_radius_m or self.p.acceptance_radius_m
        last = self.waypoint == len(leg.waypoints_m) - 1
        passed = False
        if not last and self.leg_start_m is not None:
            a = self.leg_start_m if self.waypoint == 0 else leg.waypoints_m[self.waypoint - 1]
            b = leg.waypoints_m[self.waypoint]
            _, _, along, length = los_course(self._pos, a, b, self.p.lookahead_m)
            passed = along >= length
        if d == d and d <= radius or passed:
            if last:
                return ARRIVED
            self.waypoint += 1
        return None

    @property
    def integral(self) -> float:
        """The heading loop's integral term [rad of rudder]."""
        return self.pid.integral
