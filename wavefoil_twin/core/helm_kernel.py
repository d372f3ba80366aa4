"""Compiled macro step of the helm (core/helm.py), one call per macro step.

``whole_step`` is all of ``HelmStepper.step``: the low-pass of the current and the speed
through the water, the outside commands taken since the last step, the command watchdog, what
to steer by (an outside command, else the plan's leg in force), the guidance (LOS on a track,
station keeping by circle, hold or auto) and the heading PID, then the plan: the leg's step
count, waypoint arrival and the leg's end (core/helm.py's module doc). The mission plan is a
table of legs and a table of their waypoints; the legs' ends and the station methods picked
are logged into arrays that ``HelmStepper.leg_log`` and ``station_log`` read.

``_lower`` and ``_upper`` are Python's ``min`` and ``max`` of two floats (control_kernel), and
every distance is ``correctly_rounded_hypot`` (foil_kernel: CPython's math.hypot, which libm's
is not), so Python and the kernel agree to the bit. Cached on disk
(core/jit_kernel.py).
"""
from __future__ import annotations

import math

import numpy as np

from wavefoil_twin.core.control_kernel import _lower, _upper
from wavefoil_twin.core.foil_kernel import correctly_rounded_hypot
from wavefoil_twin.core.jit_kernel import kernel

TWO_PI = 2.0 * math.pi
MIN_DRIFT_M_S = 0.05        # auto: no hold against a drift below this [m/s]
MIN_CRAB_SPEED_M_S = 0.05   # no crab angle below this speed through the water [m/s]

# leg kinds, in core/helm.LEG_KINDS order
TIMED, GOTO, ROUTE, STATION_KEEP = 0.0, 1.0, 2.0, 3.0
# station methods: the HELM.station_method codes (none, circle, hold) and auto, only asked
NONE, CIRCLE, HOLD, AUTO = 0.0, 1.0, 2.0, 3.0
# why a leg ended, in core/helm.LEG_END_REASONS order
ARRIVED, KEPT, TIME_LIMIT, DURATION = 0.0, 1.0, 2.0, 3.0
# what the helm steers by in a step
BY_NOTHING, BY_RUDDER, BY_HEADING, BY_PATH = 0.0, 1.0, 2.0, 3.0

# ``state``, the helm's float64 state array, by index:
# the step the step counts follow [s]; steps taken; the leg in force, steps done in it, 1.0 once
# its start point is taken and that point (east, north) [m]; the active waypoint of a route;
# the watchdog's fallbacks; the heading PID's integral and last rudder command [rad]; 1.0 when
# the last step's rudder came from the helm; 1.0 once the filter has its first values, the
# low-passed current (east, north) [m/s], surge and sway speed [m/s];
(DT, N, LEG, LEG_STEPS, LEG_START_SET, LEG_START_E, LEG_START_N, WAYPOINT, FALLBACKS,
 INTEGRAL, COMMAND, STEERING, FILTERED, CURRENT_E, CURRENT_N, SPEED, SWAY,
 # the outside commands in force: heading [rad] and rudder override [rad] (NaN: none), goal
 # (east, north) [m] (NaN: none), 1.0 when the point the goal came from is set and that point,
 # the station method's code (NONE: none), 1.0 when its point is set and that point, steps
 # since the last command;
 OUT_HEADING, OUT_RUDDER, OUT_GOAL_E, OUT_GOAL_N, OUT_FROM_SET, OUT_FROM_E, OUT_FROM_N,
 OUT_METHOD, OUT_POINT_SET, OUT_POINT_E, OUT_POINT_N, OUT_SINCE,
 # the commands taken since the last step (HelmStepper.command), in the same units and
 # sentinels, and 1.0 when there are any;
 NEW_HEADING, NEW_RUDDER, NEW_GOAL_E, NEW_GOAL_N, NEW_METHOD, NEW_ANY,
 # the stretch of station keeping under way: its key (the leg's index, -1 - fallbacks for an
 # outside command's, NaN: none yet), the method asked, the one steering, 1.0 once inside its
 # radius, steps inside, consecutive steps outside while holding (auto), 1.0 once decided;
 STATION_KEY, STATION_METHOD, STATION_STEERING, STATION_INSIDE, STATION_INSIDE_STEPS,
 STATION_OUTSIDE_STEPS, STATION_DECIDED,
 # the rows filled in the leg log and the station log
 LEG_LOG_ROWS, STATION_LOG_ROWS) = range(44)
