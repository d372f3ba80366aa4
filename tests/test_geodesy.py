"""The local ENU frame against WGS-84 (core/geodesy.py).

Checks the pymap3d transformation against the ellipsoid's own radii of curvature (small offsets
are arc lengths on the meridian and the parallel) and against a round trip.
"""
import math

import pytest

from wavefoil_twin.core.geodesy import (
    GeoOrigin,
    enu_from_geodetic,
    geodetic_from_enu,
    metres_per_degree,
)
from wavefoil_twin.errors import TwinConfigError


@pytest.mark.parametrize('lat', [-60.0, 0.0, 30.0, 50.7, 78.0])
def test_small_offsets_are_arcs_on_the_ellipsoid(lat):
    origin = GeoOrigin(lat, 10.0)
    per_deg_n, per_deg_e = metres_per_degree(lat)
    la, lo, _ = geodetic_from_enu(origin, 0.0, 10.0)
    assert (la - lat) * per_deg_n == pytest.approx(10.0, rel=1e-6)
    assert lo == pytest.approx(10.0, abs=1e-12)
    la, lo, _ = geodetic_from_enu(origin, 10.0, 0.0)
    assert (lo - 10.0) * per_deg_e == pytest.approx(10.0, rel=1e-6)


def test_the_equator_has_the_semi_major_axis():
    # 1 deg of longitude on the equator is a pi / 180, a = 6378137 m (WGS-84)
    assert metres_per_degree(0.0)[1] == pytest.approx(6378137.0 * math.pi / 180.0, rel=1e-12)
    # meridian degree at the equator: a (1 - e^2) pi / 180 = 110574.3 m (NIMA TR8350.2)
    assert metres_per_degree(0.0)[0] == pytest.approx(110574.27, abs=0.01)


@pytest.mark.parametrize('east, north', [(0.0, 0.0), (1234.5, -678.9), (-5e4, 3e4)])
def test_round_trip(east, north):
    origin = GeoOrigin()
    lat, lon, h = geodetic_from_enu(origin, east, north)
    e, n, u = enu_from_geodetic(origin, lat, lon, h)
    assert (e, n, u) == pytest.approx((east, north, 0.0), abs=1e-6)


def test_longitude_wraps_at_the_date_line():
    lat, lon, _ = geodetic_from_enu(GeoOrigin(0.0, 179.9999), 100.0, 0.0)
    assert -180.0 <= lon < -179.99


@pytest.mark.parametrize('lat, lon, match', [(95.0, 0.0, 'latitude_deg'),
                                             (float('nan'), 0.0, 'latitude_deg'),
                                             (10.0, 200.0, 'longitude_deg')])
def test_bad_origin(lat, lon, match):
    with pytest.raises(TwinConfigError, match=match):
        GeoOrigin(lat, lon)
