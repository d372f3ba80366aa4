"""Navigating missions: the helm ends each leg (arrival, station kept, time limit), the steppers
that follow the mission switch on its HELM.leg_index, the report says how each leg ended and
carries a GeoJSON track (RFC 7946) and a track plot; the graph sails the same legs."""
import json
import math

import numpy as np
import pytest
import yaml

from wavefoil_twin.core.geodesy import enu_from_geodetic
from wavefoil_twin.files import to_json
from wavefoil_twin.missions.graph_backend import result_from_timeseries, run_mission_graph
from wavefoil_twin.missions.report import write_report
from wavefoil_twin.missions.runner import MissionRunner
from wavefoil_twin.missions.spec import load_mission, mission_from_dict
from wavefoil_twin.missions.track import geojson_problems, plot_track, track_geojson

RUDDER = {'rudder.x_m': -0.8626, 'rudder.chord_m': 0.0908, 'rudder.span_m': 0.1816,
          'rudder.max_angle_deg': 35.0, 'rudder.max_rate_deg_s': 14.84,
          'helm.lookahead_m': 4.0, 'helm.course_filter_s': 5.0}
SEA = {'type': 'regular', 'frequency_hz': 0.8, 'amplitude_m': 0.05, 'heading': 'head',
       'ramp_periods': 2.0}


def short_survey() -> dict:
    """FLEUR: a goto 3 m ahead and 1 m to port (arrives), a station at a point reached at
    once and kept 4 s, a goto it cannot reach in its 3 s limit, a timed leg with a heading."""
    return {'name': 'nav', 'vessel': 'fleur', 'overrides': dict(RUDDER), 'settle_s': 0,
            'record_interval_s': 0.01, 'sea_transition_s': 1.0, 'legs': [
                {'name': 'out', 'goto': {'east_m': 3.0, 'north_m': 1.0}, 'waypoint_radius_m': 1.0,
                 'time_limit_s': 30.0, 'sea': SEA, 'command': {'mode': 'propulsion'}},
                {'name': 'station', 'time_limit_s': 10.0, 'command': {'station_keeping': True},
                 'station_keep': {'east_m': 3.0, 'north_m': 1.0, 'radius_m': 2.0,
                                  'method': 'hold', 'duration_s': 4.0},
                 'current': {'speed_m_s': 0.2, 'direction_to_deg': 270.0}},
                {'name': 'far', 'goto': {'east_m': 50.0, 'north_m': 20.0}, 'time_limit_s': 3.0,
                 'command': {'mode': 'propulsion'}},
                {'name': 'steady', 'duration_s': 2.0, 'heading_deg': 90.0,
                 'sea': {**SEA, 'amplitude_m': 0.04}}]}


@pytest.fixture(scope='module')
def mission_file(tmp_path_factory):
    path = tmp_path_factory.mktemp('nav') / 'nav.yaml'
    path.write_text(yaml.safe_dump(short_survey()))
    return path


@pytest.fixture(scope='module')
def engine(mission_file):
    runner = MissionRunner(load_mission(mission_file))
    return runner, runner.run()


def test_the_helm_ends_each_leg_and_the_report_says_why(engine):
    runner, result = engine
    assert result.complete, result.error
    nav = [r.metrics['navigation'] for r in result.legs]
    assert [n['end_reason'] for n in nav] == ['arrived', 'kept', 'time limit', 'duration']
    helm = next(s for s in runner.steppers if s.name == 'helm')
    # each leg record ends on the step the helm ended it
    assert [round(r.t_end_s / 0.01) for r in result.legs] == [step for _, step, _ in
                                                              helm.leg_log]
    assert [why for _, _, why in helm.leg_log] == ['arrived', 'kept', 'time limit', 'duration']
    out, station, far, steady = nav
    assert 2.0 < out['arrival_time_s'] < 30.0
    assert out['waypoints'][0]['reached'] and out['waypoints'][0]['closest_m'] <= 1.0
    assert out['distance_sailed_m'] >= math.hypot(3.0, 1.0) - 1.0
    assert out['cross_track_rms_m'] is not None and out['cross_track_rms_m'] < 1.0
    st = station['station']
    assert station['arrival_time_s'] == pytest.approx(0.0, abs=0.011)   # inside at once
    assert st['kept_s'] == pytest.approx(4.0, abs=0.02) and st['within_radius']
    assert 0.0 <= st['mean_distance_m'] <= st['max_distance_m'] <= 2.0
    assert st['energy_kept_j'] > 0.0                                     # hold recovers
    assert result.legs[2].t_end_s - result.legs[2].t_start_s == pytest.approx(3.0)
    assert far['arrival_time_s'] is None and not far['waypoints'][0]['reached']
    assert out['waypoint_radius_m'] == 1.0                       # the leg's own
    assert far['waypoint_radius_m'] == helm.p.acceptance_radius_m   # else the helm's
    assert steady['kind'] == 'timed' and result.legs[3].metrics['duration_s'] == pytest.approx(
        2.0)
    assert result.timeseries.t_s[-1] == pytest.approx(result.legs[-1].t_end_s)


