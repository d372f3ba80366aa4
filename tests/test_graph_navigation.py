"""The navigation topics and /tf through the node graph: deterministic, in both layouts.

FLEUR turning in oblique seas with a current, 3 s, sensor noise on: the bags of the two layouts
hold the very same navigation and /tf bytes, and those are the sensor model applied to the
engine's own hull signals of each step (the noise seeded by the step), so neither timing nor
layout enters. The stepper signals still equal the engine's bit for bit.
"""
import numpy as np
import pytest

from wavefoil_twin.bags.rosbag2 import export_csv, read_messages
from wavefoil_twin.bags.series import iter_raw
from wavefoil_twin.core import navigation as nav
from wavefoil_twin.ros.codec import NavigationCodec
from wavefoil_twin.ros.graph.launcher import run_graph
from wavefoil_twin.ros.tf import decode_tf
from wavefoil_twin.ros.topics import NAV_TOPICS
from wavefoil_twin.sim import engine
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_steppers

# processes-layout graphs start their nodes as the console script does (node_forker.py)
pytestmark = pytest.mark.usefixtures('forked_nodes')

CONFIG = 'config/fleur.yaml'
DURATION_S, DT_S = 3.0, 0.01
OVERRIDES = ['hull.initial_heading_deg=200', 'waves.relative_heading_deg=125',
             'current.speed_m_s=0.05', 'current.direction_to_deg=30', 'rudder.x_m=-0.86',
             'rudder.chord_m=0.09', 'rudder.span_m=0.18', 'rudder.angle_deg=15',
             'navigation.odom_rate_hz=20', 'navigation.imu_rate_hz=50',
             'navigation.gps_rate_hz=5', 'navigation.seed=11',
             'navigation.noise.position_m=0.2', 'navigation.noise.orientation_rad=0.01',
             'navigation.noise.linear_acceleration_m_s2=0.05',
             'navigation.noise.gps_horizontal_m=1.5']
NAV = ['/odom', '/imu/data', '/gps/fix']
COUNTS = {'/odom': 61, '/imu/data': 151, '/gps/fix': 16, '/tf': 61}   # 301 steps / 5, 2, 20


@pytest.fixture(scope='module')
def reference():
    return engine.run(build_steppers(load_config(CONFIG, OVERRIDES)), DURATION_S, DT_S)


@pytest.fixture(scope='module')
def runs(tmp_path_factory, forked_nodes):
    out = {}
    for layout in ('single', 'processes'):
        tmp = tmp_path_factory.mktemp(layout)
        s = run_graph(CONFIG, OVERRIDES, layout=layout, duration_s=DURATION_S, dt_s=DT_S,
                      bag_dir=tmp / 'bag', run_dir=tmp / 'run', max_wall_s=150)
        assert s['error'] is None, s['error']
        messages = {}
        for topic, stamp, data in iter_raw(tmp / 'bag', NAV + ['/tf']):
            assert (stamp, data) not in messages.get(topic, {}).items()
            messages.setdefault(topic, {})[stamp] = data
        out[layout] = (s, messages, tmp / 'bag')
    return out


def test_both_layouts_record_the_same_navigation_bytes(runs, reference):
    (single, a, _), (processes, b, _) = runs['single'], runs['processes']
    assert {t: len(m) for t, m in a.items()} == COUNTS
    assert a == b
    for s in (single, processes):
        assert s['timeseries'].values.tobytes() == reference.values.tobytes()
        assert s['recorder']['progress'] == 300


def test_navigation_is_the_sensor_model_of_the_engines_hull_step(runs, reference):
    _, messages, _ = runs['single']
    params = nav.navigation_params(load_config(CONFIG, OVERRIDES))
    model = nav.SensorModel(params)
    periods = nav.periods(params, DT_S)
    for topic in NAV_TOPICS:
        codec = NavigationCodec(topic, model)
        got = messages['/' + topic.name]
        k_all = range(0, 301, periods[topic.sensor])
        assert sorted(got) == [k * 10_000_000 for k in k_all]
        for k in k_all:
            s = {n: float(reference[n][k]) for n in reference.names}
            assert got[k * 10_000_000] == codec.encode(k * 10_000_000, k, s), (topic.name, k)


def test_tf_carries_the_odom_pose_and_every_foil(runs):
    _, messages, bag = runs['processes']
    odom = NavigationCodec(NAV_TOPICS[0], nav.SensorModel(nav.NavigationParams()))
    for stamp, data in messages['/tf'].items():
        transforms = decode_tf(data)
        assert [(p, c) for _, p, c, _, _ in transforms] == [
            ('odom', 'base_link'), ('base_link', 'foil_fwd'), ('base_link', 'foil_aft')]
        assert {st for st, *_ in transforms} == {stamp}
        pose = odom.decode(messages['/odom'][stamp])[1][:7]
        assert transforms[0][3] + transforms[0][4] == pose
    # rosbags' reader and the CSV export read /tf (no tf2_msgs package needed)
    assert sum(1 for _ in read_messages(bag, ['/tf'])) == COUNTS['/tf']


def test_bag_export_writes_the_navigation_csvs(runs, tmp_path):
    _, _, bag = runs['single']
    files = {f.name for f in export_csv(bag, tmp_path / 'csv')}
    assert {'odom.csv', 'imu__data.csv', 'gps__fix.csv', 'tf.csv'} <= files
    head = (tmp_path / 'csv' / 'odom.csv').read_text().splitlines()
    assert len(head) == 1 + COUNTS['/odom']
    cols = head[0].split(',')
    row = dict(zip(cols, head[1].split(',')))
    assert row['header.frame_id'] == 'odom' and row['child_frame_id'] == 'base_link'
    assert float(row['pose.covariance.0']) == pytest.approx(0.04, rel=1e-12)
    gps = (tmp_path / 'csv' / 'gps__fix.csv').read_text().splitlines()
    lat = np.array([float(dict(zip(gps[0].split(','), r.split(',')))['latitude'])
                    for r in gps[1:]])
    assert np.all(np.abs(lat - 50.70) < 1e-3)


def test_disabled_navigation_runs_without_the_node(tmp_path):
    s = run_graph(CONFIG, ['navigation.enabled=false'], layout='single', duration_s=0.5,
                  dt_s=DT_S, bag_dir=tmp_path / 'bag', max_wall_s=60)
    assert s['error'] is None, s['error']
    topics = {t for t, _, _ in iter_raw(tmp_path / 'bag')}
    assert not topics & {'/odom', '/imu/data', '/gps/fix', '/tf'} and '/hull/pose' in topics
    assert 'navigation' not in {n['node'] for n in s['nodes']}


def test_a_rate_the_runs_dt_does_not_allow_is_refused_before_anything_runs(tmp_path):
    from wavefoil_twin.errors import TwinConfigError
    with pytest.raises(TwinConfigError, match=r'^navigation\.odom_rate_hz must divide the step '
                       r'rate 66\.6667 Hz .*got 10$'):
        run_graph(CONFIG, ['navigation.odom_rate_hz=10'], layout='single', duration_s=1.0,
                  dt_s=0.015, bag_dir=tmp_path / 'bag')
    assert not (tmp_path / 'bag').exists()