STATE_SIZE = 44

# ``legs``, the plan's table (one row per leg), by column: the kind, the step limit, the steps
# to keep station once inside (at least 1), the acceptance and station radius [m], the station
# method, the heading of a timed leg [rad] (NaN: no steering), the yaw the waves come from
# [rad], the leg's first row in ``waypoints`` and its number of waypoints
(LEG_KIND, LEG_MAX_STEPS, LEG_KEEP_STEPS, LEG_ACCEPTANCE_M, LEG_RADIUS_M, LEG_METHOD,
 LEG_HEADING, LEG_WAVES_FROM, LEG_FIRST_POINT, LEG_POINTS) = range(10)
LEG_COLUMNS = 10

# ``constants``, by index (HelmStepper packs them from HelmParams, SI units): the PID's gains,
# the rudder's angle and rate limits, the lookahead, the station radius and method (outside
# commands'), the orbit fraction, 1.0 for drift correction, the course filter's time constant,
# the largest crab angle [rad], the hold's gain and largest speed, the auto ratio and patience,
# the waves' direction (from, ENU yaw), 1.0 with a watchdog and its timeout [s]
(KP, KI, KD, MAX_RUDDER, MAX_RUDDER_RATE, LOOKAHEAD, STATION_RADIUS, STATION_METHOD_ASKED,
 ORBIT_FRACTION, DRIFT_CORRECTION, COURSE_FILTER_S, MAX_CRAB, HOLD_KP, HOLD_MAX_SPEED,
 AUTO_RATIO, AUTO_PATIENCE_S, WAVES_FROM, WATCHDOG, COMMAND_TIMEOUT_S) = range(19)
CONSTANTS_SIZE = 19


@kernel
def wrap_angle(angle_rad):
    """An angle [rad] wrapped to (-pi, pi] (np.fmod: numba has no math.fmod; both are C's
    fmod, exact)."""
    a = np.fmod(angle_rad, TWO_PI)
    if a > math.pi:
        a -= TWO_PI
    elif a <= -math.pi:
        a += TWO_PI
    return a


@kernel
def los_course(east, north, a_east, a_north, b_east, b_north, lookahead_m):
    """Fossen's lookahead LOS on the segment a -> b from the vessel at (east, north) [m].

    Returns (chi_d [rad], cross-track e [m, + to port of a -> b], along-track s [m from a],
    segment length [m]). A degenerate segment (a == b), or a vessel beyond b, steers
    straight at b.
    """
    dx, dy = b_east - a_east, b_north - a_north
    length = correctly_rounded_hypot(dx, dy)
    if length < 1e-9:
        return math.atan2(b_north - north, b_east - east), 0.0, 0.0, 0.0
    alpha = math.atan2(dy, dx)
    c, s = dx / length, dy / length
    rx, ry = east - a_east, north - a_north
    along = rx * c + ry * s
    cross = -rx * s + ry * c
    if along > length:              # beyond b (missed it): turn back to it, not along the line
        return math.atan2(b_north - north, b_east - east), cross, along, length
    return wrap_angle(alpha + math.atan2(-cross, lookahead_m)), cross, along, length


@kernel
def circle_course(east, north, centre_east, centre_north, radius_m, lookahead_m):
    """LOS on the circle of ``radius_m`` about the centre, counter-clockwise.

    Returns (chi_d [rad], radial error d - R [m, + outside]).
    """
    rx, ry = east - centre_east, north - centre_north
    theta = math.atan2(ry, rx)
    error = correctly_rounded_hypot(rx, ry) - radius_m
    return wrap_angle(theta + 0.5 * math.pi + math.atan2(error, lookahead_m)), error


# -- the heading PID ------------------------------------------------------------------------

@kernel
def _rate_limited(state, k, wanted_rad, dt_s):
    """The rudder command [rad] that follows ``wanted_rad`` within the angle and rate limits."""
    target = _lower(_upper(wanted_rad, -k[MAX_RUDDER]), k[MAX_RUDDER])
    step = k[MAX_RUDDER_RATE] * dt_s
    state[COMMAND] = state[COMMAND] + _lower(_upper(target - state[COMMAND], -step), step)
    return state[COMMAND]


