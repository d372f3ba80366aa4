"""Navigation sensors of the twin: odometry, an IMU and a GPS fix from the hull's exact state.

What a standard ASV autopilot consumes (nav_msgs/Odometry, sensor_msgs/Imu, sensor_msgs/NavSatFix)
made from the hull's signals at one macro step, with optional white Gaussian noise.

Frames (REP-103/REP-105, core/frames.py): ``odom`` is earth-fixed ENU at the start point, over
ground; ``base_link`` is the hull's body frame at the LCG, x forward, y to port, z up. The hull
model's horizontal-plane states (surge U, sway v, heave h) live in the *heading frame*: the odom
frame turned by the yaw psi about z, not pitched (linear seakeeping). The body frame is the
heading frame pitched by eta5 about its +y axis.

Pitch sign. The thesis' eta5 is bow DOWN positive about +y (thesis 3.1). In REP-103's
right-handed body frame (y to port) a positive rotation about +y turns +x toward -z, bow down:
the two agree, so eta5 is the REP-103 pitch with no change of sign. The rotation is
R = Rz(psi) Ry(eta5) (roll 0); a body point (x, 0, -d) sits at height h - x sin eta5 - d cos eta5,
exactly the foil pivot's height in core/hull.py (``_pivot_heave``, thesis eq. 3.27).

IMU: angular velocity in the body frame, omega_b = (-r sin eta5, eta5', r cos eta5) for yaw
rate r = psi' and roll 0 (the Euler-rate relation); linear_acceleration is the SPECIFIC FORCE
f = R^T (a - g) with g = (0, 0, -g) in odom, so an IMU at rest reads (0, 0, +g). The LCG's
acceleration in the heading frame is (U' - v r, v' + U r, h'') (the rotating frame's transport
terms; a steady current adds no acceleration).

Noise: each sensor's sample at step n draws from its own generator seeded by (seed, n, sensor),
so the numbers depend only on the step, never on timing or on which node runs first. The
covariance fields carry the configured variances (std^2); with no noise they are 0, meaning the
value is the simulated truth, exact.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Mapping

import numpy as np

from wavefoil_twin.core.environment import GRAVITY_M_S2
from wavefoil_twin.core.geodesy import ORIGIN_KEYS, GeoOrigin, geodetic_from_enu, origin_of
from wavefoil_twin.core.signals import HULL
from wavefoil_twin.errors import TwinConfigError

SENSORS = ('odom', 'imu', 'gps')
# the nominal rates [Hz] a rate left unset approaches from below (see period_steps)
# imu at 10 Hz by default: at 50 Hz a one-process graph runs at half the speed (each sample
# is a message to encode, record and count); an autopilot that needs more sets imu_rate_hz
NOMINAL_RATE_HZ = {'odom': 10.0, 'imu': 10.0, 'gps': 1.0}
# the clock may run this many steps ahead of a navigation node that samples every k-th step
# (it counts a sample as k steps done): at most half the lockstep topics' depth (ros/qos.py
# LOCKSTEP_DEPTH), so no hull sample the node still needs falls out of its queue
MAX_FASTEST_PERIOD = 32
# the hull signals the sensors read
INPUT_SIGNALS = (HULL.east_m, HULL.north_m, HULL.heave_m, HULL.pitch_rad, HULL.yaw_rad,
                 HULL.surge_speed_m_s, HULL.sway_speed_m_s, HULL.heave_rate_m_s,
                 HULL.pitch_rate_rad_s, HULL.yaw_rate_rad_s, HULL.velocity_east_m_s,
                 HULL.velocity_north_m_s, HULL.surge_accel_m_s2, HULL.sway_accel_m_s2,
                 HULL.heave_accel_m_s2)


@dataclass(frozen=True, kw_only=True)
class NoiseParams:
    """Standard deviations of the white Gaussian sensor noise (0: exact), SI units."""

    position_m: float = 0.0                  # odom pose x, y, z
    orientation_rad: float = 0.0             # odom and IMU roll, pitch, yaw
    linear_velocity_m_s: float = 0.0         # odom twist linear
    angular_velocity_rad_s: float = 0.0      # odom twist angular and IMU angular velocity
    linear_acceleration_m_s2: float = 0.0    # IMU specific force
    gps_horizontal_m: float = 0.0            # GPS east and north
    gps_vertical_m: float = 0.0              # GPS up

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0.0 <= v <= 1e3):
                raise TwinConfigError(f'navigation.noise.{f.name} must be in [0, 1000], got '
                                      f'{v!r}')

    @property
    def any(self) -> bool:
        return any(getattr(self, f.name) > 0.0 for f in fields(self))


@dataclass(frozen=True, kw_only=True)
class NavigationParams:
    """Rates [Hz] (None: the nominal rate rounded down to a divisor of the step rate), the
    geodetic origin of odom, the noise and its seed."""

    odom_rate_hz: float | None = None
    imu_rate_hz: float | None = None
    gps_rate_hz: float | None = None
    origin: GeoOrigin = field(default_factory=GeoOrigin)
    noise: NoiseParams = field(default_factory=NoiseParams)
    seed: int = 0
    g_m_s2: float = GRAVITY_M_S2


def period_steps(key: str, rate_hz: float | None, dt_s: float, nominal_hz: float) -> int:
    """Steps between two samples of a sensor at ``rate_hz`` on macro steps of ``dt_s`` [s].

    The rate must divide the step rate 1/dt (TwinConfigError naming ``key`` otherwise). None:
    the highest rate not above ``nominal_hz`` that divides it (the step rate if it is lower).
    """
    step_rate = 1.0 / dt_s
    if rate_hz is None:
        return max(1, math.ceil(step_rate / nominal_hz - 1e-9))
    if not (isinstance(rate_hz, (int, float)) and 0.0 < rate_hz <= step_rate * (1 + 1e-12)):
        raise TwinConfigError(f'{key} must be in (0, {step_rate:g}] Hz (the step rate 1/dt at '
                              f'dt {dt_s:g} s), got {rate_hz!r}')
    k = round(step_rate / rate_hz)
    if k < 1 or abs(k * rate_hz * dt_s - 1.0) > 1e-9:
        near = sorted({step_rate / max(1, math.floor(step_rate / rate_hz)),
                       step_rate / math.ceil(step_rate / rate_hz)})
        raise TwinConfigError(f'{key} must divide the step rate {step_rate:g} Hz (1/dt at dt '
                              f'{dt_s:g} s; nearest: {" or ".join(f"{r:g}" for r in near)} Hz), '
                              f'got {rate_hz!r}')
    return k


def periods(params: NavigationParams, dt_s: float) -> dict[str, int]:
    """{sensor: steps between its samples} for 'odom', 'imu' and 'gps'.

    The fastest sensor must sample at least every MAX_FASTEST_PERIOD steps: the graph's clock
    learns from it that the navigation node keeps up. Rates left unset keep to that on short
    steps (the IMU's, unset, samples every MAX_FASTEST_PERIOD steps at most); rates given that
    break it are a TwinConfigError.
    """
    out = {s: period_steps(f'navigation.{s}_rate_hz', getattr(params, f'{s}_rate_hz'), dt_s,
                           NOMINAL_RATE_HZ[s]) for s in SENSORS}
    if min(out.values()) > MAX_FASTEST_PERIOD and params.imu_rate_hz is None:
        out['imu'] = MAX_FASTEST_PERIOD
    if min(out.values()) > MAX_FASTEST_PERIOD:
        low = 1.0 / (dt_s * MAX_FASTEST_PERIOD)
        raise TwinConfigError(f'navigation: the fastest of odom_rate_hz, imu_rate_hz, '
                              f'gps_rate_hz must be >= {low:g} Hz (1/{MAX_FASTEST_PERIOD} of the '
                              f'step rate), got {1.0 / (dt_s * min(out.values())):g} Hz')
    return out



# -- rotations -------------------------------------------------------------------------------
def quaternion_xyzw(roll_rad: float, pitch_rad: float, yaw_rad: float
                    ) -> tuple[float, float, float, float]:
    """(x, y, z, w) of R = Rz(yaw) Ry(pitch) Rx(roll) (REP-103; pitch bow down +)."""
    sr, cr = math.sin(0.5 * roll_rad), math.cos(0.5 * roll_rad)
    sp, cp = math.sin(0.5 * pitch_rad), math.cos(0.5 * pitch_rad)
    sy, cy = math.sin(0.5 * yaw_rad), math.cos(0.5 * yaw_rad)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def euler_from_quaternion(q) -> tuple[float, float, float]:
    """(roll, pitch, yaw) [rad] of a unit quaternion (x, y, z, w), R = Rz Ry Rx."""
    x, y, z, w = q
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def rotate(q, v) -> tuple[float, float, float]:
    """The vector v turned by the unit quaternion q = (x, y, z, w): R(q) v."""
    x, y, z, w = q
    tx, ty, tz = 2.0 * (y * v[2] - z * v[1]), 2.0 * (z * v[0] - x * v[2]), \
        2.0 * (x * v[1] - y * v[0])
    return (v[0] + w * tx + y * tz - z * ty, v[1] + w * ty + z * tx - x * tz,
            v[2] + w * tz + x * ty - y * tx)


def heading_to_body(pitch_rad: float, v) -> tuple[float, float, float]:
    """A heading-frame vector in the body frame: Ry(pitch)^T v."""
    s, c = math.sin(pitch_rad), math.cos(pitch_rad)
    return c * v[0] - s * v[2], v[1], s * v[0] + c * v[2]


def world_to_heading(yaw_rad: float, v) -> tuple[float, float, float]:
    """An odom (ENU) vector in the heading frame: Rz(yaw)^T v."""
    s, c = math.sin(yaw_rad), math.cos(yaw_rad)
    return c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]


# -- the exact measurements --------------------------------------------------------------------
@dataclass(frozen=True)
class Odometry:
    position_m: tuple[float, float, float]            # odom (ENU, over ground)
    euler_rad: tuple[float, float, float]             # roll, pitch, yaw
    linear_m_s: tuple[float, float, float]            # base_link, over ground
    angular_rad_s: tuple[float, float, float]         # base_link


@dataclass(frozen=True)
class Imu:
    euler_rad: tuple[float, float, float]             # orientation in ENU
    angular_rad_s: tuple[float, float, float]         # body frame
    specific_force_m_s2: tuple[float, float, float]   # body frame, +g up at rest


@dataclass(frozen=True)
class Fix:
    latitude_deg: float
    longitude_deg: float
    altitude_m: float                                 # WGS-84 ellipsoidal height


def body_rates(s: Mapping[str, float]) -> tuple[float, float, float]:
    """Angular velocity [rad/s] in the body frame from pitch rate and yaw rate (roll 0)."""
    q, r = s[HULL.pitch_rad], s[HULL.yaw_rate_rad_s]
    return -r * math.sin(q), s[HULL.pitch_rate_rad_s], r * math.cos(q)


def odometry(s: Mapping[str, float]) -> Odometry:
    """Pose over ground in odom, velocity over ground and rates in base_link."""
    q, psi = s[HULL.pitch_rad], s[HULL.yaw_rad]
    ground = (s[HULL.velocity_east_m_s], s[HULL.velocity_north_m_s], s[HULL.heave_rate_m_s])
    return Odometry((s[HULL.east_m], s[HULL.north_m], s[HULL.heave_m]), (0.0, q, psi),
                    heading_to_body(q, world_to_heading(psi, ground)), body_rates(s))


def imu(s: Mapping[str, float], g_m_s2: float) -> Imu:
    """Orientation, body rates and specific force of an IMU at the LCG."""
    u, v, r = s[HULL.surge_speed_m_s], s[HULL.sway_speed_m_s], s[HULL.yaw_rate_rad_s]
    accel = (s[HULL.surge_accel_m_s2] - v * r, s[HULL.sway_accel_m_s2] + u * r,
             s[HULL.heave_accel_m_s2] + g_m_s2)
    q = s[HULL.pitch_rad]
    return Imu((0.0, q, s[HULL.yaw_rad]), body_rates(s), heading_to_body(q, accel))


def fix(origin: GeoOrigin, s: Mapping[str, float]) -> Fix:
    """WGS-84 position of the LCG (core/geodesy)."""
    return Fix(*geodetic_from_enu(origin, s[HULL.east_m], s[HULL.north_m], s[HULL.heave_m]))


# -- noise ------------------------------------------------------------------------------------
def _rng(seed: int, step: int, sensor: str) -> np.random.Generator:
    return np.random.default_rng((seed, step, SENSORS.index(sensor)))


def _plus(values, std: float, draws) -> tuple[float, ...]:
    return tuple(float(a + std * d) for a, d in zip(values, draws)) if std else tuple(values)


class SensorModel:
    """The three sensors with their noise: ``sample(sensor, step, signals)``."""

    def __init__(self, params: NavigationParams):
        self.params = params
        self.noise = params.noise

    def odometry(self, step: int, s: Mapping[str, float]) -> Odometry:
        exact = odometry(s)
        n = self.noise
        if not n.any:
            return exact
        d = _rng(self.params.seed, step, 'odom').standard_normal(12)
        return Odometry(_plus(exact.position_m, n.position_m, d[0:3]),
                        _plus(exact.euler_rad, n.orientation_rad, d[3:6]),
                        _plus(exact.linear_m_s, n.linear_velocity_m_s, d[6:9]),
                        _plus(exact.angular_rad_s, n.angular_velocity_rad_s, d[9:12]))

    def imu(self, step: int, s: Mapping[str, float]) -> Imu:
        exact = imu(s, self.params.g_m_s2)
        n = self.noise
        if not n.any:
            return exact
        d = _rng(self.params.seed, step, 'imu').standard_normal(9)
        return Imu(_plus(exact.euler_rad, n.orientation_rad, d[0:3]),
                   _plus(exact.angular_rad_s, n.angular_velocity_rad_s, d[3:6]),
                   _plus(exact.specific_force_m_s2, n.linear_acceleration_m_s2, d[6:9]))

    def fix(self, step: int, s: Mapping[str, float]) -> Fix:
        n = self.noise
        e, nn, u = s[HULL.east_m], s[HULL.north_m], s[HULL.heave_m]
        if n.gps_horizontal_m or n.gps_vertical_m:
            d = _rng(self.params.seed, step, 'gps').standard_normal(3)
            e += n.gps_horizontal_m * float(d[0])
            nn += n.gps_horizontal_m * float(d[1])
            u += n.gps_vertical_m * float(d[2])
        return Fix(*geodetic_from_enu(self.params.origin, e, nn, u))

    # covariances: row-major diagonals of the variances (0 = exact)
    def odometry_covariance(self) -> tuple[list[float], list[float]]:
        n = self.noise
        pose = _diagonal([n.position_m] * 3 + [n.orientation_rad] * 3)
        twist = _diagonal([n.linear_velocity_m_s] * 3 + [n.angular_velocity_rad_s] * 3)
        return pose, twist

    def imu_covariance(self) -> tuple[list[float], list[float], list[float]]:
        n = self.noise
        return (_diagonal([n.orientation_rad] * 3), _diagonal([n.angular_velocity_rad_s] * 3),
                _diagonal([n.linear_acceleration_m_s2] * 3))

    def fix_covariance(self) -> list[float]:
        n = self.noise
        return _diagonal([n.gps_horizontal_m, n.gps_horizontal_m, n.gps_vertical_m])


def _diagonal(stds) -> list[float]:
    k = len(stds)
    out = [0.0] * (k * k)
    for i, sd in enumerate(stds):
        out[i * k + i] = float(sd) ** 2
    return out


def navigation_params(cfg: Mapping) -> NavigationParams | None:
    """The ``navigation`` section of a checked run config (sim/config.py), None when
    ``navigation.enabled`` is false. Unset keys take NavigationParams' and GeoOrigin's
    defaults; g is the environment's."""
    nav = dict(cfg.get('navigation') or {})
    if not nav.pop('enabled', True):
        return None
    origin = origin_of(nav)
    for key in ORIGIN_KEYS.values():
        nav.pop(key, None)
    noise = NoiseParams(**(nav.pop('noise', None) or {}))
    g = (cfg.get('environment') or {}).get('g_m_s2', GRAVITY_M_S2)
    return NavigationParams(origin=origin, noise=noise, g_m_s2=float(g), **nav)
