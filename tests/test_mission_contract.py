"""What a mission report promises: the same metrics as `simulate`, the same schedule on both
backends, every leg that ran in the summary whatever stops the run, outputs that never replace
an earlier run's, strict JSON and the exit-status table."""
import json
import math
import os
import re
import signal
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml

from wavefoil_twin.cli import main as cli
from wavefoil_twin.missions.graph_backend import result_from_timeseries
from wavefoil_twin.missions.runner import MissionRunner
from wavefoil_twin.missions.schedule import settle_s
from wavefoil_twin.missions.spec import mission_from_dict
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.engine import TimeSeries
from wavefoil_twin.sim.model import build_vessel
from wavefoil_twin.sim.runs import simulate

REGULAR = {'type': 'regular', 'frequency_hz': 0.65, 'amplitude_m': 0.06, 'heading': 'head',
           'ramp_periods': 2.0}


@pytest.fixture(scope='module')
def strip():
    return build_vessel(load_config('fleur')).strip


def strict_json(text: str):
    """json.loads that refuses NaN / Infinity (not JSON)."""
    def refuse(name):
        raise ValueError(f'{name} is not JSON')
    return json.loads(text, parse_constant=refuse)


# -- one metrics module ---------------------------------------------------------------------------
def test_simulate_and_a_one_leg_mission_report_the_same_metrics(strip):
    mission = mission_from_dict({
        'vessel': 'fleur', 'overrides': ['foil.spring_constant_nm_per_rad=20'],
        'settle_s': 6.0, 'legs': [{'duration_s': 14.0, 'sea': REGULAR,
                                   'command': {'mode': 'propulsion'}}]})
    leg = MissionRunner(mission, strip=strip).run().legs[0].metrics
    cfg = mission.start_config()
    cfg['simulation'].update(duration_s=14.0, settle_s=6.0)
    _, run = simulate(cfg, strip=strip)
    assert leg['mean_speed_settled_m_s'] == pytest.approx(run['mean_speed_m_s'], abs=1e-12)
    for key in ('heave_amplitude_m', 'pitch_amplitude_deg', 'encounter_frequency_rad_s'):
        assert leg[key] == pytest.approx(run[key], rel=1e-12), key
    for f in ('fwd', 'aft'):
        assert leg['foils'][f] == pytest.approx(run['foils'][f], rel=1e-12), f
        assert 0.0 < leg['foils'][f]['flapping_phase_deg'] < 360.0
        assert leg['pto'][f]['mean_power_settled_w'] == pytest.approx(
            run['pto'][f]['mean_power_w'], abs=1e-12)


# -- one schedule ---------------------------------------------------------------------------------
def test_the_default_settle_time_is_froude_scaled_and_zero_is_honoured():
    legs = [{'duration_s': 100.0, 'sea': REGULAR, 'command': {'mode': 'propulsion'}},
            {'duration_s': 100.0, 'settle_s': 0.0}, {'duration_s': 10.0}]
    boat = mission_from_dict({'vessel': 'autonaut5m', 'legs': legs})
    scale = boat.vessel_cfg['hull']['scale']
    assert [settle_s(boat, leg) for leg in boat.legs] == pytest.approx(
        [20.0 * math.sqrt(scale), 0.0, 5.0])
    zero = mission_from_dict({'vessel': 'fleur', 'settle_s': 0, 'legs': legs})
    assert [settle_s(zero, leg) for leg in zero.legs] == [0.0, 0.0, 0.0]


def test_the_graph_backend_reads_a_run_on_the_engine_schedule(strip):
    """result_from_timeseries (how the graph's bag becomes leg metrics) on the engine's own time
    series gives the engine's leg metrics: same leg windows, same settle defaults."""
    mission = mission_from_dict({
        'vessel': 'fleur', 'settle_s': 0, 'sea_transition_s': 1.0,
        'legs': [{'duration_s': 3.0, 'sea': REGULAR, 'command': {'mode': 'propulsion'}},
                 {'duration_s': 3.0, 'settle_s': 1.0, 'command': {'mode': 'recovery'}}]})
    engine = MissionRunner(mission, strip=strip).run()
    graph = result_from_timeseries(mission, engine.timeseries, wall_s=1.0, error=None)
    assert graph.complete and len(graph.legs) == 2
    for a, b in zip(engine.legs, graph.legs):
        assert a.metrics['settle_s'] == b.metrics['settle_s']
        assert json.dumps(a.metrics, sort_keys=True) == json.dumps(b.metrics, sort_keys=True)
    assert engine.summary()['backend'] == 'engine'
    assert graph.summary()['backend'] == 'graph'