@kernel
def _pid_rudder(state, k, error_rad, yaw_rate_rad_s, dt_s, rate_ref_rad_s):
    """The rudder command [rad] for the wrapped heading error, the measured yaw rate and the
    setpoint's own steady rate (U/R on a station circle, else 0); conditional integration."""
    base = k[KP] * error_rad - k[KD] * (yaw_rate_rad_s - rate_ref_rad_s)
    integral = state[INTEGRAL]
    proposal = integral + k[KI] * error_rad * dt_s
    unclipped = base + proposal
    limit = k[MAX_RUDDER]
    clipped = _lower(_upper(unclipped, -limit), limit)
    # integrate only while the angle limit does not clip, or when the integration takes
    # the command back (the rate limit is left out: the wave-frequency part of the yaw
    # rate meets it briefly all the time, and would stop the integral for good)
    if clipped == unclipped or (proposal - integral) * (unclipped - clipped) < 0.0:
        state[INTEGRAL] = proposal
    return _rate_limited(state, k, base + state[INTEGRAL], dt_s)


# -- the navigation filter and the crab angle ---------------------------------------------------

@kernel
def _filter(state, k, inputs, dt_s):
    """Low-pass the speed through the water and the current (the velocity over ground minus
    that through the water) over the course filter's time constant; the first step takes
    the values as they are."""
    ve, vn = inputs[4], inputs[5]
    psi, u, v = inputs[2], inputs[6], inputs[7]
    c, s = math.cos(psi), math.sin(psi)
    ce, cn = ve - (u * c - v * s), vn - (u * s + v * c)
    if state[FILTERED] == 0.0:
        state[FILTERED] = 1.0
        state[CURRENT_E], state[CURRENT_N], state[SPEED], state[SWAY] = ce, cn, u, v
        return
    f = dt_s / (k[COURSE_FILTER_S] + dt_s)
    state[CURRENT_E] += (ce - state[CURRENT_E]) * f
    state[CURRENT_N] += (cn - state[CURRENT_N]) * f
    state[SPEED] += (u - state[SPEED]) * f
    state[SWAY] += (v - state[SWAY]) * f


@kernel
def _crab_rad(state, k, chi_rad):
    """The crab angle [rad], heading minus course, that makes good the course ``chi_rad``:
    atan2(v, u) of the low-passed surge and sway plus asin(Vc / U) of the measured current Vc
    across the course at the speed U through the water, within +-max_crab (core/helm.py)."""
    u, v = state[SPEED], state[SWAY]
    speed = correctly_rounded_hypot(u, v)
    if k[DRIFT_CORRECTION] == 0.0 or speed < MIN_CRAB_SPEED_M_S:
        return 0.0
    across = -state[CURRENT_E] * math.sin(chi_rad) + state[CURRENT_N] * math.cos(chi_rad)
    limit = k[MAX_CRAB]
    beta = math.atan2(v, u) + math.asin(_lower(_upper(across / speed, -1.0), 1.0))
    return _lower(_upper(beta, -limit), limit)


@kernel
def _drift_against(state, waves_from_yaw_rad):
    """The measured current's component against the waves [m/s] (+ sets downwave)."""
    w = waves_from_yaw_rad
    return -(state[CURRENT_E] * math.cos(w) + state[CURRENT_N] * math.sin(w))


# -- outside commands -------------------------------------------------------------------------

@kernel
def _clear_outside(state):
    """No outside command in force."""
    for i in (OUT_HEADING, OUT_RUDDER, OUT_GOAL_E, OUT_GOAL_N):
        state[i] = math.nan
    for i in (OUT_FROM_SET, OUT_FROM_E, OUT_FROM_N, OUT_METHOD, OUT_POINT_SET, OUT_POINT_E,
              OUT_POINT_N, OUT_SINCE):
        state[i] = 0.0


@kernel
def clear_new_commands(state):
    """No command taken since the last step."""
    for i in (NEW_HEADING, NEW_RUDDER, NEW_GOAL_E, NEW_GOAL_N):
        state[i] = math.nan
    state[NEW_METHOD] = NONE
    state[NEW_ANY] = 0.0


