"""Navigation sensors (core/navigation.py): odometry, IMU and GPS against the hull's physics.

The references are independent of the code under test: quaternion rotations instead of the
heading/body matrices, finite differences of the recorded velocities instead of the hull's
accelerations, core/hull.py's pivot kinematics for the pitch sign, a small-offset meridian /
prime-vertical formula for the GPS.
"""
import math

import numpy as np
import pytest
from rclpy.serialization import deserialize_message

from wavefoil_twin.core import navigation as nav
from wavefoil_twin.core.geodesy import GeoOrigin, geodetic_from_enu, metres_per_degree
from wavefoil_twin.core.hull import _pivot_heave
from wavefoil_twin.core.signals import HULL
from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.ros import cdr, qos
from wavefoil_twin.ros.codec import NavigationCodec
from wavefoil_twin.ros.topics import nav_topic, pose_quaternion
from wavefoil_twin.sim import engine
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_steppers

G = 9.81
# oblique seas, a current and the rudder over: pitch, yaw rate, sway and set all non-zero
OPEN_WATER = ['hull.initial_heading_deg=200', 'waves.relative_heading_deg=125',
              'current.speed_m_s=0.05', 'current.direction_to_deg=30', 'rudder.x_m=-0.86',
              'rudder.chord_m=0.09', 'rudder.span_m=0.18', 'rudder.angle_deg=15']


@pytest.fixture(scope='module')
def turning():
    """An 8 s FLEUR run in oblique waves, turning, with a current (engine, dt 0.01)."""
    return engine.run(build_steppers(load_config('config/fleur.yaml', OPEN_WATER)), 8.0, 0.01)


def row(ts, k: int) -> dict:
    return {n: float(ts[n][k]) for n in ts.names}


def conj(q):
    return (-q[0], -q[1], -q[2], q[3])


def test_turning_run_moves_every_degree_of_freedom(turning):
    s = row(turning, 700)
    for name in (HULL.pitch_rad, HULL.yaw_rate_rad_s, HULL.sway_speed_m_s,
                 HULL.pitch_rate_rad_s, HULL.heave_accel_m_s2):
        assert abs(s[name]) > 1e-4, name


def test_odom_pose_is_the_hulls_exact_signals_through_the_message(turning):
    from nav_msgs.msg import Odometry
    model = nav.SensorModel(nav.NavigationParams())
    codec = NavigationCodec(nav_topic('odom'), model)
    for k in (0, 333, 799):
        s = row(turning, k)
        m = deserialize_message(codec.encode(k * 10_000_000, k, s), Odometry)
        p = m.pose.pose.position
        assert (p.x, p.y, p.z) == (s[HULL.east_m], s[HULL.north_m], s[HULL.heave_m])
        assert m.header.frame_id == 'odom' and m.child_frame_id == 'base_link'
        assert m.header.stamp.sec * 10**9 + m.header.stamp.nanosec == k * 10_000_000
        o = m.pose.pose.orientation
        roll, pitch, yaw = nav.euler_from_quaternion((o.x, o.y, o.z, o.w))
        assert roll == pytest.approx(0.0, abs=1e-15)
        assert pitch == pytest.approx(s[HULL.pitch_rad], abs=1e-15)
        assert yaw == pytest.approx(math.remainder(s[HULL.yaw_rad], math.tau), abs=1e-14)
        assert list(m.pose.covariance) == [0.0] * 36 == list(m.twist.covariance)


@pytest.mark.parametrize('yaw', [-3.0, -1.2, 0.0, 0.4, math.pi / 2, 2.9])
@pytest.mark.parametrize('pitch', [-0.4, -0.05, 0.0, 0.02, 0.3])
def test_quaternion_round_trips_yaw_and_pitch(yaw, pitch):
    q = nav.quaternion_xyzw(0.0, pitch, yaw)
    assert math.fsum(c * c for c in q) == pytest.approx(1.0, abs=1e-15)
    roll, p, y = nav.euler_from_quaternion(q)
    assert (roll, p, y) == pytest.approx((0.0, pitch, yaw), abs=1e-14)
    assert pose_quaternion(pitch, yaw) == pytest.approx(q, abs=0.0)   # one rotation for both
    # bow down for a positive thesis pitch: the body x axis turns toward -z, along the yaw
    bx = nav.rotate(q, (1.0, 0.0, 0.0))
    assert bx == pytest.approx((math.cos(pitch) * math.cos(yaw),
                                math.cos(pitch) * math.sin(yaw), -math.sin(pitch)), abs=1e-15)


