"""The helm (core/helm.py) against control theory and the vessel's physics: heading step response,
rudder limits, anti-windup, LOS cross-track error in a cross current, waypoint arrival and leg
switching, circle / hold / auto station keeping, the command watchdog, bad helm keys.

The 5 m AutoNaut (config/autonaut5m.yaml, a rudder; hull.horizontal_plane free) in its head sea
(0.438 Hz, 0.132 m, from the east) unless a test says otherwise.
"""
import math

import numpy as np
import pytest

from wavefoil_twin.cli.main import main
from wavefoil_twin.core.helm import (
    HelmParams,
    HelmStepper,
    PlanLeg,
    circle_course,
    los_course,
    wrap_angle,
)
from wavefoil_twin.core.signals import CONTROL, HELM, HULL
from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.sim import engine
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_helm, build_steppers, build_vessel

DT = 0.015                                  # the 5 m vessel's step
FREE = ['hull.horizontal_plane=free']


def run_plan(plan, duration_s, overrides=()):
    """Engine run of the 5 m vessel following ``plan``: (time series, helm stepper)."""
    vessel = build_vessel(load_config('config/autonaut5m.yaml', FREE + list(overrides)),
                          plan=plan)
    helm = next(s for s in vessel.steppers if s.name == 'helm')
    ts = engine.run(vessel.steppers, duration_s, DT)
    assert ts.error is None, ts.error
    return ts, helm


def params(**kw):
    return HelmParams(**{'max_rudder_rad': math.radians(35.0),
                         'max_rudder_rate_rad_s': math.radians(10.0), **kw})


def inputs(east=0.0, north=0.0, yaw=0.0, r=0.0, u=0.5, ve=None, vn=None):
    """Hull signals for the stepper alone (no current unless ve/vn say so)."""
    ve = u * math.cos(yaw) if ve is None else ve
    vn = u * math.sin(yaw) if vn is None else vn
    return {HULL.east_m: east, HULL.north_m: north, HULL.yaw_rad: yaw, HULL.yaw_rate_rad_s: r,
            HULL.velocity_east_m_s: ve, HULL.velocity_north_m_s: vn, HULL.surge_speed_m_s: u,
            HULL.sway_speed_m_s: 0.0}


# -- heading hold --------------------------------------------------------------------------

def test_wrap_angle_is_half_open():
    assert wrap_angle(math.pi) == math.pi
    assert wrap_angle(-math.pi) == math.pi
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_angle(-0.1) == -0.1


def test_heading_step_settles_in_band_with_bounded_overshoot_and_rudder_limits():
    """A 45 deg step (head seas -> waves 45 deg on the bow) after 30 s on the initial heading.

    The vessel turns at its full-rudder rate (r ~ 0.027 rad/s = 1.5 deg/s at 35 deg,
    core/maneuvering.py), so the step takes about 40 s to 90 %; the loop then settles without
    ringing. Band: +-3 deg (the wave yaw moment of the oblique sea swings the heading by about
    1.5 deg at the wave period), overshoot under 3 deg, settled within 90 s of the step.
    The integral removes the steady error the oblique sea's yaw moment leaves a P-D loop with.
    """
    n0 = int(30.0 / DT)
    target = math.radians(45.0)
    plan = [PlanLeg(kind='timed', max_steps=n0, heading_rad=0.0),
            PlanLeg(kind='timed', max_steps=int(130.0 / DT), heading_rad=target)]
    ts, helm = run_plan(plan, 150.0)
    after = slice(n0 + 1, None)
    t = ts.t_s[after] - ts.t_s[n0]
    error = np.degrees(ts[HULL.yaw_rad][after] - target)
    assert ts[HELM.heading_setpoint_rad][n0 + 1] == target
    assert error.max() < 3.0                                     # overshoot
    outside = np.nonzero(np.abs(error) > 3.0)[0]
    assert t[outside[-1]] < 90.0                                 # settled and stays in band
    assert abs(error[t > 110.0].mean()) < 1.0                    # no steady error
    assert helm.integral != 0.0
    # the rudder limits, asked and applied: angle and rate
    max_angle, max_step = math.radians(35.0), math.radians(10.0) * DT
    for name in (HELM.rudder_angle_rad, HULL.rudder_angle_rad):
        rudder = ts[name][1:]
        assert np.all(np.isfinite(rudder))
        assert np.abs(rudder).max() <= max_angle + 1e-12
        assert np.abs(np.diff(rudder)).max() <= max_step * (1 + 1e-9)
    assert np.abs(ts[HELM.rudder_angle_rad][1:]).max() == pytest.approx(max_angle)  # it saturated
    assert np.array_equal(ts[CONTROL.rudder_angle_rad][2:], ts[HELM.rudder_angle_rad][1:-1])


