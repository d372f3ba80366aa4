"""`wavefoil-twin graph` as a user runs it: arguments and the bag location checked before any
node starts, one exit-status table (0, 2, 3, 130, 143), signals handled alike in both layouts,
and the run directory removed or kept in the bag."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from rosbags.rosbag2 import Reader
from test_graph_supervision import wait_for_bag

from wavefoil_twin.bags.rosbag2 import bag_info
from wavefoil_twin.ros.graph.domain import domain_lock, lock_dir
from wavefoil_twin.ros.graph.launcher import GRAPH_FILE, RUN_DIR_NAME
from wavefoil_twin.ros.graph.supervisor import group_members

ROOT = Path(__file__).resolve().parents[1]
TOY = ['toy', '--model', 'toy_model:build']


def cli(*args, cwd, timeout=120, env=None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, '-m', 'wavefoil_twin.cli.main', *args], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL, env=env)


def no_tracebacks(proc) -> None:
    assert 'Traceback' not in proc.stderr and 'Traceback' not in proc.stdout, proc.stderr


@pytest.mark.parametrize('args, message', [
    (['--dt', '0.5'], 'simulation.dt_s must be in (0, 0.05] s'),
    (['--duration', '0.005', '--dt', '0.01'], 'shorter than one step of simulation.dt_s=0.01'),
    (['--duration', '1e12'], 'simulation.duration_s must be in (0, 1e+07] s, got 1000000000000.0'),
    (['--duration', 'nan'], 'simulation.duration_s must be in'),
    (['--rate', '0'], '--rate must be in [0.001, 1000]'),
    (['--step-timeout', 'nan'], '--step-timeout must be in [0.05, 3600]'),
    (['--bag', ''], '--bag must not be empty'),
])
def test_bad_graph_arguments_are_refused_before_anything_starts(tmp_path, args, message):
    t0 = time.monotonic()
    proc = cli('graph', 'fleur', *args, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert message in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    no_tracebacks(proc)
    assert not (tmp_path / 'bags').exists()        # no default bag: nothing was started
    assert time.monotonic() - t0 < 60


def test_graph_and_simulate_refuse_run_settings_with_the_same_message(tmp_path):
    for args in (['--dt', '0.5'], ['--duration', '0.005', '--dt', '0.01']):
        graph = cli('graph', 'fleur', *args, cwd=tmp_path)
        simulate = cli('simulate', 'fleur', *args, cwd=tmp_path)
        assert graph.returncode == simulate.returncode == 2
        assert graph.stderr == simulate.stderr


def test_an_existing_bag_is_refused_unless_overwrite(tmp_path):
    bag = tmp_path / 'bag'
    first = cli('graph', *TOY, '--duration', '0.5', '--bag', str(bag), cwd=ROOT)
    assert first.returncode == 0, first.stderr
    files = {p.name: p.read_bytes() for p in bag.iterdir()}
    first_count = bag_info(bag)['message_count']
    t0 = time.monotonic()
    again = cli('graph', *TOY, '--duration', '1', '--bag', str(bag), cwd=ROOT)
    assert again.returncode == 2
    assert str(bag) in again.stderr and '--overwrite' in again.stderr
    assert 'overwrite=True' not in again.stderr
    assert again.stdout == ''                         # no summary: the old bag is not reported
    assert time.monotonic() - t0 < 30                 # refused before starting nodes
    assert {p.name: p.read_bytes() for p in bag.iterdir()} == files
    replaced = cli('graph', *TOY, '--duration', '1', '--bag', str(bag), '--overwrite', '--json',
                   cwd=ROOT)
    assert replaced.returncode == 0, replaced.stderr
    assert json.loads(replaced.stdout)['steps'] == 100
    assert bag_info(bag)['message_count'] > first_count


def test_a_non_finite_run_exits_3_and_says_so(tmp_path):
    bag = tmp_path / 'bag'
    proc = cli('graph', *TOY, '--single-process', '--set', 'toy.hull_k=-1e6', '--duration',
               '2', '--bag', str(bag), '--json', cwd=ROOT)
    assert proc.returncode == 3, proc.stderr
    summary = json.loads(proc.stdout)
    assert summary['non_finite'] is True and summary['completed'] is False
    assert 'non-finite' in proc.stderr and 'hull' in proc.stderr
    assert 0 < summary['steps'] < 200
    assert bag_info(bag)['message_count'] > 0


def test_a_non_finite_node_process_exits_3(tmp_path):
    proc = cli('graph', *TOY, '--set', 'toy.hull_k=-1e6', '--duration', '2', '--bag',
               str(tmp_path / 'bag'), '--json', cwd=ROOT)
    assert proc.returncode == 3, proc.stderr
    summary = json.loads(proc.stdout)
    assert summary['non_finite'] is True
    assert summary['exit_codes']['hull_dynamics'] == 3
    # a failed run keeps its logs, parameters and status in the bag, and says where
    kept = tmp_path / 'bag' / RUN_DIR_NAME
    assert summary['run_dir'] == str(kept)
    assert (kept / 'logs' / 'hull_dynamics.log').is_file() and (kept / 'params.yaml').is_file()


def test_a_run_that_succeeds_leaves_no_run_directory(tmp_path):
    """The run directory is made in the temporary folder, a private one here (the other
    tests' runs make theirs in /tmp meanwhile), and removed when the run succeeds. The
    private folder would hold the run's own domain locks, so the domain is one this process
    holds in the shared folder."""
    temp = tmp_path / 'temp'
    temp.mkdir()
    with domain_lock() as domain:
        proc = cli('graph', *TOY, '--duration', '0.5', '--bag', str(tmp_path / 'bag'),
                   '--domain-id', str(domain), cwd=ROOT, env={**os.environ, 'TMPDIR': str(temp)})
    assert proc.returncode == 0, proc.stderr
    assert 'removed (the run succeeded)' in proc.stdout
    assert [p.name for p in temp.iterdir()] == [lock_dir().name]   # its temporary folder
    assert sorted(p.name for p in (tmp_path / 'bag').iterdir()) == [
        'bag.mcap', GRAPH_FILE, 'metadata.yaml']


@pytest.mark.parametrize('layout', ['--single-process', '--processes'])
@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_a_signal_finishes_the_bag_and_the_summary(tmp_path, layout, sig):
    """SIGINT and SIGTERM, either layout: the bag is finished (rosbags reads it), the partial
    summary printed, one line on stderr, exit 128 + the signal."""
    bag = tmp_path / 'bag'
    with open(tmp_path / 'out', 'w') as out, open(tmp_path / 'err', 'w') as err:
        proc = subprocess.Popen(
            [sys.executable, '-m', 'wavefoil_twin.cli.main', 'graph', *TOY, layout, '--mode',
             'realtime', '--duration', '600', '--bag', str(bag), '--json'],
            cwd=ROOT, stdout=out, stderr=err, stdin=subprocess.DEVNULL)
        try:
            wait_for_bag(bag, timeout_s=60)
            proc.send_signal(sig)
            code = proc.wait(timeout=60)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait(5)
    stderr = (tmp_path / 'err').read_text()
    name = signal.Signals(sig).name
    assert code == 128 + sig, stderr
    assert 'Traceback' not in stderr
    ours = [line for line in stderr.splitlines() if line.startswith('wavefoil-twin')]
    assert ours == [f'wavefoil-twin: interrupted ({name})'], stderr
    summary = json.loads((tmp_path / 'out').read_text())
    assert summary['interrupted'] == name and summary['completed'] is False
    assert summary['error'] == f'interrupted by {name}'
    assert summary['steps'] > 0 and summary['bag_repaired'] is None
    with Reader(bag) as reader:
        assert reader.message_count == bag_info(bag)['message_count'] > 0
        assert sum(1 for _ in reader.messages()) == reader.message_count
    for pid in summary['pids']:
        assert group_members(pid) == []
    if layout == '--processes':
        assert summary['run_dir'] == str(bag / RUN_DIR_NAME)
        assert (bag / RUN_DIR_NAME / 'logs' / 'recorder.log').is_file()