@kernel
def _take_new_commands(state, east, north):
    """Put the commands taken since the last step in force, the vessel at (east, north) [m]: a
    heading or goal replaces a rudder override and the other way round."""
    if state[NEW_ANY] == 0.0:
        return
    rudder, heading = state[NEW_RUDDER], state[NEW_HEADING]
    goal_e, goal_n, method = state[NEW_GOAL_E], state[NEW_GOAL_N], state[NEW_METHOD]
    clear_new_commands(state)
    if rudder == rudder:
        state[OUT_RUDDER] = rudder
        state[OUT_HEADING] = state[OUT_GOAL_E] = state[OUT_GOAL_N] = math.nan
        state[OUT_METHOD] = NONE
    if heading == heading:
        state[OUT_HEADING], state[OUT_RUDDER] = wrap_angle(heading), math.nan
        state[OUT_GOAL_E] = state[OUT_GOAL_N] = math.nan
        state[OUT_METHOD] = NONE
    # an autopilot may repeat its commands every step: the same goal keeps its track, the
    # same station its point ('here' is where the vessel was when the station began)
    if goal_e == goal_e:
        if not (goal_e == state[OUT_GOAL_E] and goal_n == state[OUT_GOAL_N]):
            state[OUT_GOAL_E], state[OUT_GOAL_N] = goal_e, goal_n
            state[OUT_FROM_SET], state[OUT_FROM_E], state[OUT_FROM_N] = 1.0, east, north
            if state[OUT_METHOD] != NONE:
                state[OUT_POINT_SET] = 1.0
                state[OUT_POINT_E], state[OUT_POINT_N] = goal_e, goal_n
        state[OUT_HEADING] = state[OUT_RUDDER] = math.nan
    if method != NONE:
        if state[OUT_METHOD] == NONE:
            state[OUT_POINT_SET] = 1.0
            if state[OUT_GOAL_E] == state[OUT_GOAL_E]:
                state[OUT_POINT_E], state[OUT_POINT_N] = state[OUT_GOAL_E], state[OUT_GOAL_N]
            else:
                state[OUT_POINT_E], state[OUT_POINT_N] = east, north
        state[OUT_METHOD] = method
        state[OUT_HEADING] = state[OUT_RUDDER] = math.nan
    state[OUT_SINCE] = 0.0


@kernel
def outside_in_force(state):
    """Whether an outside command is in force."""
    return (state[OUT_HEADING] == state[OUT_HEADING] or state[OUT_RUDDER] == state[OUT_RUDDER]
            or state[OUT_GOAL_E] == state[OUT_GOAL_E] or state[OUT_METHOD] != NONE)


@kernel
def _watchdog(state, k, dt_s):
    """Drop stale outside commands after the command timeout (counted in steps of dt_s [s])."""
    if not outside_in_force(state) or k[WATCHDOG] == 0.0:
        return
    state[OUT_SINCE] += 1.0
    if state[OUT_SINCE] > round(k[COMMAND_TIMEOUT_S] / dt_s):
        _clear_outside(state)
        state[FALLBACKS] += 1.0


# -- what to steer by -------------------------------------------------------------------------
# a target is a tuple: (BY_*, heading [rad], rudder [rad], track start a (east, north) [m],
# track end b, 1.0 with a station, station point, station radius [m], station method, yaw the
# waves come from [rad])

@kernel
def _no_target():
    nan = math.nan
    return (BY_NOTHING, nan, nan, nan, nan, nan, nan, 0.0, nan, nan, 0.0, CIRCLE, math.pi)


