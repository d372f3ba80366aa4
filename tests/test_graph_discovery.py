"""The Fast DDS discovery profile a graph run gives its processes (ros/graph/domain.py): written
into the run's folder, loaded by a real participant without a parser error, and left out where
the user has a DDS profile or another DDS of their own."""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from wavefoil_twin.ros.graph import domain
from wavefoil_twin.ros.graph.domain import (
    ANNOUNCEMENT_PERIOD_S,
    DISCOVERY_PROFILE_ENV,
    DISCOVERY_PROFILE_FILE,
    INITIAL_ANNOUNCEMENT_PERIOD_NS,
    INITIAL_ANNOUNCEMENTS,
    domain_lock,
    graph_env,
)
from wavefoil_twin.ros.graph.launcher import run_graph

NS = '{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}'
PROBE = r'''
import rclpy
rclpy.init()
node = rclpy.create_node('discovery_probe')
node.destroy_node()
rclpy.shutdown()
print('participant ok')
'''


def clean_env() -> dict:
    return {k: v for k, v in os.environ.items() if k not in (
        DISCOVERY_PROFILE_ENV, 'FASTDDS_DEFAULT_PROFILES_FILE', 'RMW_IMPLEMENTATION')}


def broken(profile: str) -> str:
    """The profile with a count Fast DDS cannot parse (it says so, then uses its defaults)."""
    return profile.replace(f'<count>{INITIAL_ANNOUNCEMENTS}</count>', '<count>twenty</count>')


def test_the_profile_is_written_into_the_run_folder_with_its_timings(tmp_path):
    env = graph_env(7, clean_env(), profile_dir=tmp_path)
    path = tmp_path / DISCOVERY_PROFILE_FILE
    assert env[DISCOVERY_PROFILE_ENV] == str(path)
    assert env['ROS_DOMAIN_ID'] == '7' and env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    profile = ET.parse(path).getroot().find(f'{NS}participant')
    assert profile.get('is_default_profile') == 'true'
    discovery = profile.find(f'{NS}rtps/{NS}builtin/{NS}discovery_config')
    initial = discovery.find(f'{NS}initialAnnouncements')
    assert int(initial.find(f'{NS}count').text) == INITIAL_ANNOUNCEMENTS == 20
    assert int(initial.find(f'{NS}period/{NS}nanosec').text) == INITIAL_ANNOUNCEMENT_PERIOD_NS
    assert INITIAL_ANNOUNCEMENTS * INITIAL_ANNOUNCEMENT_PERIOD_NS == 1_000_000_000
    period = int(discovery.find(f'{NS}leaseAnnouncement/{NS}sec').text)
    assert period == ANNOUNCEMENT_PERIOD_S == 1


@pytest.mark.parametrize('rmw', ['rmw_fastrtps_cpp', 'rmw_fastrtps_dynamic_cpp'])
def test_a_fast_dds_rmw_named_explicitly_gets_the_profile(tmp_path, rmw):
    env = graph_env(7, {**clean_env(), 'RMW_IMPLEMENTATION': rmw}, profile_dir=tmp_path)
    assert env[DISCOVERY_PROFILE_ENV] == str(tmp_path / DISCOVERY_PROFILE_FILE)
    assert env['RMW_IMPLEMENTATION'] == rmw


@pytest.mark.parametrize('own', [{DISCOVERY_PROFILE_ENV: '/etc/my_fastdds.xml'},
                                 {'FASTDDS_DEFAULT_PROFILES_FILE': '/etc/my_fastdds3.xml'},
                                 {'RMW_IMPLEMENTATION': 'rmw_cyclonedds_cpp'}])
def test_a_users_own_dds_setup_is_left_as_it_is(tmp_path, own):
    env = graph_env(7, {**clean_env(), **own}, profile_dir=tmp_path)
    assert not (tmp_path / DISCOVERY_PROFILE_FILE).exists()
    assert {k: env.get(k) for k in own} == own
    assert env.get(DISCOVERY_PROFILE_ENV) == own.get(DISCOVERY_PROFILE_ENV)


def test_without_a_run_folder_no_profile_is_set(tmp_path):
    assert DISCOVERY_PROFILE_ENV not in graph_env(7, clean_env())


def _probe(env: dict) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, '-c', PROBE], env=env, capture_output=True,
                          text=True, timeout=60, stdin=subprocess.DEVNULL)


def test_a_real_participant_loads_the_profile_without_a_parser_error(tmp_path):
    with domain_lock(None) as domain:
        out = _probe(graph_env(domain, clean_env(), profile_dir=tmp_path))
        # the check can fail: Fast DDS reports a profile it cannot parse on the same streams
        bad_file = tmp_path / 'broken.xml'
        bad_file.write_text(broken((tmp_path / DISCOVERY_PROFILE_FILE).read_text()))
        bad = _probe({**graph_env(domain, clean_env()), DISCOVERY_PROFILE_ENV: str(bad_file)})
    assert out.returncode == 0 and 'participant ok' in out.stdout, out.stderr
    assert 'XMLPARSER' not in out.stdout + out.stderr, out.stdout + out.stderr
    assert 'XMLPARSER' in bad.stdout + bad.stderr and 'participant ok' in bad.stdout


def _toy_run(run_dir):
    s = run_graph('', layout='processes', model='toy_model:build', duration_s=0.2, dt_s=0.01,
                  bag_dir=run_dir.with_name(f'{run_dir.name}.bag'), run_dir=run_dir,
                  max_wall_s=60)
    assert s['error'] is None, s['error']
    assert (run_dir / DISCOVERY_PROFILE_FILE).is_file()
    logs = {p.stem: p.read_text() for p in (run_dir / 'logs').glob('*.log')}
    assert set(logs) == {'sim_clock', 'recorder', 'wave_source', 'hull_dynamics', 'foil_fwd',
                         'mode_controller'}, sorted(logs)
    return logs


@pytest.mark.parametrize('start', ['fresh interpreters', 'forked'])
def test_a_graph_run_gives_every_node_the_profile(tmp_path, monkeypatch, request, start):
    if start == 'forked':                      # as the console script starts them
        request.getfixturevalue('forked_nodes')
    for name, log in _toy_run(tmp_path / 'good').items():
        assert 'XMLPARSER' not in log, (name, log)
    # every node reads the run's file: a broken one is reported in every node's log
    monkeypatch.setattr(domain, '_DISCOVERY_PROFILE', broken(domain._DISCOVERY_PROFILE))
    for name, log in _toy_run(tmp_path / 'broken').items():
        assert 'XMLPARSER' in log, (name, log)
