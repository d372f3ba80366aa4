"""Navigating mission legs: goto, route, station_keep and a timed leg's heading, validated
before anything runs; points in lat/lon land in the local frame through core.geodesy."""
import math

import pytest

from wavefoil_twin.core.geodesy import GeoOrigin, geodetic_from_enu
from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.missions.legs import origin_of, parse_point, waves_from_yaw_rad
from wavefoil_twin.missions.spec import load_mission, mission_from_dict

SEA = {'type': 'regular', 'frequency_hz': 0.65, 'amplitude_m': 0.06, 'heading': 'head'}
# FLEUR has no rudder: the one config/missions/default.yaml assumes
RUDDER = ['rudder.x_m=-0.8626', 'rudder.chord_m=0.0908', 'rudder.span_m=0.1816',
          'rudder.max_angle_deg=35', 'rudder.max_rate_deg_s=14.84']


def survey(**extra) -> dict:
    """A route out, a station at a point given in lat/lon, a goto home."""
    lat, lon, _ = geodetic_from_enu(GeoOrigin(), 12.0, 9.0)
    data = {'name': 'survey', 'vessel': 'fleur', 'overrides': list(RUDDER), 'legs': [
        {'name': 'out', 'route': [{'east_m': 6.0, 'north_m': 2.0}, {'east_m': 12.0,
                                                                     'north_m': 6.0}],
         'time_limit_s': 60.0, 'waypoint_radius_m': 0.8, 'sea': SEA,
         'command': {'mode': 'propulsion'}},
        {'name': 'station', 'time_limit_s': 50.0, 'command': {'station_keeping': True},
         'station_keep': {'lat_deg': lat, 'lon_deg': lon, 'radius_m': 1.5, 'method': 'hold',
                          'duration_s': 20.0},
         'current': {'speed_m_s': 0.05, 'direction_to_deg': 270.0}},
        {'name': 'home', 'goto': {'east_m': 0.0, 'north_m': 0.0}, 'time_limit_s': 80.0,
         'command': {'mode': 'propulsion'}},
        {'name': 'drift', 'duration_s': 5.0, 'heading_deg': 0.0}]}
    data.update(extra)
    return data


def test_navigating_legs_parse_into_the_local_frame():
    m = mission_from_dict(survey())
    assert [leg.kind for leg in m.legs] == ['route', 'station_keep', 'goto', 'timed']
    assert m.steers and m.duration_s == pytest.approx(60 + 50 + 80 + 5)
    out, station, home, drift = (leg.navigation for leg in m.legs)
    assert out.waypoints_m == ((6.0, 2.0), (12.0, 6.0)) and out.acceptance_radius_m == 0.8
    (e, n), = station.waypoints_m
    assert (e, n) == pytest.approx((12.0, 9.0), abs=1e-6)      # lat/lon -> ENU at the origin
    assert (station.station_radius_m, station.station_method,
            station.station_duration_s) == (1.5, 'hold', 20.0)
    assert home.waypoints_m == ((0.0, 0.0),) and home.acceptance_radius_m is None
    assert drift.heading_rad == pytest.approx(math.pi / 2)       # compass north = ENU yaw 90
    assert m.legs[1].current_spec == {'speed_m_s': 0.05, 'direction_to_deg': 270.0}
    assert m.legs[2].current_spec == m.legs[1].current_spec       # kept, as sea and command
    timed = mission_from_dict({'vessel': 'fleur', 'legs': [{'duration_s': 2.0, 'sea': SEA,
                                                            'command': {'mode': 'propulsion'}}]})
    assert not timed.steers


def test_the_origin_comes_from_the_vessel_navigation_section():
    m = mission_from_dict(survey())
    assert m.origin == GeoOrigin()
    far = GeoOrigin(10.0, 20.0)
    lat, lon, _ = geodetic_from_enu(far, -30.0, 40.0)
    assert origin_of({'navigation': {'origin_latitude_deg': 10.0,
                                     'origin_longitude_deg': 20.0}}) == far
    assert parse_point('f', 'p', {'lat_deg': lat, 'lon_deg': lon}, far) == pytest.approx(
        (-30.0, 40.0), abs=1e-6)


def test_waves_come_from_ahead_in_head_seas_and_from_astern_in_following_seas():
    m = mission_from_dict(survey())                 # FLEUR starts heading east (yaw 0)
    assert waves_from_yaw_rad(m.legs[0].sea) == pytest.approx(0.0, abs=1e-12)
    data = survey()
    data['legs'][0]['sea'] = {**SEA, 'heading': 'following'}
    assert abs(waves_from_yaw_rad(mission_from_dict(data).legs[0].sea)) == pytest.approx(
        math.pi)
    data['legs'][0]['sea'] = {k: v for k, v in SEA.items() if k != 'heading'}
    data['legs'][0]['sea']['direction_from_deg'] = 0.0           # from the north
    assert waves_from_yaw_rad(mission_from_dict(data).legs[0].sea) == pytest.approx(
        math.pi / 2)


def _edit(fn):
    data = survey()
    fn(data)
    return data