@kernel
def _outside_target(state, k, east, north):
    """The outside commands' target (BY_NOTHING: none in force)."""
    nan = math.nan
    if state[OUT_RUDDER] == state[OUT_RUDDER]:
        return (BY_RUDDER, nan, state[OUT_RUDDER], nan, nan, nan, nan, 0.0, nan, nan, 0.0,
                CIRCLE, math.pi)
    if state[OUT_HEADING] == state[OUT_HEADING]:
        return (BY_HEADING, state[OUT_HEADING], nan, nan, nan, nan, nan, 0.0, nan, nan, 0.0,
                CIRCLE, math.pi)
    method = state[OUT_METHOD]
    if method != NONE or state[OUT_GOAL_E] == state[OUT_GOAL_E]:
        if method == NONE:
            px, py = state[OUT_GOAL_E], state[OUT_GOAL_N]
        else:
            px, py = state[OUT_POINT_E], state[OUT_POINT_N]
        if state[OUT_FROM_SET] == 1.0:
            ax, ay = state[OUT_FROM_E], state[OUT_FROM_N]
        else:
            ax, ay = east, north
        return (BY_PATH, nan, nan, ax, ay, px, py, 1.0, px, py, k[STATION_RADIUS],
                method if method != NONE else k[STATION_METHOD_ASKED], k[WAVES_FROM])
    return _no_target()


@kernel
def _plan_target(state, legs, waypoints, east, north):
    """The target of the plan's leg in force (BY_NOTHING: the plan is done, or a timed leg
    without a heading); the leg's track starts where the vessel is at its first step."""
    leg = int(state[LEG])
    if leg >= legs.shape[0]:
        return _no_target()
    row = legs[leg]
    if state[LEG_START_SET] == 0.0:
        state[LEG_START_SET], state[LEG_START_E], state[LEG_START_N] = 1.0, east, north
    nan = math.nan
    if row[LEG_KIND] == TIMED:
        heading = row[LEG_HEADING]
        if heading != heading:
            return _no_target()
        return (BY_HEADING, heading, nan, nan, nan, nan, nan, 0.0, nan, nan, 0.0, CIRCLE,
                math.pi)
    first, wp = int(row[LEG_FIRST_POINT]), int(state[WAYPOINT])
    if wp == 0:
        ax, ay = state[LEG_START_E], state[LEG_START_N]
    else:
        ax, ay = waypoints[first + wp - 1, 0], waypoints[first + wp - 1, 1]
    bx, by = waypoints[first + wp, 0], waypoints[first + wp, 1]
    if row[LEG_KIND] == STATION_KEEP:
        return (BY_PATH, nan, nan, ax, ay, bx, by, 1.0, waypoints[first, 0],
                waypoints[first, 1], row[LEG_RADIUS_M], row[LEG_METHOD], row[LEG_WAVES_FROM])
    return (BY_PATH, nan, nan, ax, ay, bx, by, 0.0, nan, nan, 0.0, CIRCLE, row[LEG_WAVES_FROM])


# -- guidance ---------------------------------------------------------------------------------

@kernel
def _log(log, state, rows, a, b, c):
    """Append the row (a, b, c) to ``log``, its filled rows counted in ``state[rows]`` (a
    full log takes no more: HelmStepper keeps it large enough)."""
    i = int(state[rows])
    if i < log.shape[0]:
        log[i, 0], log[i, 1], log[i, 2] = a, b, c
        state[rows] = i + 1.0


@kernel
def _station_leg(state):
    """The leg whose station is kept (-1: an outside command's)."""
    key = state[STATION_KEY]
    return key if key >= 0.0 else -1.0


@kernel
def _keep_station(state, k, target, east, north, d, dt_s, outputs, station_log):
    """The heading setpoint [rad] of station keeping inside the radius, and the yaw rate
    [rad/s] it asks; picks the method on the first step inside (auto: hold when the measured
    current against the waves is at least the auto ratio of the speed through the water, and
    circle for the rest of the station when holding stays outside the radius too long)."""
    radius, waves = target[10], target[12]
    sx, sy = target[8], target[9]
    method = state[STATION_METHOD]               # the stretch's, as first asked
    state[STATION_INSIDE_STEPS] += 1.0
    if state[STATION_DECIDED] == 0.0:
        state[STATION_DECIDED] = 1.0
        if method == AUTO:
            drift = _drift_against(state, waves)
            least = _upper(k[AUTO_RATIO] * state[SPEED], MIN_DRIFT_M_S)
            state[STATION_STEERING] = HOLD if drift >= least else CIRCLE
        else:
            state[STATION_STEERING] = method
        _log(station_log, state, STATION_LOG_ROWS, _station_leg(state), state[N],
             state[STATION_STEERING])
    if method == AUTO and state[STATION_STEERING] == HOLD:
        state[STATION_OUTSIDE_STEPS] = state[STATION_OUTSIDE_STEPS] + 1.0 if d > radius else 0.0
        if state[STATION_OUTSIDE_STEPS] > round(k[AUTO_PATIENCE_S] / dt_s):
            state[STATION_STEERING] = CIRCLE
            _log(station_log, state, STATION_LOG_ROWS, _station_leg(state), state[N], CIRCLE)
    outputs[8] = state[STATION_STEERING]
    if state[STATION_STEERING] == CIRCLE:
        orbit = k[ORBIT_FRACTION] * radius
        chi, error = circle_course(east, north, sx, sy, orbit, k[LOOKAHEAD])
        outputs[3] = -error                         # + inside the orbit (to port, ccw)
        rate_ref = state[SPEED] / (orbit + _upper(error, 0.0) + 1e-9)
        return wrap_angle(chi - _crab_rad(state, k, chi)), rate_ref
    return _hold(state, k, target, east, north, outputs), 0.0