# -- interrupts -----------------------------------------------------------------------------------
def _stepping(main_id: int) -> bool:
    """True while the main thread is inside the mission's step loop."""
    frame = sys._current_frames().get(main_id)
    while frame is not None:
        if frame.f_code.co_name in ('advance', 'run_leg'):
            return True
        frame = frame.f_back
    return False


def _signal_once_stepping(signum: int, delay_s: float, done: threading.Event) -> threading.Thread:
    """Send ``signum`` to this process ``delay_s`` after the step loop started (bounded)."""
    main_id = threading.main_thread().ident

    def send():
        deadline = time.monotonic() + 120.0
        while not _stepping(main_id) and time.monotonic() < deadline and not done.is_set():
            time.sleep(0.001)
        time.sleep(delay_s)
        if not done.is_set():
            os.kill(os.getpid(), signum)
    thread = threading.Thread(target=send, daemon=True)
    thread.start()
    return thread


class _Guard:
    """While running: a SIGINT raises KeyboardInterrupt, as Python's default handler; after
    the run a late signal is only counted, so it can never hit the test itself."""

    def __init__(self):
        self.running, self.late = False, 0

    def __call__(self, signum, frame):
        if self.running:
            raise KeyboardInterrupt
        self.late += 1


def test_sigint_at_any_moment_keeps_every_leg_that_ran(strip):
    """Many short legs, a real SIGINT at spread-out moments: every leg that ran is in the
    result (the last partial), and the legs cover the whole recorded time series."""
    legs = [{'name': f'leg{i}', 'duration_s': 10.0, 'sea': REGULAR,
             'command': {'mode': 'propulsion' if i % 2 else 'recovery'}} for i in range(16)]
    mission = mission_from_dict({'vessel': 'fleur', 'settle_s': 0.05, 'legs': legs})
    MissionRunner(mission, strip=strip).run()          # loads the kernels
    # the signals are spread over the first half of a warm run's step loops (the sender
    # counts from the first leg's start, a little before its step loop), so each lands before
    # the run ends, however fast it is
    wall = MissionRunner(mission, strip=strip).run().wall_time_s
    guard = _Guard()
    previous = signal.signal(signal.SIGINT, guard)
    try:
        for i in range(10):
            runner = MissionRunner(mission, strip=strip)
            done = threading.Event()
            sender = _signal_once_stepping(signal.SIGINT, 0.5 * wall * (i + 0.5) / 10, done)
            guard.running = True
            try:
                result = runner.run()
            finally:
                guard.running = False
                done.set()
                sender.join(5.0)
            ts = result.timeseries
            assert result.interrupted and result.exit_status == 130, i
            assert result.legs, i
            assert result.legs[-1].t_end_s == pytest.approx(ts.t_s[-1], abs=1e-9), i
            assert all(r.complete for r in result.legs[:-1]), i
            summary = result.summary()
            assert summary['totals']['distance_m'] == pytest.approx(ts['hull.x_m'][-1]), i
            assert len(summary['legs']) == len(result.legs), i
    finally:
        signal.signal(signal.SIGINT, previous)


def short_file(tmp_path: Path, **extra) -> Path:
    data = {'name': 'short', 'vessel': 'fleur', 'settle_s': 0.5,
            'legs': [{'name': 'out', 'duration_s': 1.0, 'sea': REGULAR,
                      'command': {'mode': 'propulsion'}},
                     {'name': 'back', 'duration_s': 1.0, 'command': {'mode': 'recovery'}}],
            'report': {'plots': False, 'predict': False}}
    data.update(extra)
    path = tmp_path / 'short.yaml'
    path.write_text(yaml.safe_dump(data))
    return path


