"""Outside nodes in lockstep (--wait-for): a plain rclpy process acknowledges every step on
control/ack; its commands apply from the step after the ack that follows them, so two runs with
the same outside node record the same bag; a silent outside node ends the run naming it.

Also the ways in: --domain-id, ROS_DOMAIN_ID, --namespace (every topic but /clock under it).
"""
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from rclpy.serialization import deserialize_message
from std_msgs.msg import Header, String

from wavefoil_twin.bags.rosbag2 import bag_info
from wavefoil_twin.bags.series import iter_raw
from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.ros.graph.domain import domain_lock, graph_env
from wavefoil_twin.ros.graph.launcher import GRAPH_FILE, run_graph
from wavefoil_twin.ros.nodes.sim_clock import wall_limit_error

# processes-layout graphs start their nodes as the console script does (node_forker.py)
pytestmark = pytest.mark.usefixtures('forked_nodes')

ROOT = Path(__file__).resolve().parents[1]
FLEUR = 'config/fleur.yaml'

# A plain rclpy node that knows only the documented topics and QoS (msg_docs/topics.md,
# "Connecting an outside node"): it waits for its command publisher to match, then handles each
# step on control/state, publishes its command at one step, and acknowledges every step.
OUTSIDE = r'''
import sys, time
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.utilities import remove_ros_args
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Header, String

STEP = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=64,
                  reliability=ReliabilityPolicy.RELIABLE,
                  durability=DurabilityPolicy.TRANSIENT_LOCAL)
COMMAND = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.VOLATILE)
argv = remove_ros_args(sys.argv)
name, at_ns, mode = argv[1], int(argv[2]), argv[3]
silent_from_ns = int(argv[4]) if len(argv) > 4 else None
rclpy.init(args=sys.argv)
node = rclpy.create_node(name)
command = node.create_publisher(String, 'control/mode', COMMAND)
ack = node.create_publisher(Header, 'control/ack', STEP)
executor = SingleThreadedExecutor()
executor.add_node(node)
deadline = time.monotonic() + 60
while command.get_subscription_count() < 1 and time.monotonic() < deadline:
    executor.spin_once(timeout_sec=0.05)     # a command before matching would be lost

def on_state(msg):
    t_ns = msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec
    if silent_from_ns is not None and t_ns >= silent_from_ns:
        return
    if t_ns == at_ns:
        command.publish(String(data=mode))       # the command first, then the ack
    ack.publish(Header(stamp=msg.header.stamp, frame_id=name))

node.create_subscription(JointState, 'control/state', on_state, STEP)
try:
    while rclpy.ok() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.1)
except KeyboardInterrupt:
    pass
finally:
    node.destroy_node()
    rclpy.try_shutdown()
'''


def with_outside_node(tmp_path, argv, log_name, **graph):
    """Run the graph on a domain of its own while the outside process ``argv`` runs beside
    it; the outside process is always ended (bounded)."""
    result = {}
    with domain_lock() as domain:
        env = graph_env(domain)
        if graph.get('namespace'):
            argv = [*argv, '--ros-args', '-r', f"__ns:=/{graph['namespace']}"]
        with open(tmp_path / log_name, 'wb') as log:
            outside = subprocess.Popen([sys.executable, '-c', OUTSIDE, *argv],
                                       stdin=subprocess.DEVNULL, stdout=log,
                                       stderr=subprocess.STDOUT, env=env, start_new_session=True)
        try:
            thread = threading.Thread(target=lambda: result.update(run_graph(
                FLEUR, domain_id=domain, dt_s=0.01, **{'max_wall_s': 90, **graph})))
            thread.start()
            thread.join(120)
        finally:
            os.killpg(outside.pid, signal.SIGINT)
            try:
                outside.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(outside.pid, signal.SIGKILL)
                outside.wait(5)
    assert not thread.is_alive()
    return result


def recorded(bag: Path, topic: str, kind) -> list:
    return [(stamp, deserialize_message(data, kind)) for _, stamp, data in iter_raw(bag, [topic])]