@kernel
def _hold(state, k, target, east, north, outputs):
    """Head into the waves; the speed setpoint from the along-wave offset (core/helm.py)."""
    w = target[12]
    cw, sw = math.cos(w), math.sin(w)
    rx, ry = east - target[8], north - target[9]
    upwave = rx * cw + ry * sw                   # + upwave of the point
    lateral = -rx * sw + ry * cw                 # + to port of the wave direction
    speed = _drift_against(state, w) - k[HOLD_KP] * upwave
    outputs[2] = _lower(_upper(speed, 0.0), k[HOLD_MAX_SPEED])
    outputs[3] = lateral
    return wrap_angle(w + math.atan2(-lateral, k[LOOKAHEAD]))


@kernel
def _start_station(state, key, method):
    """Station keeping state of the stretch ``key`` (a leg's, or an outside command's),
    afresh when the stretch is a new one."""
    if key != state[STATION_KEY]:
        state[STATION_KEY], state[STATION_METHOD] = key, method
        state[STATION_STEERING] = CIRCLE
        state[STATION_INSIDE] = state[STATION_INSIDE_STEPS] = 0.0
        state[STATION_OUTSIDE_STEPS] = state[STATION_DECIDED] = 0.0


@kernel
def _guidance(state, k, target, east, north, key, dt_s, outputs, station_log):
    """The heading setpoint [rad] of a track or a station, and the yaw rate [rad/s] it asks;
    writes the guidance outputs."""
    if target[7] == 1.0:
        d = correctly_rounded_hypot(east - target[8], north - target[9])
        outputs[4] = d
        _start_station(state, key, target[11])
        if state[STATION_INSIDE] == 0.0 and d <= target[10]:
            state[STATION_INSIDE] = 1.0
        if state[STATION_INSIDE] == 1.0:
            return _keep_station(state, k, target, east, north, d, dt_s, outputs, station_log)
    bx, by = target[5], target[6]
    chi, cross, _, _ = los_course(east, north, target[3], target[4], bx, by, k[LOOKAHEAD])
    outputs[3] = cross
    if target[7] == 0.0:
        outputs[4] = correctly_rounded_hypot(east - bx, north - by)
    return wrap_angle(chi - _crab_rad(state, k, chi)), 0.0


@kernel
def _steer(state, k, target, inputs, key, dt_s, outputs, station_log):
    """The rudder command, the setpoints and the guidance outputs (NaN where none) of
    ``target``; the PID starts afresh when the helm takes over the rudder."""
    nan = math.nan
    for i in range(5):
        outputs[i] = nan
    outputs[8] = NONE
    if target[0] == BY_NOTHING:
        state[STEERING] = 0.0
        return
    if state[STEERING] == 0.0:
        state[INTEGRAL] = 0.0
    state[STEERING] = 1.0
    if target[0] == BY_RUDDER:
        state[INTEGRAL] = 0.0
        outputs[0] = _rate_limited(state, k, target[2], dt_s)
        return
    heading, rate_ref = target[1], 0.0
    if target[0] == BY_PATH:
        heading, rate_ref = _guidance(state, k, target, inputs[0], inputs[1], key, dt_s,
                                      outputs, station_log)
    outputs[1] = heading
    outputs[0] = _pid_rudder(state, k, wrap_angle(heading - inputs[2]), inputs[3], dt_s,
                             rate_ref)