def test_sigterm_exits_143_with_every_leg_in_the_summary(tmp_path, capsys):
    # legs of 6000 s: the signal, 1 s after the first leg's start, lands inside it (FLEUR's
    # compiled engine runs about 700x real time here: ~9 s a leg)
    legs = [{'name': f'leg{i}', 'duration_s': 6000.0, 'sea': REGULAR,
             'command': {'mode': 'propulsion'}} for i in range(5)]
    path = short_file(tmp_path, legs=legs, record_interval_s=0.02)    # 1.5e6 rows at most
    out = tmp_path / 'out'
    done = threading.Event()
    previous = signal.signal(signal.SIGTERM, lambda *a: None)   # a late signal is harmless
    try:
        sender = _signal_once_stepping(signal.SIGTERM, 1.0, done)
        status = cli.main(['mission', str(path), '--out', str(out), '--no-plots'])
    finally:
        done.set()
        sender.join(5.0)
        signal.signal(signal.SIGTERM, previous)
    assert status == 143
    assert 'interrupted (SIGTERM)' in capsys.readouterr().err
    summary = strict_json((out / 'summary.json').read_text())
    assert summary['interrupted'] is True and summary['complete'] is False
    assert summary['legs'] and summary['legs'][-1]['complete'] is False
    last_t = float((out / 'timeseries.csv').read_text().splitlines()[-1].split(',')[0])
    assert summary['legs'][-1]['t_end_s'] == pytest.approx(last_t, abs=1e-9)
    assert summary['totals']['sim_time_s'] == pytest.approx(last_t, abs=1e-9)


def test_a_run_that_goes_non_finite_exits_3_with_what_it_computed(tmp_path, capsys):
    """A mode change needs dt <= 0.02 s (README): at 0.05 s releasing the heave lock diverges."""
    path = short_file(tmp_path, dt_s=0.05, legs=[
        {'name': 'out', 'duration_s': 10.0, 'sea': {**REGULAR, 'amplitude_m': 0.1},
         'command': {'mode': 'propulsion'}},
        {'name': 'release', 'duration_s': 60.0, 'command': {'mode': 'recovery'}}])
    out = tmp_path / 'out'
    assert cli.main(['mission', str(path), '--out', str(out), '--json']) == 3
    summary = strict_json(capsys.readouterr().out)
    assert summary['complete'] is False and summary['interrupted'] is False
    assert 'non-finite' in summary['error'] and summary['legs'][0]['complete'] is True
    assert strict_json((out / 'summary.json').read_text()) == summary


# -- outputs --------------------------------------------------------------------------------------
@pytest.mark.parametrize('name', ['/tmp/wavefoil_abs_mission_name', '../../x', 'a/../../b'])
def test_a_mission_name_is_a_label_not_a_path(tmp_path, monkeypatch, name, capsys):
    work = tmp_path / 'work' / 'deeper'
    work.mkdir(parents=True)
    monkeypatch.chdir(work)
    path = short_file(tmp_path, name=name)
    assert cli.main(['mission', str(path), '--json']) == 0
    written = Path(strict_json(capsys.readouterr().out)['files']['summary_json'])
    assert written.resolve().parent.parent == (work / 'missions').resolve()
    assert not Path('/tmp/wavefoil_abs_mission_name').exists()
    assert not (tmp_path / 'x').exists() and not (tmp_path / 'work' / 'x').exists()


def test_out_that_is_a_file_or_holds_results_is_refused_before_running(tmp_path, capsys):
    path = short_file(tmp_path)
    a_file = tmp_path / 'a_file'
    a_file.write_text('keep me')
    assert cli.main(['mission', str(path), '--out', str(a_file)]) == 2
    assert 'exists and is not a directory' in capsys.readouterr().err
    assert a_file.read_text() == 'keep me'
    earlier = tmp_path / 'earlier'
    earlier.mkdir()
    (earlier / 'summary.json').write_text('{"earlier": true}')
    t0 = time.perf_counter()
    assert cli.main(['mission', str(path), '--out', str(earlier)]) == 2
    assert time.perf_counter() - t0 < 5.0                      # refused before any run
    err = capsys.readouterr().err
    assert 'already holds summary.json' in err and '--overwrite' in err
    assert (earlier / 'summary.json').read_text() == '{"earlier": true}'
    assert cli.main(['mission', str(path), '--out', str(earlier), '--overwrite']) == 0
    assert strict_json((earlier / 'summary.json').read_text())['complete'] is True


@pytest.mark.skipif(os.geteuid() == 0, reason='root may write anywhere')
def test_an_unwritable_out_is_refused_before_running(tmp_path, capsys):
    locked = tmp_path / 'locked'
    locked.mkdir()
    locked.chmod(0o500)
    try:
        assert cli.main(['mission', str(short_file(tmp_path)), '--out',
                         str(locked / 'report')]) == 2
        assert 'is not writable' in capsys.readouterr().err
    finally:
        locked.chmod(0o700)


