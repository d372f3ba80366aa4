"""The live view (--foxglove) as a Foxglove client sees it: a real graph run, a real WebSocket
client speaking the Foxglove protocol (tests/live_client.py), messages decoded from the
advertised schemas and compared with the run's bag; the bag the same as without the view; the
rate limit; bad options refused before anything runs."""
import json
import math
import re
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from live_client import SUBPROTOCOLS, cdr_decoder, protobuf_decoder, session
from mcap.reader import make_reader

from wavefoil_twin.bags.rosbag2 import bag_info
from wavefoil_twin.live import layout as live_layout
from wavefoil_twin.live.scene import WAVE_GRID_POINTS
from wavefoil_twin.live.view import FIX_TOPIC, LIVE_TOPICS, PLOT_TOPIC, SCENE_TOPIC, TF_TOPIC

ROOT = Path(__file__).resolve().parents[1]
RATE_HZ = 10.0
DURATION_S = 6.0
LIVE_RATE = 2.0             # the watched run's sim seconds per wall second
URL_LINE = re.compile(r'foxglove live view on (ws://\S+)')
WATCHED = ['/clock', '/hull/pose', '/hull/twist', '/foil/fwd/joint_states',
           '/pto/fwd/electrical', *LIVE_TOPICS]
EXACT = ('/clock', '/hull/pose', '/hull/twist', '/foil/fwd/joint_states', '/pto/fwd/electrical')


def cli(*args, timeout=60) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, '-m', 'wavefoil_twin.cli.main', *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL)


def graph_args(bag: Path) -> list[str]:
    return ['graph', 'config/fleur.yaml', '--single-process', '--duration', str(DURATION_S),
            '--bag', str(bag), '--json']


def bag_messages(bag: Path) -> tuple[dict[tuple[str, int], bytes], dict[str, str]]:
    """{(topic, log time): CDR bytes} and the types of the topics with messages, of a run's
    MCAP bag."""
    out, types = {}, {}
    for f in sorted(bag.glob('*.mcap')):
        with f.open('rb') as fh:
            for schema, channel, message in make_reader(fh).iter_messages():
                out[(channel.topic, message.log_time)] = bytes(message.data)
                types[channel.topic] = schema.name
    return out, types


def _url(err_path: Path, proc, timeout_s: float = 60.0) -> str:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        m = URL_LINE.search(err_path.read_text())
        if m:
            return m.group(1)
        assert proc.poll() is None, err_path.read_text()
        time.sleep(0.05)
    raise AssertionError(f'no live-view URL on stderr: {err_path.read_text()}')


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    """The same short FLEUR graph with --foxglove (a client watching, paced at ``LIVE_RATE``)
    and without (lockstep as fast as it goes)."""
    tmp = tmp_path_factory.mktemp('live')
    err = tmp / 'stderr.txt'
    with err.open('w') as err_file:
        proc = subprocess.Popen(
            [sys.executable, '-m', 'wavefoil_twin.cli.main', *graph_args(tmp / 'live'),
             '--foxglove', '127.0.0.1:0', '--foxglove-rate-hz', str(RATE_HZ),
             # paced (3 s of wall time): a lockstep run can end before a loaded machine has
             # made the client's subscriptions, which the view does not wait for
             '--mode', 'realtime', '--rate', str(LIVE_RATE)],
            cwd=ROOT, stdout=subprocess.PIPE, stderr=err_file, stdin=subprocess.DEVNULL,
            text=True)
        try:
            url = _url(err, proc)
            client = session(url, WATCHED, seconds=90.0, timeout_s=60.0)
            out, _ = proc.communicate(timeout=120)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait(10)
    assert proc.returncode == 0, err.read_text()
    ref = cli(*graph_args(tmp / 'ref'), timeout=180)
    assert ref.returncode == 0, ref.stderr
    return {'client': client, 'summary': json.loads(out), 'live_bag': tmp / 'live',
            'ref_bag': tmp / 'ref', 'url': url}


def _frames(client, topic):
    return [f for f in client['frames'] if f[1] == topic]