def test_the_legs_switch_sea_and_current_when_the_helm_says(engine):
    runner, result = engine
    ts = result.timeseries
    wave = next(s for s in runner.steppers if s.name == 'wave')
    assert wave.sea is result.mission.legs[3].sea            # the last leg's sea took over
    hull = next(s for s in runner.steppers if s.name == 'hull')
    start = result.legs[1].t_start_s
    # the current of leg 2 acts from the step the helm switched to it
    drift = ts['hull.velocity_east_m_s'] - ts['hull.surge_speed_m_s'] * np.cos(ts['hull.yaw_rad'])
    before = drift[(ts.t_s > start - 0.5) & (ts.t_s <= start)]
    after = drift[(ts.t_s > start + 0.5) & (ts.t_s <= start + 1.0)]
    assert np.all(np.abs(before) < 0.1) and np.all(after < -0.1)
    assert hull is not None


def test_the_graph_backend_reads_the_legs_from_the_recorded_leg_index(engine):
    _, result = engine
    again = result_from_timeseries(result.mission, result.timeseries, wall_s=1.0, error=None)
    assert again.complete and len(again.legs) == 4
    for a, b in zip(result.legs, again.legs):
        assert (a.t_start_s, a.t_end_s) == pytest.approx((b.t_start_s, b.t_end_s), abs=1e-9)
        assert json.dumps(a.metrics, sort_keys=True) == json.dumps(b.metrics, sort_keys=True)


def test_the_geojson_track_is_rfc7946_lon_lat(engine, tmp_path):
    _, result = engine
    summary = write_report(result, tmp_path, plots=False, csv=False)
    doc = json.loads((tmp_path / 'track.geojson').read_text())
    assert summary['files']['track_geojson'] == str(tmp_path / 'track.geojson')
    assert plot_track(result, tmp_path / 'track.png').stat().st_size > 10_000
    assert geojson_problems(doc) == []
    assert doc == json.loads(to_json(track_geojson(result)))
    track, *points = doc['features']
    assert track['geometry']['type'] == 'LineString' and track['properties']['kind'] == 'track'
    origin = result.mission.origin
    lon0, lat0 = track['geometry']['coordinates'][0]                 # lon first (RFC 7946 3.1.1)
    assert (lat0, lon0) == pytest.approx((origin.latitude_deg, origin.longitude_deg), abs=1e-8)
    lon1, lat1 = track['geometry']['coordinates'][-1]
    e, n, _ = enu_from_geodetic(origin, lat1, lon1)
    assert (e, n) == pytest.approx((result.timeseries['hull.east_m'][-1],
                                    result.timeseries['hull.north_m'][-1]), abs=0.01)
    kinds = [(p['properties']['kind'], p['properties']['leg']) for p in points]
    assert kinds == [('waypoint', 0), ('station', 1), ('waypoint', 2)]
    station = points[1]
    e, n, _ = enu_from_geodetic(origin, station['geometry']['coordinates'][1],
                                station['geometry']['coordinates'][0])
    assert (e, n) == pytest.approx((3.0, 1.0), abs=0.01)
    assert station['properties']['radius_m'] == 2.0 and station['properties']['within_radius']
    # the checker catches what a map tool would refuse
    bad = json.loads(json.dumps(doc))
    bad['features'][0]['geometry']['coordinates'][0] = [lon0, lat0 + 100.0]   # lat 150
    assert geojson_problems(bad) and geojson_problems({'type': 'Feature'})


def test_a_timed_mission_has_no_helm_and_reports_durations():
    data = {'vessel': 'fleur', 'settle_s': 0, 'legs': [
        {'duration_s': 1.0, 'sea': SEA, 'command': {'mode': 'propulsion'}},
        {'duration_s': 1.0, 'command': {'mode': 'recovery'}}]}
    runner = MissionRunner(mission_from_dict(data))
    assert all(s.name != 'helm' for s in runner.steppers)
    result = runner.run()
    assert [r.metrics['navigation']['end_reason'] for r in result.legs] == ['duration'] * 2


def test_engine_and_graph_sail_the_same_navigating_mission(mission_file, engine, tmp_path):
    _, expected = engine
    result, summary = run_mission_graph(mission_file, out_dir=tmp_path, layout='single',
                                        step_timeout_s=30.0)
    assert summary['error'] is None and result.complete, summary['error']
    assert len(result.legs) == len(expected.legs)
    for g, e in zip(result.legs, expected.legs):
        assert (g.t_start_s, g.t_end_s) == pytest.approx((e.t_start_s, e.t_end_s), abs=1e-9)
        assert to_json(g.metrics['navigation']) == to_json(e.metrics['navigation'])
        for key in ('distance_m', 'energy_j', 'mean_speed_settled_m_s'):
            assert g.metrics[key] == pytest.approx(e.metrics[key], rel=1e-9, abs=1e-12), key
    assert np.array_equal(result.timeseries.t_s, expected.timeseries.t_s)
    for key in ('hull.east_m', 'hull.north_m', 'hull.yaw_rad', 'helm.rudder_angle_rad',
                'helm.leg_index', 'wave.elevation_m', 'pto.fwd.energy_j'):
        assert np.array_equal(result.timeseries[key], expected.timeseries[key],
                              equal_nan=True), key