def test_saturated_rudder_does_not_wind_up_the_integral():
    """Conditional integration: while kp e alone holds the rudder at its limit the integral
    stays put, so the rudder leaves the limit as soon as the error changes sign (after the
    rate-limited slew), not after an unwinding delay. Unsaturated, it integrates ki e dt."""
    p = params(heading_kp_rad_per_rad=3.0, heading_ki_per_s=0.05, heading_kd_s=0.0)
    helm = HelmStepper(p, dt_s=0.1)
    helm.command(heading_rad=1.0)                        # kp e = 3 rad >> 35 deg
    for n in range(600):                                 # 60 s saturated
        out = helm.step(n * 0.1, 0.1, inputs())
    assert out[HELM.rudder_angle_rad] == pytest.approx(math.radians(35.0))
    assert helm.integral == 0.0                          # 0.05 x 1 x 60 = 3 rad without
    helm.command(heading_rad=-0.02)                      # small error of the other sign
    slew = math.ceil((math.radians(35.0) + 0.06) / (math.radians(10.0) * 0.1)) + 1
    for n in range(600, 600 + slew):
        out = helm.step(n * 0.1, 0.1, inputs())
    assert out[HELM.rudder_angle_rad] == pytest.approx(3.0 * -0.02 + helm.integral)
    assert helm.integral == pytest.approx(0.05 * -0.02 * 0.1 * slew, rel=0.2)
    assert out[HELM.rudder_angle_rad] < 0.0


def test_derivative_acts_on_the_yaw_rate_not_on_the_setpoint():
    """A setpoint jump gives kp times the jump (no derivative kick); a yaw rate gives -kd r."""
    p = params(heading_kp_rad_per_rad=2.0, heading_ki_per_s=0.0, heading_kd_s=5.0,
               max_rudder_rate_rad_s=100.0)
    helm = HelmStepper(p, dt_s=0.1)
    helm.command(heading_rad=0.1)
    assert helm.step(0.0, 0.1, inputs())[HELM.rudder_angle_rad] == pytest.approx(0.2)
    helm.command(heading_rad=0.0)
    assert helm.step(0.1, 0.1, inputs(r=0.01))[HELM.rudder_angle_rad] == pytest.approx(-0.05)


# -- guidance ---------------------------------------------------------------------------------

def test_los_geometry():
    chi, e, s, length = los_course((10.0, 5.0), (0.0, 0.0), (100.0, 0.0), 25.0)
    assert (e, s, length) == (5.0, 10.0, 100.0)            # + to port of the track
    assert chi == pytest.approx(math.atan2(-5.0, 25.0))     # steers back toward the line
    chi, _, _, _ = los_course((110.0, 1.0), (0.0, 0.0), (100.0, 0.0), 25.0)
    assert chi == math.atan2(-1.0, -10.0)                   # past b: straight back to it
    chi, err = circle_course((0.0, -30.0), (0.0, 0.0), 30.0, 25.0)
    assert err == 0.0 and chi == pytest.approx(0.0)         # on the circle: tangent, ccw
    chi, err = circle_course((0.0, -80.0), (0.0, 0.0), 30.0, 25.0)
    assert err == 50.0 and 0.9 < chi < 0.5 * math.pi        # outside: turns in


