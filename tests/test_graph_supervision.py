"""Supervision: a node that exits or stops answering ends the run, names the node, leaves the
bag readable and leaves no process behind; SIGINT to the launcher shuts everything down."""
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from tests import toy_model
from wavefoil_twin.bags.rosbag2 import bag_info
from wavefoil_twin.bags.series import iter_raw
from wavefoil_twin.ros.graph.launcher import run_graph
from wavefoil_twin.ros.graph.supervisor import group_members
from wavefoil_twin.ros.nodes.recorder import CHUNK_BYTES
from wavefoil_twin.ros.topics import build_topics, node_name

TOY = 'toy_model:build'
ROOT = Path(__file__).resolve().parents[1]


def processes_of(run_dir: Path) -> list[int]:
    """Pids of live processes whose command line mentions run_dir (the graph's children)."""
    pids = []
    for entry in os.listdir('/proc'):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            cmd = Path(f'/proc/{entry}/cmdline').read_bytes()
            state = Path(f'/proc/{entry}/stat').read_text().rsplit(')', 1)[1].split()[0]
        except OSError:
            continue
        if str(run_dir).encode() in cmd and state != 'Z':
            pids.append(int(entry))
    return pids


def node_pid(run_dir: Path, node: str, timeout_s: float = 30.0) -> int:
    """Wait (bounded) until the node's process exists and has started stepping."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for pid in processes_of(run_dir):
            cmd = Path(f'/proc/{pid}/cmdline').read_bytes()
            if f'__node:={node}'.encode() in cmd and (run_dir / 'logs').is_dir():
                return pid
        time.sleep(0.05)
    raise TimeoutError(f'{node} did not start within {timeout_s} s')


def wait_for_bag(bag: Path, chunks: int = 1, timeout_s: float = 30.0) -> None:
    """Wait (bounded) until the recorder has flushed `chunks` chunks to the bag: the graph is
    then past t = 0 and stepping (every node has published, the recorder holds it all)."""
    deadline = time.monotonic() + timeout_s
    while sum(f.stat().st_size for f in bag.glob('*.mcap')) < chunks * CHUNK_BYTES:
        if time.monotonic() > deadline:
            raise TimeoutError(f'no {chunks} chunks in the bag at {bag} after {timeout_s} s')
        time.sleep(0.02)


def assert_clean(summary, run_dir):
    for pid in summary['pids']:
        assert group_members(pid) == []
    assert processes_of(run_dir) == []


def in_background(fn):
    errors = []

    def target():
        try:
            fn()
        except Exception as exc:  # reported by the test
            errors.append(exc)
    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    return thread, errors


def downstream_of(stepper: str) -> set[str]:
    """Node names of the toy steppers that read a topic ``stepper`` publishes, or a topic of
    one of those, and so on: the nodes a frozen ``stepper`` can hold up."""
    topics = build_topics(toy_model.build())
    found, todo = set(), [stepper]
    while todo:
        publisher = todo.pop()
        for reader in {r for t in topics if t.publisher == publisher for r in t.subscribers}:
            if reader not in found and reader != stepper:
                found.add(reader)
                todo.append(reader)
    return {node_name(s) for s in found}


def run_toy(tmp_path, **kw):
    return run_graph('', layout=kw.pop('layout', 'processes'), model=TOY,
                     bag_dir=tmp_path / 'bag', run_dir=tmp_path / 'run', max_wall_s=60, **kw)


def test_a_failing_stepper_ends_the_run_naming_its_node(tmp_path):
    s = run_toy(tmp_path, overrides=['toy.fail_at_s=0.3'], duration_s=2.0, dt_s=0.01)
    assert 'hull_dynamics exited with code 1' in s['error']
    assert 'injected failure' in s['error']
    assert 0 < len(s['timeseries'].t_s) <= 32
    assert bag_info(tmp_path / 'bag')['message_count'] > 0
    assert_clean(s, tmp_path / 'run')


def test_a_killed_node_ends_the_run(tmp_path):
    def kill():
        pid = node_pid(tmp_path / 'run', 'foil_fwd')
        wait_for_bag(tmp_path / 'bag')
        os.kill(pid, signal.SIGKILL)
    thread, errors = in_background(kill)
    # the kill is seen as the process's exit; the step timeout only bounds a hang
    s = run_toy(tmp_path, mode='realtime', duration_s=30.0, dt_s=0.01, step_timeout_s=10.0)
    thread.join(10)
    assert not errors
    assert 'foil_fwd killed by SIGKILL' in s['error'], s['error']
    assert bag_info(tmp_path / 'bag')['message_count'] > 0
    assert_clean(s, tmp_path / 'run')


def test_a_killed_recorder_leaves_a_finished_bag(tmp_path):
    """SIGKILL to the recorder: the launcher rewrites its unfinished MCAP (bag_repair), and
    only the open chunk is lost."""
    def kill():
        pid = node_pid(tmp_path / 'run', 'recorder')
        wait_for_bag(tmp_path / 'bag', chunks=2)
        os.kill(pid, signal.SIGKILL)
    thread, errors = in_background(kill)
    s = run_toy(tmp_path, duration_s=600.0, dt_s=0.01)
    thread.join(10)
    assert not errors
    assert 'recorder killed by SIGKILL' in s['error'], s['error']
    info = bag_info(tmp_path / 'bag')
    assert info['message_count'] == s['bag_repaired'] > 0
    rows = len(s['timeseries'].t_s)
    assert rows > 0
    # s['steps'] is the recorder's last progress (the clock's barrier): all of it was written,
    # and what is missing fits in the one chunk that was still open. A step's share of a chunk
    # is its MCAP message records: 31 bytes of header each, and the data. rows = steps + 1 when
    # nothing is missing (the t = 0 row).
    record_bytes = sum(31 + len(data) for _, _, data in iter_raw(tmp_path / 'bag'))
    assert -1 <= s['steps'] - rows <= CHUNK_BYTES / (record_bytes / rows) + 2
    assert_clean(s, tmp_path / 'run')


def test_a_node_that_stops_answering_times_out(tmp_path):
    stopped = []

    def freeze():
        pid = node_pid(tmp_path / 'run', 'foil_fwd')
        wait_for_bag(tmp_path / 'bag')
        os.kill(pid, signal.SIGSTOP)
        stopped.append(pid)
    thread, errors = in_background(freeze)
    t0 = time.monotonic()
    # 5 s (the default): a loaded machine can hold a healthy node for a second, and a run that
    # ends on that leaves the freeze unsent
    s = run_toy(tmp_path, duration_s=10_000.0, dt_s=0.01, step_timeout_s=5.0)
    thread.join(35)
    assert not errors and stopped, (errors, s['error'])
    # the frozen node is named; a node downstream of it may be named beside it, since a
    # reliable sample the frozen writer had not yet delivered can never be resent to it
    missing = s['missing_nodes']
    assert s['error'].endswith(', '.join(missing) + ' stopped answering'), s['error']
    assert 'foil_fwd' in missing, s['error']
    assert set(missing) - {'foil_fwd'} <= downstream_of('foil.fwd'), s['error']
    assert time.monotonic() - t0 < 55
    assert bag_info(tmp_path / 'bag')['message_count'] > 0
    assert_clean(s, tmp_path / 'run')


def test_single_process_failure_names_the_node(tmp_path):
    s = run_toy(tmp_path, layout='single', overrides=['toy.fail_at_s=0.3'], duration_s=2.0,
                dt_s=0.01)
    assert 'hull_dynamics' in s['error'] and 'injected failure' in s['error']
    assert bag_info(tmp_path / 'bag')['message_count'] > 0


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_signal_to_the_launcher_shuts_everything_down(tmp_path, sig):
    run_dir, bag = tmp_path / 'run', tmp_path / 'bag'
    env = {**os.environ, 'PYTHONPATH': os.pathsep.join((str(ROOT), os.environ['PYTHONPATH']))}
    with open(tmp_path / 'launcher.log', 'wb') as log:
        launcher = subprocess.Popen(
            [sys.executable, '-m', 'wavefoil_twin.ros.graph.launcher', 'toy', '--model', TOY,
             '--mode', 'realtime', '--duration', '600', '--bag', str(bag),
             '--run-dir', str(run_dir)],
            stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT, env=env, cwd=ROOT)
    try:
        node_pid(run_dir, 'sim_clock')
        wait_for_bag(bag)
        launcher.send_signal(sig)
        code = launcher.wait(timeout=30)
    finally:
        if launcher.poll() is None:
            launcher.kill()
            launcher.wait(5)
    output = (tmp_path / 'launcher.log').read_text()
    assert code == 128 + sig, output
    assert f'wavefoil-twin: interrupted ({signal.Signals(sig).name})' in output
    assert processes_of(run_dir) == []
    assert bag_info(bag)['message_count'] > 0


def test_a_killed_node_is_exit_status_4_naming_it(tmp_path):
    """The command line's status for a graph that lost a node: 4 (errors.EXIT_WORKER_LOST),
    not 1 (a bug), with the node and its signal named and the bag finished."""
    run_dir, bag = tmp_path / 'run', tmp_path / 'bag'
    env = {**os.environ, 'PYTHONPATH': os.pathsep.join((str(ROOT), os.environ['PYTHONPATH']))}
    launcher = subprocess.Popen(
        [sys.executable, '-m', 'wavefoil_twin.cli.main', 'graph', 'toy', '--model', TOY,
         '--mode', 'realtime', '--duration', '600', '--step-timeout', '10', '--bag', str(bag),
         '--run-dir', str(run_dir)],
        stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
        cwd=ROOT)
    try:
        pid = node_pid(run_dir, 'foil_fwd')
        wait_for_bag(bag)
        os.kill(pid, signal.SIGKILL)
        _, err = launcher.communicate(timeout=60)
    finally:
        if launcher.poll() is None:
            launcher.kill()
            launcher.communicate(timeout=5)
    assert launcher.returncode == 4, err
    lines = err.decode().strip().splitlines()     # where to join, then what went wrong
    assert len(lines) == 2 and lines[0].startswith('graph starting on ROS domain '), err
    assert 'foil_fwd killed by SIGKILL' in lines[1], err
    assert processes_of(run_dir) == []
    assert bag_info(bag)['message_count'] > 0


def test_a_realtime_run_waits_for_a_node_held_up_instead_of_losing_steps(tmp_path):
    """Real time, a node held up for 1.5 s (150 steps, more than the topics' depth of 64): the
    clock waits for it (realtime is the lockstep schedule paced), so no tick and no sample is
    lost and the recorded series is whole; the steps it held up are counted late, the first
    against it."""
    held = []

    def hold_up():
        pid = node_pid(tmp_path / 'run', 'foil_fwd')
        wait_for_bag(tmp_path / 'bag')
        os.kill(pid, signal.SIGSTOP)
        try:
            time.sleep(1.5)
        finally:
            os.kill(pid, signal.SIGCONT)
        held.append(pid)
    thread, errors = in_background(hold_up)
    s = run_toy(tmp_path, mode='realtime', duration_s=6.0, dt_s=0.01, step_timeout_s=10.0)
    thread.join(35)
    assert not errors and held, (errors, s['error'])
    assert s['error'] is None, s['error']
    assert len(s['timeseries'].t_s) == 601
    assert s['late_steps'] >= 100 and sum(s['late_inputs'].values()) == s['late_steps']
    assert s['late_inputs'].get('foil_fwd', 0) >= 1, s['late_inputs']
    assert_clean(s, tmp_path / 'run')