@pytest.mark.parametrize('pitch', [-0.2, 0.1, 0.35])
def test_pitch_sign_is_the_hull_models_pivot_kinematics(pitch):
    """A foil pivot (x, 0, -d) in base_link lands where core/hull.py puts it (eq. 3.27)."""
    heave = 0.013
    for x, d in ((1.2, 0.25), (-1.2, 0.25), (0.3, 0.6)):
        z = nav.rotate(nav.quaternion_xyzw(0.0, pitch, 0.7), (x, 0.0, -d))[2] + heave
        ref, _ = _pivot_heave(x, d, heave, 0.0, 0.0, math.sin(pitch), math.cos(pitch))
        assert z == pytest.approx(ref, abs=1e-15)


def test_imu_at_rest_in_calm_water_reads_plus_g_up():
    cfg = load_config('config/fleur.yaml', ['waves.amplitude_m=0', 'hull.initial_speed_m_s=0',
                                            'hull.initial_heading_deg=200'])
    ts = engine.run(build_steppers(cfg), 2.0, 0.01)
    for k in (0, 100, 200):
        m = nav.imu(row(ts, k), G)
        assert m.specific_force_m_s2 == pytest.approx((0.0, 0.0, G), abs=1e-12)
        assert m.angular_rad_s == pytest.approx((0.0, 0.0, 0.0), abs=1e-15)


@pytest.mark.parametrize('pitch', [-0.3, 0.05, 0.4])
def test_specific_force_of_a_pitched_hull_at_rest_rotates_with_it(pitch):
    s = dict.fromkeys(nav.INPUT_SIGNALS, 0.0)
    s[HULL.pitch_rad], s[HULL.yaw_rad] = pitch, 1.1
    f = nav.imu(s, G).specific_force_m_s2
    assert f == pytest.approx((-G * math.sin(pitch), 0.0, G * math.cos(pitch)), abs=1e-14)
    q = nav.quaternion_xyzw(0.0, pitch, 1.1)
    assert f == pytest.approx(nav.rotate(conj(q), (0.0, 0.0, G)), abs=1e-14)
    assert nav.rotate(q, f) == pytest.approx((0.0, 0.0, G), abs=1e-14)  # back in ENU: up


def test_specific_force_is_the_acceleration_over_ground_less_gravity_in_the_body(turning):
    """Finite differences of the recorded velocity over ground (a steady current adds none)
    rotated into base_link by the quaternion: the hull's transport terms (U' - v r, v' + U r)
    and its pitch included."""
    dt = 0.01
    ve, vn = turning[HULL.velocity_east_m_s], turning[HULL.velocity_north_m_s]
    vz = turning[HULL.heave_rate_m_s]
    worst, scale = 0.0, 0.0
    for k in range(300, 790, 7):
        a = [(v[k + 1] - v[k - 1]) / (2 * dt) for v in (ve, vn, vz)]
        s = row(turning, k)
        q = nav.quaternion_xyzw(0.0, s[HULL.pitch_rad], s[HULL.yaw_rad])
        ref = nav.rotate(conj(q), (a[0], a[1], a[2] + G))
        got = nav.imu(s, G).specific_force_m_s2
        worst = max(worst, max(abs(g - r) for g, r in zip(got, ref)))
        scale = max(scale, abs(ref[0]), abs(ref[1]), abs(ref[2] - G))
    assert scale > 0.05                   # the hull really accelerates
    assert worst < 3e-3 * scale + 1e-5       # without the transport terms: 3e-2