def test_an_outside_node_in_lockstep_gives_the_same_bag_twice(tmp_path):
    """The outside node commands recovery while handling t = 1.00 s: the controller takes it
    at step 101 in both runs, every step was acknowledged, and the decoded bags are equal."""
    runs = []
    for i in range(2):
        bag = tmp_path / f'bag{i}'
        s = with_outside_node(tmp_path, ['pilot', str(10**9), 'recovery'], f'pilot{i}.log',
                              layout='single', duration_s=2.0, bag_dir=bag, wait_for=['pilot'],
                              step_timeout_s=20.0)
        assert s['error'] is None, (s['error'], (tmp_path / f'pilot{i}.log').read_text())
        mode = s['timeseries']['control.mode']
        assert list(mode[:101]) == [0.0] * 101 and list(mode[101:]) == [1.0] * 100
        acks = recorded(bag, '/control/ack', Header)
        assert [a.frame_id for _, a in acks] == ['pilot'] * 201
        assert [stamp for stamp, _ in acks] == [k * 10_000_000 for k in range(201)]
        commands = recorded(bag, '/control/mode', String)
        assert [c.data for _, c in commands] == ['recovery']
        runs.append(s['timeseries'])
    assert runs[0].names == runs[1].names
    assert runs[0].values.tobytes() == runs[1].values.tobytes()


def test_a_silent_outside_node_ends_the_run_naming_it(tmp_path):
    """The outside node stops acknowledging at t = 0.5 s: the clock waits the step timeout,
    then the run ends naming it and the ack it waited for; the bag is finished."""
    t0 = time.monotonic()
    s = with_outside_node(tmp_path, ['pilot', '-1', 'recovery', str(5 * 10**8)], 'pilot.log',
                          layout='processes', duration_s=20.0, bag_dir=tmp_path / 'bag',
                          run_dir=tmp_path / 'run', wait_for=['pilot'], step_timeout_s=2.0)
    assert s['missing_nodes'] == ['pilot'], s['error']
    assert 'pilot (outside node of --wait-for: no /control/ack stamped t=0.500 s) stopped ' \
           'answering' in s['error']
    assert s['steps'] == 49 and len(s['timeseries'].t_s) == 51   # acked up to t(49)
    assert bag_info(tmp_path / 'bag')['message_count'] > 0
    assert time.monotonic() - t0 < 90


def test_a_wall_limit_before_the_start_names_the_nodes_the_clock_waits_for(tmp_path):
    """No outside node joins: the graph's nodes hold t = 0 but the clock never starts, and the
    wall-time limit's error says whose t = 0 output it was waiting for: the pilot's ack, and
    the recorder's progress, which waits for the ack too."""
    s = run_graph(FLEUR, layout='single', duration_s=1.0, dt_s=0.01, wait_for=['pilot'],
                  max_wall_s=4, run_dir=tmp_path / 'run')
    assert s['error'] == ('run exceeded max_wall_s=4 s; the clock had not started: no t=0 '
                          'output from pilot, recorder')


def test_a_wall_limit_names_the_tick_and_the_node_the_clock_waits_for(tmp_path):
    """The outside node stops acknowledging at t = 0.5 s and the step timeout is longer than
    the run may take, so the wall-time limit ends the run; its error, from the clock's status
    file (a process per node, forked as the console script starts them), says the clock had
    sent tick 50 (the pilot acknowledged t(49)) and was waiting for the pilot alone (the
    recorder may lag 32 steps). The limit counts from the nodes' start: 15 s is several times
    a loaded machine's start-up and 50 steps."""
    s = with_outside_node(tmp_path, ['pilot', '-1', 'recovery', str(5 * 10**8)], 'pilot.log',
                          layout='processes', duration_s=20.0,
                          run_dir=tmp_path / 'run', wait_for=['pilot'], step_timeout_s=60.0,
                          max_wall_s=15)
    assert s['error'] == ('run exceeded max_wall_s=15 s; the clock had sent tick 50 and was '
                          'waiting for pilot')