def test_protocol_and_channels(runs):
    """serverInfo with the Time capability, and a channel for every topic in the bag (as its
    ROS 2 message, ros2msg schema) plus the four live channels."""
    c = runs['client']
    assert c['subprotocol'] in SUBPROTOCOLS
    assert 'time' in c['server_info']['capabilities']
    types = {t['name']: t['type'] for t in bag_info(runs['live_bag'])['topics']}
    ros = {t: ch for t, ch in c['channels'].items() if t not in LIVE_TOPICS}
    assert set(ros) == set(types) - {'/tf'}
    for topic, ch in ros.items():
        assert (ch['encoding'], ch['schemaEncoding'], ch['schemaName']) == (
            'cdr', 'ros2msg', types[topic])
    assert {c['channels'][t]['schemaName'] for t in (SCENE_TOPIC, TF_TOPIC, FIX_TOPIC)} == {
        'foxglove.SceneUpdate', 'foxglove.FrameTransforms', 'foxglove.LocationFix'}
    assert c['times'] and c['times'] == sorted(c['times'])   # server time follows sim time


def test_ros_messages_are_the_recorded_bytes(runs):
    """Each forwarded message decodes with its advertised schema and is byte for byte the
    message the recorder wrote at that stamp."""
    c = runs['client']
    recorded, _ = bag_messages(runs['live_bag'])
    for topic in EXACT:
        frames = _frames(c, topic)
        assert len(frames) >= 3, topic
        decode = cdr_decoder(c['channels'][topic])
        for _, _, log_time, payload in frames:
            assert recorded[(topic, log_time)] == payload, topic
            decode(payload)
    pose = cdr_decoder(c['channels']['/hull/pose'])(_frames(c, '/hull/pose')[-1][3])
    assert pose.header.frame_id == 'water' and math.isfinite(pose.pose.position.z)


def _at(recorded, topic, channels, log_time):
    return cdr_decoder(channels[topic])(recorded[(topic, log_time)])


def test_scene_frames_fix_and_plot_decode(runs, steppers):
    """SceneUpdate: hull, both foils, the wave patch from the core wave model; FrameTransforms
    from the recorded pose; LocationFix at the navigation origin; plot values = the bag's."""
    c = runs['client']
    recorded, _ = bag_messages(runs['live_bag'])
    sea = next(s for s in steppers if s.name == 'wave').sea
    _, _, t_ns, payload = _frames(c, SCENE_TOPIC)[-1]
    scene = protobuf_decoder(c['channels'][SCENE_TOPIC])(payload)
    ents = {e['id']: e for e in scene['entities']}
    assert set(ents) == {'hull', 'foil_fwd', 'foil_aft', 'waves'}
    assert ents['foil_fwd']['frame_id'] == 'foil_fwd' and ents['hull']['cubes']
    patch = ents['waves']['triangles'][0]
    assert len(patch['points']) == WAVE_GRID_POINTS ** 2
    for p in patch['points']:          # fleur has no current: water and ground coincide
        x, y, z = (p.get(k, 0.0) for k in 'xyz')
        assert z == pytest.approx(sea.elevation(x, t_ns * 1e-9, y), abs=1e-12)

    pose = _at(recorded, '/hull/pose', c['channels'], t_ns).pose.position
    for _, _, log_time, payload in _frames(c, TF_TOPIC)[-3:]:
        tf = protobuf_decoder(c['channels'][TF_TOPIC])(payload)['transforms']
        assert [(t['parent_frame_id'], t['child_frame_id']) for t in tf] == [
            ('odom', 'base_link'), ('base_link', 'foil_fwd'), ('base_link', 'foil_aft')]
        z = _at(recorded, '/hull/pose', c['channels'], log_time).pose.position.z
        assert tf[0]['translation'].get('z', 0.0) == z
    fix = protobuf_decoder(c['channels'][FIX_TOPIC])(_frames(c, FIX_TOPIC)[-1][3])
    assert fix['latitude'] == pytest.approx(50.70, abs=1e-3)
    assert fix['longitude'] == pytest.approx(-0.80, abs=1e-3)
    for _, _, log_time, payload in _frames(c, PLOT_TOPIC)[-3:]:
        plot = json.loads(payload)
        twist = _at(recorded, '/hull/twist', c['channels'], log_time).twist
        joints = _at(recorded, '/foil/fwd/joint_states', c['channels'], log_time)
        assert plot['speed_m_s'] == twist.linear.x
        assert plot['foil_fwd_pitch_deg'] == pytest.approx(math.degrees(joints.position[0]),
                                                           rel=1e-15)
        assert plot['pto_power_w'] is not None
    assert pose is not None