def test_body_rates_and_velocity_over_ground_in_base_link(turning):
    for k in (250, 555, 780):
        s = row(turning, k)
        q = nav.quaternion_xyzw(0.0, s[HULL.pitch_rad], s[HULL.yaw_rad])
        # omega = yaw rate about odom z plus pitch rate about the yawed y axis
        yaw_axis_y = nav.rotate(nav.quaternion_xyzw(0.0, 0.0, s[HULL.yaw_rad]), (0, 1, 0))
        w_world = [s[HULL.pitch_rate_rad_s] * c for c in yaw_axis_y]
        w_world[2] += s[HULL.yaw_rate_rad_s]
        o = nav.odometry(s)
        assert o.angular_rad_s == pytest.approx(nav.rotate(conj(q), w_world), abs=1e-15)
        assert nav.imu(s, G).angular_rad_s == o.angular_rad_s
        v_world = (s[HULL.velocity_east_m_s], s[HULL.velocity_north_m_s], s[HULL.heave_rate_m_s])
        assert o.linear_m_s == pytest.approx(nav.rotate(conj(q), v_world), abs=1e-15)


def test_twist_without_current_or_pitch_is_surge_sway_heave_rate():
    s = dict.fromkeys(nav.INPUT_SIGNALS, 0.0)
    u, v, w, psi = 0.8, -0.07, 0.02, 2.2
    s.update({HULL.surge_speed_m_s: u, HULL.sway_speed_m_s: v, HULL.heave_rate_m_s: w,
              HULL.yaw_rad: psi, HULL.velocity_east_m_s: u * math.cos(psi) - v * math.sin(psi),
              HULL.velocity_north_m_s: u * math.sin(psi) + v * math.cos(psi)})
    assert nav.odometry(s).linear_m_s == pytest.approx((u, v, w), abs=1e-15)


@pytest.mark.parametrize('east,north', [(0.0, 0.0), (120.0, -35.0), (-80.0, 250.0)])
def test_gps_fix_against_geodesy_and_a_small_offset_formula(east, north):
    origin = GeoOrigin(latitude_deg=50.70, longitude_deg=-0.80, altitude_m=12.0)
    s = dict.fromkeys(nav.INPUT_SIGNALS, 0.0)
    s.update({HULL.east_m: east, HULL.north_m: north, HULL.heave_m: 0.04})
    f = nav.SensorModel(nav.NavigationParams(origin=origin)).fix(17, s)
    assert (f.latitude_deg, f.longitude_deg, f.altitude_m) == geodetic_from_enu(
        origin, east, north, 0.04)
    m_lat, m_lon = metres_per_degree(50.70)
    # first order plus the leading second-order terms of the tangent plane: a straight line
    # east leaves the parallel toward the equator, and a parallel further north is shorter;
    # what is left (M's change with latitude, third order) is under 1e-9 deg, 0.1 mm, at 260 m
    # (the plane is at the origin's height h: radii M + h and N + h)
    t, c = math.tan(math.radians(50.70)), math.cos(math.radians(50.70))
    m_r, n_r = math.degrees(m_lat) + 12.0, math.degrees(m_lon) / c + 12.0
    lat = 50.70 + math.degrees(north / m_r - east ** 2 * t / (2 * m_r * n_r))
    lon = -0.80 + math.degrees(east / (n_r * c) * (1 + north * t / m_r))
    assert f.latitude_deg == pytest.approx(lat, abs=1e-9)
    assert f.longitude_deg == pytest.approx(lon, abs=1e-9)
    assert abs(f.latitude_deg - (50.70 + north / m_lat)) < 2e-8   # first order: 2 mm
    drop = (east ** 2 + north ** 2) / (2 * 6.371e6)          # the tangent plane's rise
    assert f.altitude_m == pytest.approx(12.04 + drop, abs=2e-3)


