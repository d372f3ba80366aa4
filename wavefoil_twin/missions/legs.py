"""Navigating mission legs: `goto`, `route`, `station_keep` and a timed leg's heading.

A leg is one of (keys in a mission file's ``legs`` entry)::

    duration_s: 60                         # timed: runs this long (as before)
    heading_deg: 45                        #   optional: the compass heading the helm holds
    goto: {east_m: 20, north_m: 5}         # to a point (or {lat_deg: .., lon_deg: ..})
    route: [{east_m: 10, north_m: 0}, {lat_deg: 50.7001, lon_deg: -0.7998}]   # waypoints
    station_keep: {east_m: 20, north_m: 5, radius_m: 2, method: hold, duration_s: 60}
    time_limit_s: 120                      # goto / route / station_keep: the latest end
    waypoint_radius_m: 0.5                 # goto / route: a waypoint is reached this close
                                           # (default: the helm's acceptance radius)

A goto or route leg ends on arrival at its (last) waypoint, a station_keep leg once it has
kept station for its ``duration_s`` (counted from first entering the radius), each at its
``time_limit_s`` at the latest. Points in lat/lon are WGS-84 and go into the run's local ENU
frame (metres east and north of the start point) through ``core.geodesy`` from the vessel
config's ``navigation.origin_latitude_deg`` / ``origin_longitude_deg`` (default: GeoOrigin's).
``method`` is the helm's station keeping: ``circle`` (orbit the point), ``hold`` (face the
waves and let the PTO damping balance the drift, thesis 5.6.6) or ``auto`` (hold when the sea
allows it, circle otherwise).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from wavefoil_twin.core.frames import yaw_from_compass_deg
from wavefoil_twin.core.geodesy import (
    GeoOrigin,
    check_latitude,
    check_longitude,
    enu_from_geodetic,
)
from wavefoil_twin.core.helm import STATION_METHODS
from wavefoil_twin.errors import TwinConfigError, is_number, shown

NAVIGATING = ('goto', 'route', 'station_keep')
MAX_POINT_DISTANCE_M = 100_000.0     # from the origin: the flat local frame's reach
MAX_RADIUS_M = 10_000.0
MAX_ROUTE_POINTS = 200
POINT_KEYS = ('east_m', 'north_m', 'lat_deg', 'lon_deg')
STATION_KEYS = POINT_KEYS + ('radius_m', 'method', 'duration_s')


@dataclass(frozen=True)
class Navigation:
    """What a leg asks of the helm (ENU metres from the start point, radians)."""

    kind: str = 'timed'                              # core.helm.LEG_KINDS
    waypoints_m: tuple[tuple[float, float], ...] = ()
    acceptance_radius_m: float | None = None         # None: the helm's default
    station_radius_m: float | None = None
    station_method: str | None = None
    station_duration_s: float = 0.0
    heading_rad: float | None = None                 # timed leg: the ENU yaw to hold

    @property
    def steers(self) -> bool:
        """Whether the leg needs a helm."""
        return self.kind != 'timed' or self.heading_rad is not None


def _err(source: str, key: str, text: str) -> TwinConfigError:
    return TwinConfigError(f'{source}: {key}{text}')


def origin_of(cfg: Mapping) -> GeoOrigin:
    """The geodetic origin of the run's local frame: the config's ``navigation`` section's
    ``origin_latitude_deg`` / ``origin_longitude_deg`` (/ ``origin_altitude_m``), else the
    GeoOrigin defaults."""
    nav = dict(cfg.get('navigation') or {})
    default = GeoOrigin()
    return GeoOrigin(latitude_deg=nav.get('origin_latitude_deg', default.latitude_deg),
                     longitude_deg=nav.get('origin_longitude_deg', default.longitude_deg),
                     altitude_m=nav.get('origin_altitude_m', default.altitude_m))


def _number(source: str, key: str, value: Any) -> float:
    if not is_number(value, finite=True):
        raise _err(source, key, f' must be a finite number, got {shown(value)}')
    return float(value)


def parse_point(source: str, where: str, spec: Any, origin: GeoOrigin,
                extra: tuple[str, ...] = ()) -> tuple[float, float]:
    """(east, north) [m] of a point given as {east_m, north_m} or {lat_deg, lon_deg}."""
    allowed = POINT_KEYS + extra
    if not isinstance(spec, Mapping):
        raise _err(source, where, f' must be a mapping with east_m/north_m or lat_deg/lon_deg, '
                   f'got {shown(spec)}')
    for key in spec:
        if key not in allowed:
            raise _err(source, f'{where}.{key}', f': unknown key; allowed here: '
                       f'{sorted(allowed)}')
    enu = [k for k in ('east_m', 'north_m') if k in spec]
    geo = [k for k in ('lat_deg', 'lon_deg') if k in spec]
    if enu and geo:
        raise _err(source, where, ': give east_m/north_m or lat_deg/lon_deg, not both')
    if geo:
        for key in ('lat_deg', 'lon_deg'):
            if key not in spec:
                raise _err(source, f'{where}.{key}', ': missing (a point in lat/lon needs '
                           'lat_deg and lon_deg)')
        try:
            lat = check_latitude(f'{where}.lat_deg', spec['lat_deg'])
            lon = check_longitude(f'{where}.lon_deg', spec['lon_deg'])
        except TwinConfigError as exc:
            raise TwinConfigError(f'{source}: {exc}') from None
        east, north, _ = enu_from_geodetic(origin, lat, lon)
        far = math.hypot(east, north)
        if far > MAX_POINT_DISTANCE_M:
            raise _err(source, f'{where}.lat_deg', f' {lat!r} / lon_deg {lon!r} is '
                       f'{far / 1000:.1f} km from the origin ({origin.latitude_deg!r} N, '
                       f'{origin.longitude_deg!r} E, navigation.origin_*); at most '
                       f'{MAX_POINT_DISTANCE_M / 1000:g} km')
        return east, north
    for key in ('east_m', 'north_m'):
        if key not in spec:
            raise _err(source, f'{where}.{key}', ': missing (a point needs east_m and north_m, '
                       'or lat_deg and lon_deg)')
    east = _number(source, f'{where}.east_m', spec['east_m'])
    north = _number(source, f'{where}.north_m', spec['north_m'])
    for key, v in (('east_m', east), ('north_m', north)):
        if abs(v) > MAX_POINT_DISTANCE_M:
            raise _err(source, f'{where}.{key}', f' must be in [-{MAX_POINT_DISTANCE_M:g}, '
                       f'{MAX_POINT_DISTANCE_M:g}] m, got {shown(v)}')
    return east, north


def _radius(source: str, key: str, value: Any) -> float:
    if not (is_number(value, finite=True) and 0.0 < value <= MAX_RADIUS_M):
        raise _err(source, key, f' must be in (0, {MAX_RADIUS_M:g}] m, got {shown(value)}')
    return float(value)


def _route(source: str, where: str, spec: Any, origin: GeoOrigin) -> tuple:
    if not isinstance(spec, list) or not 1 <= len(spec) <= MAX_ROUTE_POINTS:
        size = f'{len(spec)} points' if isinstance(spec, list) else shown(spec)
        raise _err(source, where, f' must be a list of 1 to {MAX_ROUTE_POINTS} points '
                   f'({{east_m, north_m}} or {{lat_deg, lon_deg}}), got {size}')
    return tuple(parse_point(source, f'{where}[{i}]', p, origin) for i, p in enumerate(spec))


def _station(source: str, where: str, spec: Any, origin: GeoOrigin,
             time_limit_s: float) -> dict:
    point = parse_point(source, where, spec, origin, extra=('radius_m', 'method', 'duration_s'))
    for key in ('radius_m', 'duration_s'):
        if key not in spec:
            raise _err(source, f'{where}.{key}', ': missing (station_keep needs a point, '
                       'radius_m and duration_s; method optional, default auto)')
    radius = _radius(source, f'{where}.radius_m', spec['radius_m'])
    method = spec.get('method', 'auto')
    if method not in STATION_METHODS:
        raise _err(source, f'{where}.method', f' must be one of {STATION_METHODS}, '
                   f'got {shown(method)}')
    kept = spec['duration_s']
    if not (is_number(kept, finite=True) and 0.0 < kept <= time_limit_s):
        raise _err(source, f'{where}.duration_s', f' must be in (0, time_limit_s = '
                   f'{time_limit_s:g}] s, got {shown(kept)}')
    return {'waypoints_m': (point,), 'station_radius_m': radius, 'station_method': method,
            'station_duration_s': float(kept)}


def leg_kind(source: str, where: str, raw: Mapping) -> str:
    """Which kind of leg ``raw`` is; at most one of goto, route, station_keep."""
    given = [k for k in NAVIGATING if k in raw]
    if len(given) > 1:
        raise _err(source, where, f': give one of goto, route and station_keep, not '
                   f'{" and ".join(given)}')
    return given[0] if given else 'timed'


def leg_time_s(source: str, where: str, raw: Mapping, kind: str) -> float:
    """The leg's length on the schedule: a timed leg's duration_s, else its time_limit_s."""
    key, other = ('duration_s', 'time_limit_s') if kind == 'timed' else \
        ('time_limit_s', 'duration_s')
    if other in raw:
        text = (f': a timed leg runs duration_s; time_limit_s is for {"/".join(NAVIGATING)} '
                'legs' if kind == 'timed' else
                f': a {kind} leg ends on arrival or at its time_limit_s (s > 0), not after a '
                'duration_s' + (' (station_keep.duration_s: the time kept)'
                                 if kind == 'station_keep' else ''))
        raise _err(source, f'{where}.{other}', text)
    if key not in raw:
        text = (' (leg duration in s, > 0)' if kind == 'timed' else
                f' (s, > 0): a {kind} leg ends on arrival or at this time limit')
        raise _err(source, f'{where}.{key}', f': missing{text}')
    value = raw[key]
    if not (is_number(value, finite=True) and value > 0.0):
        raise _err(source, f'{where}.{key}', f' must be a number > 0, got {shown(value)}')
    return float(value)


def parse_navigation(source: str, where: str, raw: Mapping, kind: str, time_s: float,
                     origin: GeoOrigin) -> Navigation:
    """The leg's Navigation (``raw`` already checked for unknown keys, ``time_s`` its length
    on the schedule)."""
    acceptance = raw.get('waypoint_radius_m')
    if acceptance is not None:
        if kind not in ('goto', 'route'):
            raise _err(source, f'{where}.waypoint_radius_m', ': only for goto and route legs '
                       '(station_keep has radius_m)')
        acceptance = _radius(source, f'{where}.waypoint_radius_m', acceptance)
    heading = raw.get('heading_deg')
    if heading is not None:
        if kind != 'timed':
            raise _err(source, f'{where}.heading_deg', f': only for timed legs (a {kind} leg '
                       'steers to its points)')
        if not (is_number(heading, finite=True) and 0.0 <= heading < 360.0):
            raise _err(source, f'{where}.heading_deg', f' must be a compass heading in '
                       f'[0, 360) deg, got {shown(heading)}')
        heading = yaw_from_compass_deg(float(heading))
    if kind == 'goto':
        return Navigation(kind=kind, acceptance_radius_m=acceptance,
                          waypoints_m=(parse_point(source, f'{where}.goto', raw['goto'],
                                                   origin),))
    if kind == 'route':
        return Navigation(kind=kind, acceptance_radius_m=acceptance,
                          waypoints_m=_route(source, f'{where}.route', raw['route'], origin))
    if kind == 'station_keep':
        return Navigation(kind=kind, **_station(source, f'{where}.station_keep',
                                                raw['station_keep'], origin, time_s))
    return Navigation(heading_rad=heading)


def waves_from_yaw_rad(sea) -> float:
    """ENU direction [rad] the sea's (mean) waves come from: a 'head' component (s = -1)
    travels along -e_axis, so it comes from the axis; a 'following' one from axis + pi."""
    axis = sea.mean_axis_rad
    if axis is None:
        axis = float(np.atleast_1d(sea.axes_rad)[0])
    axis += 0.0 if sea.sign < 0 else math.pi
    return math.atan2(math.sin(axis), math.cos(axis))