def test_lockstep_unchanged(runs):
    """The bag of the run a client watched is the bag of the same run without the view."""
    live, _ = bag_messages(runs['live_bag'])
    ref, _ = bag_messages(runs['ref_bag'])
    assert live.keys() == ref.keys()
    assert live == ref


def test_rate_limit(runs):
    """At most --foxglove-rate-hz messages per channel per wall second, and fewer messages
    than steps (the view skips samples rather than queueing them)."""
    c, s = runs['client'], runs['summary']
    live = s['live']
    assert live['error'] is None and live['rate_hz'] == RATE_HZ
    assert live['ticks'] <= RATE_HZ * s['launcher_wall_s'] + 1
    frames = _frames(c, '/hull/pose')
    arrivals = [f[0] for f in frames]
    for i, t in enumerate(arrivals):          # any one-second window of arrivals
        assert sum(1 for u in arrivals[i:] if u - t < 1.0) <= RATE_HZ + 2
    steps = s['steps']
    assert len(frames) < steps
    per_sim_second = len(frames) / s['sim_s']
    assert per_sim_second <= RATE_HZ / min(s['real_time_factor'], 1.0) + 2


def test_layout_file_matches_and_names_live_channels(runs):
    """config/foxglove_layout.json is the generated layout, and every topic and plot path it
    names is a channel (and field) the live view serves."""
    path = live_layout.LAYOUT_FILE
    assert path.read_text() == live_layout.layout_text()
    doc = json.loads(path.read_text())
    panels = doc['configById']
    assert {k.split('!')[0] for k in panels} == {'3D', 'map', 'Plot', 'RawMessages'}
    channels = runs['client']['channels']
    named = {panels['map!live']['followTopic'], panels['RawMessages!live']['topicPath'],
             *panels['3D!live']['topics']}
    assert named <= set(channels)
    plot = json.loads(_frames(runs['client'], PLOT_TOPIC)[-1][3])
    for key, panel in panels.items():
        for series in panel.get('paths', []):
            topic, field = series['value'].split('.', 1)
            assert topic == PLOT_TOPIC and field in plot, (key, series)


@pytest.mark.parametrize('args, message', [
    (['--foxglove', 'nowhere'], '--foxglove must be HOST:PORT'),
    (['--foxglove', '127.0.0.1:70000'], '--foxglove must be HOST:PORT'),
    (['--foxglove', '127.0.0.1:8765', '--foxglove-rate-hz', '0'],
     r'--foxglove-rate-hz must be in \[0.1, 200\] Hz, got 0'),
    (['--foxglove-rate-hz', 'nan'], '--foxglove-rate-hz must be in'),
])
def test_bad_options_exit_2(tmp_path, args, message):
    proc = cli('graph', 'config/fleur.yaml', '--bag', str(tmp_path / 'bag'), *args)
    assert proc.returncode == 2, proc.stderr
    assert re.search(message, proc.stderr) and len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / 'bag').exists()


def test_port_in_use_exit_2_before_any_node(tmp_path):
    with socket.socket() as held:
        held.bind(('127.0.0.1', 0))
        held.listen()
        port = held.getsockname()[1]
        proc = cli('graph', 'config/fleur.yaml', '--single-process', '--bag',
                   str(tmp_path / 'bag'), '--foxglove', f'127.0.0.1:{port}')
    assert proc.returncode == 2, proc.stderr
    assert f'--foxglove 127.0.0.1:{port}: cannot serve there' in proc.stderr
    assert 'Address already in use' in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and 'graph starting' not in proc.stderr
    assert not (tmp_path / 'bag').exists()


def test_engine_mission_refuses_foxglove(tmp_path):
    proc = cli('mission', 'default', '--out', str(tmp_path / 'out'), '--foxglove')
    assert proc.returncode == 2, proc.stderr
    assert '--foxglove needs --graph' in proc.stderr
    assert not (tmp_path / 'out').exists()