def test_summary_json_is_strict_json_with_real_booleans(tmp_path, capsys, strip):
    """A foil held rigid in pitch has no flapping phase: null, not NaN."""
    path = short_file(tmp_path, overrides=['foil.spring_constant_nm_per_rad=400'])
    out = tmp_path / 'out'
    assert cli.main(['mission', str(path), '--out', str(out), '--json']) == 0
    printed = strict_json(capsys.readouterr().out)
    saved = strict_json((out / 'summary.json').read_text())
    assert saved == printed
    assert saved['complete'] is True and saved['interrupted'] is False
    assert all(leg['complete'] is True for leg in saved['legs'])
    phases = [f['flapping_phase_deg'] for leg in saved['legs'] for f in leg['foils'].values()]
    assert phases and all(p is None for p in phases)


@pytest.mark.parametrize('error, signal_name, status', [
    ('interrupted by SIGTERM', 'SIGTERM', 143),
    ('interrupted by SIGTERM; bag repair failed: no chunk', 'SIGTERM', 143),
    ('interrupted by SIGINT', 'SIGINT', 130), (None, None, 0)])
def test_a_graph_mission_reports_the_signal_that_stopped_it(strip, error, signal_name, status):
    """The graph summary names the signal that stopped it; the exit status follows it, not the
    error's wording."""
    from wavefoil_twin.errors import InterruptFlag
    from wavefoil_twin.missions.graph_backend import _graph_interrupt
    mission = mission_from_dict({'vessel': 'fleur', 'legs': [
        {'duration_s': 1.0, 'sea': REGULAR, 'command': {'mode': 'propulsion'}}]})
    engine = MissionRunner(mission, strip=strip).run()
    interrupt = _graph_interrupt(InterruptFlag(), signal_name)
    result = result_from_timeseries(mission, engine.timeseries, wall_s=1.0, error=error,
                                    interrupt=interrupt)
    assert result.exit_status == status
    assert result.summary()['interrupted'] is (status in (130, 143))


def test_a_graph_mission_that_lost_a_node_is_exit_status_4(strip):
    """A run cut short by a lost node is status 4 (errors.EXIT_WORKER_LOST), not 3."""
    mission = mission_from_dict({'vessel': 'fleur', 'legs': [
        {'duration_s': 1.0, 'sea': REGULAR, 'command': {'mode': 'propulsion'}}]})
    full = MissionRunner(mission, strip=strip).run().timeseries
    cut = TimeSeries(full.names, full.t_s[:40], full.values[:40], complete=False,
                     error='foil_fwd killed by SIGKILL')
    result = result_from_timeseries(mission, cut, wall_s=1.0, error=cut.error, interrupt=None)
    assert result.exit_status == 3                  # as the engine would: stopped early
    result.graph_failed = True                      # what run_mission_graph sets for it
    assert result.exit_status == 4


@pytest.mark.parametrize('report, message', [
    ({'predict': True, 'predict_frequencies': 1},
     r'report.predict_frequencies must be in \[2, 64\]'),
    ({'predict': True, 'predict_speeds_m_s': ['fast']}, r'report.predict_speeds_m_s\[0\]'),
    ({'predict': True, 'predict_speeds_m_s': [0.1, 30.0]}, r'predict_speeds_m_s\[1\] must be'),
    ({'predict': True, 'predict_periods': 5.0}, r'report.predict_periods must be in'),
    ({'predict': True, 'predict_jobs': 0}, r'report.predict_jobs must be in \[1, 64\]')])
def test_prediction_options_are_refused_before_the_mission_runs(tmp_path, capsys, report,
                                                                message):
    """The prediction grid runs after the mission: its options are checked before, or a bad
    one would cost the run its report."""
    path = short_file(tmp_path, report={'plots': False, **report})
    out = tmp_path / 'out'
    t0 = time.perf_counter()
    assert cli.main(['mission', str(path), '--out', str(out)]) == 2
    assert time.perf_counter() - t0 < 5.0                      # refused before any run
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and re.search(message, err[0]), err
    assert not out.exists()


def test_mission_jobs_are_checked_before_running(tmp_path, capsys):
    path = short_file(tmp_path)
    assert cli.main(['mission', str(path), '--out', str(tmp_path / 'o'), '--jobs', '0']) == 2
    assert '--jobs must be in [1, 64], got 0' in capsys.readouterr().err
    assert not (tmp_path / 'o').exists()
