"""WGS-84 geodetic coordinates of the twin's local ENU frame (origin latitude/longitude).

The physics runs in a flat local frame (core/frames.py: x east, y north, z up, metres from the
start point). Charts, GPS receivers (sensor_msgs/NavSatFix) and map tools (GeoJSON, RFC 7946)
speak WGS-84 latitude, longitude and ellipsoidal height. The conversion is the exact one of an
east-north-up tangent plane at the origin on the WGS-84 ellipsoid, done by pymap3d (a small,
pure-Python, well-kept library), so nothing here re-derives the ellipsoid's algebra.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import pymap3d

from wavefoil_twin.errors import TwinConfigError, is_number

# Where the shipped missions sail unless they say otherwise: off Selsey Bill in the English
# Channel, near where AutoNauts are built and trialled.
DEFAULT_LATITUDE_DEG = 50.70
DEFAULT_LONGITUDE_DEG = -0.80


@dataclass(frozen=True)
class GeoOrigin:
    """The geodetic point the local ENU frame starts from (WGS-84)."""

    latitude_deg: float = DEFAULT_LATITUDE_DEG
    longitude_deg: float = DEFAULT_LONGITUDE_DEG
    altitude_m: float = 0.0          # ellipsoidal height of the calm waterline

    def __post_init__(self) -> None:
        check_latitude('latitude_deg', self.latitude_deg)
        check_longitude('longitude_deg', self.longitude_deg)
        if not (is_number(self.altitude_m, finite=True) and abs(self.altitude_m) <= 1e4):
            raise TwinConfigError(f'origin altitude_m must be in [-10000, 10000] m, got '
                                  f'{self.altitude_m!r}')


ORIGIN_KEYS = {'latitude_deg': 'origin_latitude_deg', 'longitude_deg': 'origin_longitude_deg',
               'altitude_m': 'origin_altitude_m'}


def origin_of(navigation: Mapping) -> GeoOrigin:
    """The origin a config's ``navigation`` section gives (``origin_latitude_deg``,
    ``origin_longitude_deg``, ``origin_altitude_m``; GeoOrigin's defaults for those left out)."""
    return GeoOrigin(**{k: navigation[v] for k, v in ORIGIN_KEYS.items() if v in navigation})


def check_latitude(key: str, value) -> float:
    """``value`` as a latitude [deg]; TwinConfigError naming ``key`` outside [-89.9, 89.9] (a
    local ENU plane at a pole has no east)."""
    if not (is_number(value, finite=True) and abs(value) <= 89.9):
        raise TwinConfigError(f'{key} must be a latitude in [-89.9, 89.9] deg, got {value!r}')
    return float(value)


def check_longitude(key: str, value) -> float:
    """``value`` as a longitude [deg]; TwinConfigError naming ``key`` outside [-180, 180]."""
    if not (is_number(value, finite=True) and -180.0 <= value <= 180.0):
        raise TwinConfigError(f'{key} must be a longitude in [-180, 180] deg, got {value!r}')
    return float(value)


def geodetic_from_enu(origin: GeoOrigin, east_m: float, north_m: float, up_m: float = 0.0
                      ) -> tuple[float, float, float]:
    """(latitude [deg], longitude [deg], ellipsoidal height [m]) of a point given in the local
    ENU frame [m] at ``origin``. Longitude wrapped to [-180, 180)."""
    lat, lon, h = pymap3d.enu2geodetic(east_m, north_m, up_m, origin.latitude_deg,
                                       origin.longitude_deg, origin.altitude_m)
    return float(lat), (float(lon) + 180.0) % 360.0 - 180.0, float(h)


def enu_from_geodetic(origin: GeoOrigin, latitude_deg: float, longitude_deg: float,
                      altitude_m: float | None = None) -> tuple[float, float, float]:
    """(east, north, up) [m] in the local ENU frame at ``origin`` of a WGS-84 point; the
    altitude defaults to the origin's (a point on the sea surface)."""
    alt = origin.altitude_m if altitude_m is None else altitude_m
    e, n, u = pymap3d.geodetic2enu(latitude_deg, longitude_deg, alt, origin.latitude_deg,
                                   origin.longitude_deg, origin.altitude_m)
    return float(e), float(n), float(u)


def metres_per_degree(latitude_deg: float) -> tuple[float, float]:
    """(north, east) metres per degree of latitude and of longitude at ``latitude_deg`` on
    WGS-84: the meridian radius M and the prime-vertical radius N cos(phi), times pi/180.
    For a reader's scale and for tests; the conversions above use the exact transformation."""
    a, f = 6378137.0, 1.0 / 298.257223563
    e2 = f * (2.0 - f)
    s = math.sin(math.radians(latitude_deg))
    w = math.sqrt(1.0 - e2 * s * s)
    meridian = a * (1.0 - e2) / w ** 3
    prime_vertical = a / w
    return (math.radians(1.0) * meridian,
            math.radians(1.0) * prime_vertical * math.cos(math.radians(latitude_deg)))