@pytest.mark.parametrize('correction', [False, True])
def test_cross_track_error_in_a_cross_current_decays_to_the_law_s_steady_value(correction):
    """A straight leg east, a 0.1 m/s current to the north (across it, to port).

    The LOS law chi_d = alpha + atan(-e / Delta) steered as a heading settles where the
    vessel's lateral speed through the water cancels the current: U e / sqrt(e^2 + Delta^2)
    = Vc, e = Delta Vc / sqrt(U^2 - Vc^2) (about 4.6 m at U = 0.55 m/s, Delta = 25 m). With
    the drift correction (the heading is chi_d minus the crab angle asin(Vc / U) from the
    measured current) the LOS steers the course over ground and e decays to zero.
    """
    plan = [PlanLeg(kind='goto', waypoints_m=((1000.0, 0.0),), max_steps=int(300.0 / DT))]
    ts, _ = run_plan(plan, 220.0, ['current.speed_m_s=0.1', 'current.direction_to_deg=0',
                                   f'helm.drift_correction={str(correction).lower()}'])
    e, t = ts[HELM.cross_track_m], ts.t_s
    late = t > 160.0
    speed = ts[HULL.surge_speed_m_s][late].mean()
    expected = 0.0 if correction else 25.0 * 0.1 / math.sqrt(speed ** 2 - 0.1 ** 2)
    assert abs(e[late].mean() - expected) < (0.3 if correction else 0.1 * expected)
    assert np.ptp(e[late]) < 0.5                                 # settled, not wandering
    if correction:
        assert np.nanmax(np.abs(e)) > 1.0                        # the current did set it


def test_arrival_inside_the_acceptance_radius_switches_the_leg():
    """goto (40, 15) then a route: the leg ends at the first step inside 5 m, and
    helm.leg_index says so at that very step (the next leg is in force from the next); the
    route, too long for its 30 s, ends at its time limit."""
    plan = [PlanLeg(kind='goto', waypoints_m=((40.0, 15.0),), max_steps=int(200.0 / DT)),
            PlanLeg(kind='route', waypoints_m=((140.0, 25.0), (200.0, 60.0)),
                    max_steps=int(30.0 / DT), acceptance_radius_m=3.0)]
    ts, helm = run_plan(plan, 130.0)
    leg, step, reason = helm.leg_log[0]
    assert (leg, reason) == (0, 'arrived')
    d = np.hypot(ts[HULL.east_m] - 40.0, ts[HULL.north_m] - 15.0)
    assert d[step - 1] <= 5.0 < d[:step - 1].min()               # first step inside 5 m
    index = ts[HELM.leg_index]
    assert np.all(index[:step] == 0.0) and index[step] == 1.0
    assert helm.leg_log[1] == (1, step + int(30.0 / DT), 'time limit')
    assert index[-1] == 2.0                                      # the plan is done


def test_timed_legs_switch_at_exactly_their_steps():
    helm = HelmStepper(params(), [PlanLeg(kind='timed', max_steps=3),
                                  PlanLeg(kind='timed', max_steps=2, heading_rad=0.5)],
                       dt_s=0.1)
    assert helm.initial_outputs()[HELM.leg_index] == 0.0
    out = [helm.step(n * 0.1, 0.1, inputs()) for n in range(6)]
    assert [o[HELM.leg_index] for o in out] == [0, 0, 1, 1, 2, 2]
    assert math.isnan(out[0][HELM.rudder_angle_rad])             # no heading: no steering
    assert [o[HELM.heading_setpoint_rad] for o in out[3:5]] == [0.5, 0.5]
    assert helm.leg_log == [(0, 3, 'duration'), (1, 5, 'duration')]


# -- station keeping --------------------------------------------------------------------------

def test_circle_station_keeping_stays_on_the_circle_over_orbits_in_a_sea():
    """Keep station within 50 m: the orbit is 40 m (orbit_fraction 0.8). Starting on the orbit,
    the course goes all round the head sea (head, beam, following; the speed swings from 0.5 to
    0.9 m/s) and the distance stays within the orbit +- 3 m, about 0.4 m outside it on average
    (the turn's sideslip is part of the crab angle the guidance corrects), always inside the
    station radius."""
    radius, orbit = 50.0, 40.0
    plan = [PlanLeg(kind='station_keep', waypoints_m=((0.0, orbit),), max_steps=10 ** 6,
                    station_steps=10 ** 6, station_radius_m=radius, station_method='circle')]
    ts, helm = run_plan(plan, 800.0)
    d = ts[HELM.distance_to_target_m][1:]
    bearing = np.unwrap(np.arctan2(ts[HULL.north_m] - orbit, ts[HULL.east_m]))
    assert (bearing[-1] - bearing[0]) / (2 * math.pi) > 1.8          # orbits, counter-clockwise
    assert np.abs(d - orbit).max() < 3.0
    assert abs((d - orbit).mean()) < 1.0
    assert d.max() < radius
    assert set(ts[HELM.station_method][1:]) == {1.0}
    assert helm.station_log == [(0, 1, 'circle')]