def test_gps_message_status_and_covariance_type():
    from sensor_msgs.msg import NavSatFix, NavSatStatus
    p = nav.NavigationParams(noise=nav.NoiseParams(gps_horizontal_m=2.0, gps_vertical_m=5.0))
    codec = NavigationCodec(nav_topic('gps'), nav.SensorModel(p))
    m = deserialize_message(codec.encode(0, 0, dict.fromkeys(nav.INPUT_SIGNALS, 0.0)),
                            NavSatFix)
    assert m.status.status == NavSatStatus.STATUS_FIX
    assert m.status.service == NavSatStatus.SERVICE_GPS
    assert m.position_covariance_type == NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
    assert list(m.position_covariance) == [4.0, 0, 0, 0, 4.0, 0, 0, 0, 25.0]


@pytest.mark.parametrize('dt,rate,period', [(0.01, 10.0, 10), (0.01, 100.0, 1), (0.01, 0.5, 200),
                                            (0.02, 25.0, 2), (0.005, 40.0, 5), (0.015, None, 7)])
def test_rate_is_a_whole_number_of_steps(dt, rate, period):
    assert nav.period_steps('navigation.odom_rate_hz', rate, dt, 10.0) == period


@pytest.mark.parametrize('rate', [30.0, 7.0, 101.0, 0.0, -5.0, 0.3])
def test_a_rate_that_does_not_divide_the_step_rate_is_refused(rate):
    with pytest.raises(TwinConfigError, match=r'^navigation\.imu_rate_hz must .*got ') as e:
        load_config('config/fleur.yaml', [f'navigation.imu_rate_hz={rate}'])
    assert '\n' not in str(e.value)


def test_defaults_at_the_shipped_steps():
    p = nav.navigation_params(load_config('config/fleur.yaml'))
    assert nav.periods(p, 0.01) == {'odom': 10, 'imu': 10, 'gps': 100}
    assert nav.periods(p, 0.05) == {'odom': 2, 'imu': 2, 'gps': 20}
    # a short step: the unset IMU rate rises to 1/32 of the step rate (the clock's bound)
    assert nav.periods(p, 0.001) == {'odom': 100, 'imu': 32, 'gps': 1000}
    assert nav.MAX_FASTEST_PERIOD <= qos.LOCKSTEP_DEPTH // 2


@pytest.mark.parametrize('override,match', [
    ('navigation.rate_hz=10', r"unknown config key 'navigation\.rate_hz'"),
    ('navigation.noise.position_m=-0.1', r'navigation\.noise\.position_m must be in \[0, 1000\]'),
    ('navigation.origin_latitude_deg=95', r'navigation\.origin_latitude_deg must be in'),
    ('navigation.seed=-1', r'navigation\.seed must be in'),
    ('navigation.gps_rate_hz=fast', r'navigation\.gps_rate_hz must be of type float or null'),
])
def test_bad_navigation_keys_give_one_line(override, match):
    with pytest.raises(TwinConfigError, match=match) as e:
        load_config('config/fleur.yaml', [override])
    assert '\n' not in str(e.value)


def test_too_slow_for_the_clocks_barrier_is_refused():
    with pytest.raises(TwinConfigError, match=r'the fastest of .* must be >= 3\.125 Hz'):
        load_config('config/fleur.yaml', ['navigation.odom_rate_hz=1',
                                          'navigation.imu_rate_hz=2'])


def test_disabled_navigation_has_no_params():
    assert nav.navigation_params(load_config('config/fleur.yaml',
                                             ['navigation.enabled=false'])) is None


NOISE = nav.NoiseParams(position_m=0.5, orientation_rad=0.01, linear_velocity_m_s=0.05,
                        angular_velocity_rad_s=0.002, linear_acceleration_m_s2=0.03,
                        gps_horizontal_m=2.5, gps_vertical_m=4.0)


def _decoded(sensor, params, steps, s):
    codec = NavigationCodec(nav_topic(sensor), nav.SensorModel(params))
    return np.array([codec.decode(codec.encode(k * 10_000_000, k, s))[1] for k in steps])