# -- the plan ---------------------------------------------------------------------------------

@kernel
def _waypoint_reached(state, k, row, waypoints, east, north, distance_m):
    """Whether the leg's last waypoint is reached; an intermediate one reached (inside the
    acceptance radius, or passed along the track) makes the next one active."""
    first, count, wp = int(row[LEG_FIRST_POINT]), int(row[LEG_POINTS]), int(state[WAYPOINT])
    last = wp == count - 1
    passed = False
    if not last and state[LEG_START_SET] == 1.0:
        if wp == 0:
            ax, ay = state[LEG_START_E], state[LEG_START_N]
        else:
            ax, ay = waypoints[first + wp - 1, 0], waypoints[first + wp - 1, 1]
        _, _, along, length = los_course(east, north, ax, ay, waypoints[first + wp, 0],
                                         waypoints[first + wp, 1], k[LOOKAHEAD])
        passed = along >= length
    if distance_m == distance_m and distance_m <= row[LEG_ACCEPTANCE_M] or passed:
        if last:
            return True
        state[WAYPOINT] += 1.0
    return False


@kernel
def _advance_plan(state, k, legs, waypoints, outside, east, north, outputs, leg_log):
    """Count the step in the leg in force; end it on arrival, when kept or at its limit (while
    outside commands steer, a leg only ends at its limit)."""
    leg = int(state[LEG])
    if leg >= legs.shape[0]:
        return
    row = legs[leg]
    state[LEG_STEPS] += 1.0
    reason = -1.0
    kind = row[LEG_KIND]
    if not outside and (kind == GOTO or kind == ROUTE):
        if _waypoint_reached(state, k, row, waypoints, east, north, outputs[4]):
            reason = ARRIVED
    if (not outside and kind == STATION_KEEP and state[STATION_KEY] == leg
            and state[STATION_INSIDE_STEPS] >= row[LEG_KEEP_STEPS]):
        reason = KEPT
    if reason < 0.0 and state[LEG_STEPS] >= row[LEG_MAX_STEPS]:
        reason = DURATION if kind == TIMED else TIME_LIMIT
    if reason >= 0.0:
        _log(leg_log, state, LEG_LOG_ROWS, float(leg), state[N], reason)
        state[LEG] += 1.0
        state[LEG_STEPS] = state[LEG_START_SET] = state[WAYPOINT] = 0.0


@kernel
def whole_step(t_s, dt_s, inputs, outputs, args):
    """HelmStepper.step from ``t_s`` to ``t_s + dt_s`` [s] (core/stepper.py's compiled step).

    ``inputs``: HelmStepper.input_signals (east, north [m], yaw [rad], yaw rate [rad/s],
    velocity east, north [m/s], surge and sway speed [m/s]); ``outputs``:
    HelmStepper.output_signals. ``args``: (``state``, float64 array as ``STATE_SIZE`` lays it
    out; ``legs``, float64 (legs, LEG_COLUMNS); ``waypoints``, float64 (points, 2) east, north
    [m]; ``leg_log``, float64 (legs, 3): leg, step, reason; ``station_log``, float64 (rows, 3):
    leg (-1: an outside command's station), step, method code; ``constants``, CONSTANTS_SIZE
    float64). The step counts (watchdog, auto patience) follow ``dt_s``.
    """
    state, legs, waypoints, leg_log, station_log, k = args
    state[DT] = dt_s
    state[N] += 1.0
    east, north = inputs[0], inputs[1]
    _filter(state, k, inputs, dt_s)
    _take_new_commands(state, east, north)
    _watchdog(state, k, dt_s)
    target = _outside_target(state, k, east, north)
    outside = target[0] != BY_NOTHING
    if outside:
        key = -1.0 - state[FALLBACKS]
    else:
        target = _plan_target(state, legs, waypoints, east, north)
        key = state[LEG]
    _steer(state, k, target, inputs, key, dt_s, outputs, station_log)
    outputs[6] = 1.0 if outside else 0.0
    _advance_plan(state, k, legs, waypoints, outside, east, north, outputs, leg_log)
    outputs[5] = state[LEG]
    outputs[7] = state[FALLBACKS]