@pytest.mark.parametrize('method', ['hold', 'auto'])
def test_hold_keeps_station_against_a_current_and_recovers_energy(method):
    """Thesis 5.6.6: in a 0.49 m/s current setting downwave (west), heading into the waves with
    the speed hold on the along-wave offset keeps the vessel at the point while the PTO
    recovers energy (hybrid mode). At 0.49 m/s the current is within the speeds the vessel
    makes through the water between its minimum and maximum damping (0.488-0.501 m/s), and
    auto picks hold there."""
    plan = [PlanLeg(kind='station_keep', waypoints_m=((0.0, 0.0),), max_steps=10 ** 6,
                    station_steps=10 ** 6, station_method=method)]
    ts, helm = run_plan(plan, 300.0, ['current.speed_m_s=0.49', 'current.direction_to_deg=270'])
    d = ts[HELM.distance_to_target_m][1:]
    assert d.mean() < 0.25 * 40.0 and d.max() < 40.0
    assert set(ts[HELM.station_method][1:]) == {2.0}
    assert helm.station_log == [(0, 1, 'hold')]
    assert ts[CONTROL.mode][-1] == 2.0                           # hybrid while holding
    assert np.isfinite(ts[CONTROL.speed_setpoint_m_s][-1])
    assert ts['pto.fwd.energy_j'][-1] + ts['pto.aft.energy_j'][-1] > 0.0
    assert abs(math.degrees(ts[HULL.yaw_rad][-1])) < 20.0        # into the waves (from east)


def test_auto_holds_in_a_current_against_the_waves_and_circles_otherwise():
    """The stated criterion (core/helm.py): hold when the measured current against the waves
    is at least auto_min_drift_ratio times the speed through the water, circle otherwise,
    and circle for the rest of the station when holding leaves the vessel outside the radius
    for auto_patience_s."""
    p = params(auto_min_drift_ratio=0.8, auto_patience_s=10.0, waves_from_yaw_rad=0.0)
    leg = PlanLeg(kind='station_keep', waypoints_m=((0.0, 0.0),), max_steps=10 ** 6,
                  station_steps=10 ** 6, station_method='auto')
    still = HelmStepper(p, [leg], dt_s=0.1)
    out = still.step(0.0, 0.1, inputs())
    assert out[HELM.station_method] == 1.0 and still.station_log == [(0, 1, 'circle')]
    weak = HelmStepper(p, [leg], dt_s=0.1)         # 0.3 m/s against, making 0.5 m/s
    out = weak.step(0.0, 0.1, inputs(u=0.5, ve=0.2, vn=0.0))
    assert out[HELM.station_method] == 1.0 and weak.station_log == [(0, 1, 'circle')]
    current = HelmStepper(p, [leg], dt_s=0.1)      # 0.3 m/s to the west, vessel at rest
    out = current.step(0.0, 0.1, inputs(u=0.0, ve=-0.3, vn=0.0))
    assert out[HELM.station_method] == 2.0 and current.station_log == [(0, 1, 'hold')]
    assert out[HELM.speed_setpoint_m_s] == pytest.approx(0.3)
    for n in range(1, 102):                        # 50 m upwave (radius 40): outside > 10 s
        out = current.step(n * 0.1, 0.1, inputs(east=50.0, u=0.0, ve=-0.3, vn=0.0))
    assert out[HELM.station_method] == 1.0
    assert current.station_log == [(0, 1, 'hold'), (0, 102, 'circle')]


# -- outside commands and the watchdog ------------------------------------------------------