@pytest.mark.parametrize('edit, match', [
    (lambda d: d['legs'][2].update(goto={'lat_deg': 95.0, 'lon_deg': 0.0}),
     r'legs\[2\].goto.lat_deg must be a latitude in \[-89.9, 89.9\] deg, got 95.0'),
    (lambda d: d['legs'][2].update(goto={'lat_deg': 50.7, 'lon_deg': 200.0}),
     r'legs\[2\].goto.lon_deg must be a longitude in \[-180, 180\] deg, got 200.0'),
    (lambda d: d['legs'][2].update(goto={'lat_deg': 52.0, 'lon_deg': -0.8}),
     r'legs\[2\].goto.lat_deg 52.0 / lon_deg -0.8 is 144.\d km from the origin .*at most 100 km'),
    (lambda d: d['legs'][2].update(goto={'lat_deg': 50.7}),
     r'legs\[2\].goto.lon_deg: missing'),
    (lambda d: d['legs'][2].update(goto={'east_m': 1.0, 'lat_deg': 50.7}),
     r'legs\[2\].goto: give east_m/north_m or lat_deg/lon_deg, not both'),
    (lambda d: d['legs'][2].update(goto={'east_m': 1.0}), r'legs\[2\].goto.north_m: missing'),
    (lambda d: d['legs'][2].update(goto={'east_m': 2e5, 'north_m': 0.0}),
     r'legs\[2\].goto.east_m must be in \[-100000, 100000\] m, got 200000.0'),
    (lambda d: d['legs'][2].update(goto={'east_m': 'far', 'north_m': 0.0}),
     r"legs\[2\].goto.east_m must be a finite number, got 'far'"),
    (lambda d: d['legs'][2].update(goto={'x': 1.0}),
     r"legs\[2\].goto.x: unknown key; allowed here: \['east_m', 'lat_deg'"),
    (lambda d: d['legs'][2].update(goto=[1, 2]), r'legs\[2\].goto must be a mapping'),
    (lambda d: d['legs'][0].update(route=[]), r'legs\[0\].route must be a list of 1 to 200'),
    (lambda d: d['legs'][0]['route'][1].update(north_m=math.nan),
     r'legs\[0\].route\[1\].north_m must be a finite number, got nan'),
    (lambda d: d['legs'][0].update(waypoint_radius_m=0.0),
     r'legs\[0\].waypoint_radius_m must be in \(0, 10000\] m, got 0.0'),
    (lambda d: d['legs'][1].update(waypoint_radius_m=1.0),
     r'legs\[1\].waypoint_radius_m: only for goto and route legs'),
    (lambda d: d['legs'][1]['station_keep'].update(method='anchor'),
     r"legs\[1\].station_keep.method must be one of \('circle', 'hold', 'auto'\), got 'anchor'"),
    (lambda d: d['legs'][1]['station_keep'].update(radius_m=-1.0),
     r'legs\[1\].station_keep.radius_m must be in \(0, 10000\] m, got -1.0'),
    (lambda d: d['legs'][1]['station_keep'].pop('duration_s'),
     r'legs\[1\].station_keep.duration_s: missing'),
    (lambda d: d['legs'][1]['station_keep'].update(duration_s=90.0),
     r'legs\[1\].station_keep.duration_s must be in \(0, time_limit_s = 50\] s, got 90.0'),
    (lambda d: d['legs'][1].pop('time_limit_s'),
     r'legs\[1\].time_limit_s: missing \(s, > 0\): a station_keep leg ends on arrival'),
    (lambda d: d['legs'][2].update(time_limit_s=-3),
     r'legs\[2\].time_limit_s must be a number > 0, got -3'),
    (lambda d: d['legs'][2].update(duration_s=30.0),
     r'legs\[2\].duration_s: a goto leg ends on arrival or at its time_limit_s'),
    (lambda d: d['legs'][3].update(time_limit_s=30.0),
     r'legs\[3\].time_limit_s: a timed leg runs duration_s'),
    (lambda d: d['legs'][2].update(route=[{'east_m': 0.0, 'north_m': 0.0}]),
     r'legs\[2\]: give one of goto, route and station_keep, not goto and route'),
    (lambda d: d['legs'][3].update(heading_deg=360.0),
     r'legs\[3\].heading_deg must be a compass heading in \[0, 360\) deg, got 360.0'),
    (lambda d: d['legs'][2].update(heading_deg=10.0),
     r'legs\[2\].heading_deg: only for timed legs'),
    (lambda d: d.pop('overrides'), r"legs\[0\].route: the vessel 'FLEUR' has no rudder to steer "
     r'with; add one in overrides'),
    (lambda d: d.update(legs=d['legs'][3:], overrides=RUDDER + ['hull.horizontal_plane=held']),
     r"legs\[0\].heading_deg: steering needs hull.horizontal_plane free, got 'held'"),
])
def test_bad_navigating_legs_name_the_key_value_and_range(edit, match):
    with pytest.raises(TwinConfigError, match=match) as info:
        mission_from_dict(_edit(edit), source='m.yaml')
    assert str(info.value).startswith('m.yaml: ') and '\n' not in str(info.value)


def test_the_shipped_missions_navigate():
    default = load_mission('default')
    assert [leg.kind for leg in default.legs] == ['route', 'station_keep', 'goto']
    assert default.vessel_cfg['rudder']['chord_m'] > 0.0          # the assumed rudder
    station = default.legs[1].navigation
    assert (station.station_method, station.station_radius_m) == ('hold', 3.0)
    assert default.legs[2].navigation.waypoints_m == ((0.0, 0.0),)
    ocean = load_mission('autonaut_ocean.yaml')
    assert ocean.duration_s >= 3 * 3600.0
    buoy = [leg for leg in ocean.legs if leg.kind == 'station_keep']
    assert len(buoy) == 1 and buoy[0].navigation.station_duration_s >= 1800.0
    assert buoy[0].current_spec['speed_m_s'] > 0.0
    goto = next(leg for leg in ocean.legs if leg.kind == 'goto')
    assert goto.navigation.waypoints_m == buoy[0].navigation.waypoints_m   # the buoy