def test_noise_std_and_covariance_match_the_configured_values():
    s = dict.fromkeys(nav.INPUT_SIGNALS, 0.0)
    s.update({HULL.east_m: 3.0, HULL.pitch_rad: 0.1, HULL.yaw_rad: 0.5})
    p = nav.NavigationParams(noise=NOISE, seed=7)
    steps = range(4000)
    slots = cdr.NAV_SLOTS
    odom = _decoded('odom', p, steps, s)
    imu = _decoded('imu', p, steps, s)

    def col(values, type_name, slot):
        return values[:, slots[type_name].index(slot)]

    checks = [(odom, cdr.ODOMETRY, 'pose.pose.position.x', NOISE.position_m, 'pose.covariance.0'),
              (odom, cdr.ODOMETRY, 'twist.twist.linear.y', NOISE.linear_velocity_m_s,
               'twist.covariance.7'),
              (odom, cdr.ODOMETRY, 'twist.twist.angular.z', NOISE.angular_velocity_rad_s,
               'twist.covariance.35'),
              (imu, cdr.IMU, 'linear_acceleration.z', NOISE.linear_acceleration_m_s2,
               'linear_acceleration_covariance.8'),
              (imu, cdr.IMU, 'angular_velocity.x', NOISE.angular_velocity_rad_s,
               'angular_velocity_covariance.0')]
    for values, type_name, slot, std, cov in checks:
        x = col(values, type_name, slot)
        assert np.std(x) == pytest.approx(std, rel=0.04), slot
        assert np.all(col(values, type_name, cov) == std ** 2), cov
    # orientation noise: recovered from the quaternions
    pitches = [nav.euler_from_quaternion(q)[1] for q in odom[:, 3:7]]
    assert np.std(pitches) == pytest.approx(NOISE.orientation_rad, rel=0.04)
    assert np.mean(pitches) == pytest.approx(0.1, abs=5e-4)
    gps = _decoded('gps', p, steps, s)
    m_lat, m_lon = metres_per_degree(50.70)
    assert np.std(gps[:, 1] * m_lon) == pytest.approx(NOISE.gps_horizontal_m, rel=0.04)
    assert np.std(gps[:, 0] * m_lat) == pytest.approx(NOISE.gps_horizontal_m, rel=0.04)
    assert np.std(gps[:, 2]) == pytest.approx(NOISE.gps_vertical_m, rel=0.04)
    assert list(gps[0, 3:]) == [6.25, 0, 0, 0, 6.25, 0, 0, 0, 16.0]


def test_noise_depends_only_on_seed_step_and_sensor():
    s = dict.fromkeys(nav.INPUT_SIGNALS, 0.0)
    p = nav.NavigationParams(noise=NOISE, seed=3)
    a = _decoded('odom', p, [5, 6, 900], s)
    b = _decoded('odom', p, [900, 6, 5], s)[::-1]        # another order: the same samples
    assert a.tobytes() == b.tobytes()
    assert not np.array_equal(a[0], a[1])
    other = _decoded('odom', nav.NavigationParams(noise=NOISE, seed=4), [5], s)
    assert not np.array_equal(a[0], other[0])
    assert not np.array_equal(_decoded('imu', p, [5], s)[0, 13:16], a[0, 0:3])


@pytest.mark.parametrize('sensor', nav.SENSORS)
def test_navigation_bytes_are_canonical_cdr_of_rclpys_message(sensor):
    """What rclpy serializes for the same message, made canonical (bags/rosbag2.py), is the
    encoder's output byte for byte."""
    from rclpy.serialization import serialize_message

    from wavefoil_twin.bags.rosbag2 import canonical_cdr
    from wavefoil_twin.ros.nodes.lockstep import message_class
    topic = nav_topic(sensor)
    codec = NavigationCodec(topic, nav.SensorModel(nav.NavigationParams(noise=NOISE, seed=2)))
    s = {name: 0.1 * (i + 1) for i, name in enumerate(nav.INPUT_SIGNALS)}
    data = codec.encode(7_000_000_123, 12, s)
    message = deserialize_message(data, message_class(topic.type_name))
    assert canonical_cdr(topic.type_name, serialize_message(message)) == data