def test_outside_commands_take_precedence_until_the_watchdog_falls_back():
    p = params(command_timeout_s=1.0, max_rudder_rate_rad_s=10.0)
    helm = HelmStepper(p, [PlanLeg(kind='timed', max_steps=10 ** 6, heading_rad=0.0)],
                       dt_s=0.1)
    helm.command(heading_rad=1.0)
    out = [helm.step(n * 0.1, 0.1, inputs()) for n in range(10)]
    assert {o[HELM.heading_setpoint_rad] for o in out} == {1.0}
    assert {o[HELM.outside_command] for o in out} == {1.0}
    helm.command(rudder_angle_rad=-0.1)                     # refreshes the watchdog
    out = [helm.step(n * 0.1, 0.1, inputs()) for n in range(10, 21)]
    assert math.isnan(out[0][HELM.heading_setpoint_rad])
    assert out[9][HELM.rudder_angle_rad] == pytest.approx(-0.1)
    assert out[9][HELM.outside_command] == 1.0 and out[9][HELM.fallbacks] == 0.0
    assert out[10][HELM.outside_command] == 0.0            # 1 s without a command: the plan
    assert out[10][HELM.heading_setpoint_rad] == 0.0
    assert out[10][HELM.fallbacks] == 1.0
    helm.command(goal_m=(100.0, 0.0))
    out = helm.step(2.1, 0.1, inputs(north=10.0))
    assert out[HELM.distance_to_target_m] == pytest.approx(math.hypot(100.0, 10.0))
    assert out[HELM.outside_command] == 1.0
    assert out[HELM.cross_track_m] == 0.0                  # the track starts where it came
    helm.command(goal_m=(100.0, 0.0))                      # repeated: the same track
    out = helm.step(2.2, 0.1, inputs(east=10.0, north=12.0))
    assert out[HELM.cross_track_m] == pytest.approx(300.0 / math.hypot(100.0, 10.0))
    helm.command(station_method='circle')                  # at the goal
    helm.command(station_method='circle')
    helm.step(2.3, 0.1, inputs(east=20.0))
    assert helm.outside.station_point_m == (100.0, 0.0)


def test_goal_fix_is_the_same_goal_as_its_odom_point():
    from wavefoil_twin.core.geodesy import GeoOrigin, geodetic_from_enu
    p = params()
    lat, lon, _ = geodetic_from_enu(GeoOrigin(), 120.0, -40.0)
    a, b = HelmStepper(p, dt_s=0.1), HelmStepper(p, dt_s=0.1)
    a.command(goal_fix_deg=(lat, lon))
    b.command(goal_m=(120.0, -40.0))
    da = a.step(0.0, 0.1, inputs())[HELM.distance_to_target_m]
    db = b.step(0.0, 0.1, inputs())[HELM.distance_to_target_m]
    assert da == pytest.approx(db, abs=1e-6)


@pytest.mark.parametrize('kwargs, match', [
    (dict(heading_rad=math.nan), r'heading command must be a finite yaw \[rad\], got nan$'),
    (dict(rudder_angle_rad=2.0), r'rudder angle command must be in \[-90, 90\] deg, got 2.0 '),
    (dict(goal_m=(1.0,)), r'goal command must be \(east_m, north_m\), got \(1.0,\)$'),
    (dict(station_method='drift'), r"station keeping command must be one of \('circle', "),
])
def test_bad_outside_commands_raise_and_change_nothing(kwargs, match):
    helm = HelmStepper(params(), dt_s=0.1)
    with pytest.raises(TwinConfigError, match=match):
        helm.command(**kwargs)
    assert helm.step(0.0, 0.1, inputs())[HELM.outside_command] == 0.0


# -- configuration ----------------------------------------------------------------------------

def test_the_controller_follows_the_helm_and_returns_to_its_own_command():
    """A finite helm rudder is the command; NaN (the helm does not steer) gives the controller's
    own command back. A helm speed setpoint runs the speed hold in hybrid mode while it lasts."""
    from wavefoil_twin.core.control import ControlParams, ControlStepper
    control = ControlStepper(ControlParams(rudder_angle_rad=0.05, follow_helm=True))
    nan = math.nan

    def step(rudder, speed):
        return control.step(0.0, 0.1, {HULL.surge_speed_m_s: 0.4, HELM.rudder_angle_rad: rudder,
                                       HELM.speed_setpoint_m_s: speed})
    assert step(0.3, nan)[CONTROL.rudder_angle_rad] == 0.3
    out = step(nan, nan)
    assert out[CONTROL.rudder_angle_rad] == 0.05 and out[CONTROL.mode] == 0.0
    out = step(nan, 0.45)
    assert out[CONTROL.mode] == 2.0 and out[CONTROL.speed_setpoint_m_s] == 0.45
    assert control.mode_timeline[-1] == (0.1, 'hybrid')
    out = step(nan, nan)
    assert out[CONTROL.mode] == 0.0 and math.isnan(out[CONTROL.speed_setpoint_m_s])