@pytest.mark.parametrize('status, clause', [
    ({}, 'the sim clock wrote no status (it was still starting, or was killed)'),
    ({'tick': 0, 'started': False, 'waiting_for': ['hull_dynamics', 'recorder']},
     'the clock had not started: no t=0 output from hull_dynamics, recorder'),
    ({'tick': 7, 'started': True, 'waiting_for': []},
     'the clock had sent tick 7 and was waiting for no node (pacing to the wall clock)')])
def test_the_wall_limit_error_reads_the_clock_status(status, clause):
    """The clause from a status as the clock writes it (JSON), and a note when it wrote none."""
    status = json.loads(json.dumps(status))
    assert wall_limit_error(3.0, status) == f'run exceeded max_wall_s=3.0 s; {clause}'


def test_a_namespaced_graph_keeps_the_global_clock(tmp_path):
    """--namespace: every topic but /clock under it, in either layout; the bag holds the
    namespaced names and decodes to the same series as a run without one; an outside node in
    that namespace takes part."""
    plain = run_graph(FLEUR, layout='single', duration_s=0.5, dt_s=0.01,
                      bag_dir=tmp_path / 'plain', max_wall_s=60)
    for layout in ('single', 'processes'):
        bag = tmp_path / layout
        s = with_outside_node(tmp_path, ['pilot', '-1', 'recovery'], f'{layout}.log',
                              layout=layout, duration_s=0.5, bag_dir=bag,
                              run_dir=tmp_path / f'{layout}.run', namespace='boat1',
                              wait_for=['pilot'], step_timeout_s=20.0)
        assert s['error'] is None, s['error']
        topics = {t['name'] for t in bag_info(bag)['topics']}
        assert '/clock' in topics and '/boat1/hull/twist' in topics
        assert '/boat1/control/ack' in topics
        assert not topics - {'/clock'} - {t for t in topics if t.startswith('/boat1/')}
        assert s['timeseries'].values.tobytes() == plain['timeseries'].values.tobytes()
        assert json.loads((bag / GRAPH_FILE).read_text())['namespace'] == '/boat1'