def test_a_helm_section_builds_a_helm_the_controller_follows():
    steppers = {s.name: s for s in build_steppers(load_config(
        'config/autonaut5m.yaml', ['helm.lookahead_m=40', 'control.command_timeout_s=5']))}
    helm = steppers['helm']
    assert helm.p.lookahead_m == 40.0 and helm.p.command_timeout_s == 5.0
    assert helm.p.max_rudder_rad == pytest.approx(math.radians(35.0))
    assert helm.p.waves_from_yaw_rad == 0.0                 # head seas on an east heading
    assert HELM.rudder_angle_rad in steppers['control'].input_signals
    plain = {s.name: s for s in build_steppers(load_config('config/autonaut5m.yaml'))}
    assert 'helm' not in plain
    assert plain['control'].input_signals == (HULL.surge_speed_m_s,)


@pytest.mark.parametrize('config, overrides, match', [
    ('config/fleur.yaml', ['helm.lookahead_m=20'],
     r'^helm: the vessel has no rudder to steer with \(add a rudder: section, as '
     r'config/autonaut5m.yaml has\)$'),
    ('config/autonaut5m.yaml', ['hull.horizontal_plane=held', 'helm.lookahead_m=20'],
     r"^helm: hull.horizontal_plane must be free to steer, got 'held'$"),
    ('config/autonaut5m.yaml', ['helm.lookahead_m=-1'], r'^helm.lookahead_m must be > 0'),
    ('config/autonaut5m.yaml', ['helm.station_method=drift'], r'^helm.station_method must be '
     r"one of \('circle', 'hold', 'auto'\)"),
    ('config/autonaut5m.yaml', ['helm.heading_gain=1'], r'helm.heading_gain'),
    ('config/autonaut5m.yaml', ['control.command_timeout_s=0', 'helm.lookahead_m=20'],
     r'^control.command_timeout_s must be > 0'),
    ('config/autonaut5m.yaml', ['helm.drift_correction=3'], r'helm.drift_correction'),
])
def test_bad_helm_keys_are_one_line_errors(config, overrides, match):
    with pytest.raises(TwinConfigError, match=match) as info:
        build_vessel(load_config(config, overrides))
    assert '\n' not in str(info.value)


def test_bad_helm_key_exits_2_before_anything_runs(capsys, tmp_path):
    code = main(['simulate', 'config/autonaut5m.yaml', '--set', 'helm.lookahead_m=-1',
                 '--out', str(tmp_path / 'out')])
    err = capsys.readouterr().err
    assert code == 2
    assert 'helm.lookahead_m must be > 0' in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / 'out').exists()


def test_build_helm_alone_takes_a_plan_and_the_config_step():
    cfg = load_config('config/autonaut5m.yaml')
    helm = build_helm(cfg, [PlanLeg(kind='goto', waypoints_m=((10.0, 0.0),), max_steps=5)])
    assert helm.dt_s == 0.015 and len(helm.plan) == 1


@pytest.mark.parametrize('kwargs, match', [
    (dict(kind='sail', max_steps=1), r"plan leg kind must be one of \('timed', 'goto'"),
    (dict(kind='goto', max_steps=1), r'plan leg goto: needs 1 waypoints, got 0$'),
    (dict(kind='timed', max_steps=0), r'plan leg max_steps must be an integer >= 1, got 0$'),
    (dict(kind='station_keep', waypoints_m=((0.0, 0.0),), max_steps=1, station_radius_m=-5.0),
     r'plan leg station_radius_m must be > 0 m, got -5.0$'),
])
def test_bad_plan_legs_are_one_line_errors(kwargs, match):
    with pytest.raises(TwinConfigError, match=match):
        PlanLeg(**kwargs)