def cli(*args, env=None, timeout=120):
    return subprocess.run([sys.executable, '-m', 'wavefoil_twin.cli.main', *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL, env={**os.environ, **(env or {})})


@pytest.mark.parametrize('args, env, message', [
    (['--domain-id', '102'], {}, '--domain-id must be an integer in [0, 101]'),
    (['--domain-id', 'seven'], {}, "--domain-id must be an integer in [0, 101] (ROS 2 domain "
                                   "ids that map to valid ports), got 'seven'"),
    ([], {'ROS_DOMAIN_ID': '-1'}, "ROS_DOMAIN_ID must be an integer in [0, 101]"),
    (['--namespace', 'boat 1'], {}, "--namespace must be names of letters"),
    (['--wait-for', 'recorder'], {}, "--wait-for takes outside node names"),
    (['--wait-for', 'pilot', 'pilot'], {}, "--wait-for names 'pilot' twice"),
])
def test_bad_join_options_are_refused_before_anything_starts(tmp_path, args, env, message):
    commands = [['graph', FLEUR, '--bag', str(tmp_path / 'bag')]]
    if args[:1] == ['--domain-id'] or env:           # mission --graph checks them alike
        commands.append(['mission', 'default', '--graph', '--out', str(tmp_path / 'm')])
    for command in commands:
        proc = cli(*command, *args, env=env)
        assert proc.returncode == 2, proc.stderr
        assert message in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
        assert not (tmp_path / 'bag').exists() and not (tmp_path / 'm').exists()


def test_a_named_domain_is_announced_recorded_and_locked(tmp_path):
    """--domain-id N: printed on stderr as the graph starts, written beside the bag; a second
    run on N while this process holds it elsewhere is refused; ROS_DOMAIN_ID works alike."""
    with domain_lock() as domain:
        held = cli('graph', 'toy', '--model', 'toy_model:build', '--domain-id', str(domain),
                   '--bag', str(tmp_path / 'held'))
        assert held.returncode == 2
        assert f'another wavefoil_twin run holds ROS domain {domain}' in held.stderr
    with domain_lock() as free:       # one nobody holds now
        pass
    for how, args, env in (('option', ['--domain-id', str(free)], {}),
                           ('env', [], {'ROS_DOMAIN_ID': str(free)})):
        bag = tmp_path / how
        proc = cli('graph', 'toy', '--model', 'toy_model:build', '--duration', '0.2',
                   '--bag', str(bag), '--json', *args, env=env)
        assert proc.returncode == 0, proc.stderr
        assert f'graph starting on ROS domain {free}' in proc.stderr.splitlines()[0]
        assert json.loads(proc.stdout)['domain_id'] == free
        joined = json.loads((bag / GRAPH_FILE).read_text())
        assert joined['domain_id'] == free and joined['namespace'] == '/'


def test_two_runs_cannot_share_a_named_domain(tmp_path):
    """A domain held by another process (a run in progress) is refused with exit 2."""
    with pytest.raises(TwinConfigError, match='another wavefoil_twin run holds ROS domain'):
        holder = subprocess.Popen(
            [sys.executable, '-c', 'import sys, time\n'
             'from wavefoil_twin.ros.graph.domain import domain_lock\n'
             'with domain_lock(int(sys.argv[1])):\n    print("held", flush=True)\n'
             '    time.sleep(30)', '97'], stdout=subprocess.PIPE, text=True,
            stdin=subprocess.DEVNULL)
        try:
            assert holder.stdout.readline().strip() == 'held'
            run_graph('', model='toy_model:build', domain_id=97, bag_dir=False,
                      layout='single', duration_s=0.1)
        finally:
            holder.kill()
            holder.wait(5)


TINY_MISSION = """
name: tiny
vessel: fleur
legs:
  - name: out
    duration_s: 0.5
    sea: {type: regular, frequency_hz: 0.65, amplitude_m: 0.06, heading: head}
    command: {mode: propulsion}
  - name: back
    duration_s: 0.5
    sea: {type: regular, frequency_hz: 0.65, amplitude_m: 0.06, heading: head}
    command: {mode: recovery}
report: {plots: false, csv: false, predict: false}
"""


def test_mission_graph_takes_the_join_options(tmp_path):
    """mission --graph --domain-id --namespace --wait-for: the outside node in the namespace
    takes part in every step; the report's graph block and the bag say where it ran."""
    (tmp_path / 'tiny.yaml').write_text(TINY_MISSION)
    with domain_lock() as domain:          # one nobody holds now
        pass
    env = graph_env(domain)
    with open(tmp_path / 'pilot.log', 'wb') as log:
        outside = subprocess.Popen(
            [sys.executable, '-c', OUTSIDE, 'pilot', '-1', 'recovery', '--ros-args', '-r',
             '__ns:=/boat2'], stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
            env=env, start_new_session=True)
    try:
        proc = cli('mission', str(tmp_path / 'tiny.yaml'), '--graph', '--single-process',
                   '--domain-id', str(domain), '--namespace', 'boat2', '--wait-for', 'pilot',
                   '--out', str(tmp_path / 'out'), '--json')
    finally:
        os.killpg(outside.pid, signal.SIGINT)
        try:
            outside.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(outside.pid, signal.SIGKILL)
            outside.wait(5)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.startswith(f'graph starting on ROS domain {domain}, namespace /boat2')
    graph = json.loads((tmp_path / 'out' / 'summary.json').read_text())['graph']
    assert (graph['domain_id'], graph['namespace'], graph['wait_for']) == (
        domain, '/boat2', ['pilot'])
    acks = recorded(tmp_path / 'out' / 'bag', '/boat2/control/ack', Header)
    assert [stamp for stamp, _ in acks] == [k * 10_000_000 for k in range(101)]
