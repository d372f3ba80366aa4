"""A small sweep on a 2-worker LocalCluster: every case once, resume, failures, exact results.

Six cases of 6 s sea time (one deliberately invalid); bounded to well under a minute.
"""
import io
import json
import math
import shutil
import signal
import subprocess
import sys
import time

import pyarrow.csv as pacsv
import pyarrow.parquet as pq
import pytest
import yaml

from wavefoil_twin import files
from wavefoil_twin.cli.main import main
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.runs import simulate
from wavefoil_twin.sweeps.cases import config_hash, resolve_cases
from wavefoil_twin.sweeps.runner import run_sweep
from wavefoil_twin.sweeps.spec import load_sweep
from wavefoil_twin.sweeps.store import PARTS
from wavefoil_twin.sweeps.worker import code_hash

FREQUENCIES = [0.55, 0.6, 0.65, 0.7, 0.75, 0.6]
CHORDS = [0.23, 0.23, 0.2, 0.23, 0.25, -0.1]          # the last case is invalid
FIXED = ['waves.ramp_periods=2', 'simulation.duration_s=6.0', 'simulation.settle_s=3.0']
METRICS = ['mean_speed_m_s', 'pitch_amplitude_deg', 'foils.fwd.pitch_amplitude_deg',
           'foils.aft.mean_thrust_n', 'pto.fwd.mean_power_w', 'froude_number']
SWEEP = {
    'name': 'ci_small', 'base': 'fleur', 'set': {'waves.ramp_periods': 2},
    'run': {'duration_s': 6.0, 'settle_s': 3.0}, 'combine': 'zip',
    'parameters': {'waves.frequency_hz': FREQUENCIES, 'foil.chord_m': CHORDS},
    'metrics': METRICS,
    'plots': [{'name': 'speed', 'x': 'waves.frequency_hz', 'y': 'mean_speed_m_s'},
              {'name': 'map', 'kind': 'heatmap', 'x': 'waves.frequency_hz',
               'y': 'foil.chord_m', 'z': 'foils.fwd.pitch_amplitude_deg'}],
}


@pytest.fixture(scope='module')
def swept(tmp_path_factory):
    root = tmp_path_factory.mktemp('sweep')
    path = root / 'ci_small.yaml'
    path.write_text(yaml.safe_dump(SWEEP, sort_keys=False))
    out = root / 'out'
    stats = run_sweep(load_sweep(path), out_dir=out, workers=2, progress=False)
    return path, out, stats


def table(out):
    return pq.read_table(out / 'results.parquet').to_pylist()


def comparable(rows, skip=()):
    """Rows with NaN made comparable (NaN != NaN) and the ``skip`` columns dropped."""
    return [{k: 'nan' if isinstance(v, float) and math.isnan(v) else v
             for k, v in r.items() if k not in skip} for r in rows]


def test_every_case_is_present_once(swept):
    path, out, stats = swept
    rows = table(out)
    cases = resolve_cases(load_sweep(path))
    assert stats['workers'] == 2 and stats['ran'] == 6 and stats['lost'] == 0
    assert [r['case'] for r in rows] == list(range(6))
    assert [r['config_hash'] for r in rows] == [c.config_hash for c in cases]
    assert len({r['config_hash'] for r in rows}) == 6
    assert [(r['waves.frequency_hz'], r['foil.chord_m']) for r in rows] == list(
        zip(FREQUENCIES, CHORDS))
    assert sorted(p.stem for p in (out / PARTS).glob('*.json')) == sorted(
        r['config_hash'] for r in rows)


def test_invalid_case_is_recorded_and_the_others_run(swept):
    _, out, stats = swept
    rows = table(out)
    assert [r['status'] for r in rows] == ['ok'] * 5 + ['failed']
    bad = rows[-1]
    assert bad['error'] == 'TwinConfigError: foil.chord_m must be > 0, got -0.1'
    assert math.isnan(bad['mean_speed_m_s']) and bad['converged'] is None
    assert stats['failed'] == 1
    assert all(r['error'] is None and math.isfinite(r['mean_speed_m_s']) for r in rows[:5])


def test_results_equal_simulate_case_by_case(swept):
    """The engine is deterministic: a sweep row is exactly the one-by-one run."""
    _, out, _ = swept
    for row in table(out)[:5]:
        cfg = load_config('fleur', FIXED + [f'waves.frequency_hz={row["waves.frequency_hz"]!r}',
                                            f'foil.chord_m={row["foil.chord_m"]!r}'])
        assert config_hash(cfg) == row['config_hash']
        _, summary = simulate(cfg)
        assert row['mean_speed_m_s'] == summary['mean_speed_m_s']
        assert row['pitch_amplitude_deg'] == summary['pitch_amplitude_deg']
        assert row['foils.fwd.pitch_amplitude_deg'] == summary['foils']['fwd'][
            'pitch_amplitude_deg']
        assert row['foils.aft.mean_thrust_n'] == summary['foils']['aft']['mean_thrust_n']
        assert row['pto.fwd.mean_power_w'] == summary['pto']['fwd']['mean_power_w']
        assert row['froude_number'] == summary['mean_speed_m_s'] / math.sqrt(9.81 * 2.27)
        assert row['converged'] == summary['converged']


def test_csv_copy_holds_the_same_table(swept):
    _, out, _ = swept
    csv = pacsv.read_csv(out / 'results.csv').to_pylist()
    rows = table(out)
    assert len(csv) == 6 and list(csv[0]) == list(rows[0])
    assert [r['mean_speed_m_s'] for r in csv[:5]] == [r['mean_speed_m_s'] for r in rows[:5]]


def test_rerun_skips_every_case_without_a_cluster(swept, capsys):
    path, out, _ = swept
    before = table(out)
    assert main(['sweep', str(path), '--out', str(out)]) == 0
    assert '6 cases: 0 run, 6 already done, 1 failed, 0 lost' in capsys.readouterr().out
    assert comparable(table(out)) == comparable(before)
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['workers'] == 0 and summary['skipped'] == 6


def test_resume_runs_only_the_missing_cases(swept):
    """Two cases in neither resume source (parts/, results.parquet) run; the rest read back
    from their parts exactly (NaN included)."""
    path, out, _ = swept
    before = table(out)
    (out / 'results.parquet').unlink()
    (out / 'results.csv').unlink()           # a CSV alone is refused as a table to replace
    for row in before[1:3]:
        (out / PARTS / f'{row["config_hash"]}.json').unlink()
    stats = run_sweep(load_sweep(path), out_dir=out, workers=2, progress=False)
    assert (stats['ran'], stats['skipped']) == (2, 4)
    assert comparable(table(out), ['wall_time_s']) == comparable(before, ['wall_time_s'])


def test_plot_writes_one_png_per_plot(swept, tmp_path, capsys):
    _, out, _ = swept
    assert main(['plot', str(out), '--out', str(tmp_path)]) == 0
    files = sorted(p.name for p in tmp_path.glob('*.png'))
    assert files == ['map.png', 'speed.png']
    assert all((tmp_path / f).stat().st_size > 10_000 for f in files)


def test_workers_and_scheduler_are_exclusive(swept):
    path, out, _ = swept
    assert main(['sweep', str(path), '--out', str(out), '--workers', '2',
                 '--scheduler', 'tcp://127.0.0.1:1']) == 2


def test_table_types_and_code_hash(swept):
    _, out, _ = swept
    schema = pq.read_schema(out / 'results.parquet')
    assert str(schema.field('error').type) == 'string'
    assert str(schema.field('warnings').type) == 'string'
    assert str(schema.field('converged').type) == 'bool'
    assert str(schema.field('case').type) == 'int64'
    assert {r['code_hash'] for r in table(out)} == {code_hash()}


def test_rows_from_other_engine_code_are_reported_stale(swept):
    path, out, _ = swept
    part = out / PARTS / f'{table(out)[0]["config_hash"]}.json'
    original = part.read_text()
    data = json.loads(original)
    data['row']['code_hash'] = 'older-physics'
    part.write_text(json.dumps(data))
    try:
        stats = run_sweep(load_sweep(path), out_dir=out, progress=False)
        assert (stats['ran'], stats['stale']) == (0, 1)
    finally:
        part.write_text(original)


# --------------------------------------------------------------------------------------------
# Nothing finished is ever lost (issue #12)

def strict_json(text):
    """json.loads that refuses NaN/Infinity (what a strict JSON reader does)."""
    def refuse(name):
        raise ValueError(f'not strict JSON: {name}')
    return json.loads(text, parse_constant=refuse)


def copy_of(out, tmp_path):
    dest = tmp_path / 'out'
    shutil.copytree(out, dest)
    return dest


def test_results_table_is_a_resume_source(swept, tmp_path):
    """With parts/ gone, the cases in results.parquet are not run again."""
    path, out, _ = swept
    out = copy_of(out, tmp_path)
    before = table(out)
    shutil.rmtree(out / PARTS)
    stats = run_sweep(load_sweep(path), out_dir=out, workers=1, progress=False)
    assert (stats['ran'], stats['skipped'], stats['workers']) == (0, 6, 0)
    assert comparable(table(out)) == comparable(before)


def _wait_for(predicate, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f'timed out after {timeout_s} s waiting for {what}')
        time.sleep(0.1)


@pytest.mark.parametrize('signum, status', [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_interrupt_keeps_every_finished_row(swept, tmp_path, signum, status):
    """parts/ gone, four cases added to the sweep; a signal after the first new case: the table
    still holds the six earlier rows and gains the new one(s); exit 128 + signal.

    The last three new cases sail 120 s each (about 1.5 s of wall time), so that the signal
    falls while one of them runs: 6 s cases end in a tenth of a second, within the poll."""
    _, out, _ = swept
    out = copy_of(out, tmp_path)
    before = table(out)
    shutil.rmtree(out / PARTS)
    longer = {**SWEEP, 'parameters': {'waves.frequency_hz': FREQUENCIES + [0.8, 0.85, 0.9, 0.95],
                                      'foil.chord_m': CHORDS + [0.23] * 4,
                                      'simulation.duration_s': [6.0] * 7 + [120.0] * 3}}
    path = tmp_path / 'longer.yaml'
    path.write_text(yaml.safe_dump(longer, sort_keys=False))
    proc = subprocess.Popen([sys.executable, '-m', 'wavefoil_twin.cli.main', 'sweep', str(path),
                             '--out', str(out), '--workers', '1'],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        _wait_for(lambda: any((out / PARTS).glob('*.json')) or proc.poll() is not None, 180,
                  'the first finished case')
        proc.send_signal(signum)
        _, err = proc.communicate(timeout=90)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=30)
    assert proc.returncode == status, err
    assert 'Traceback' not in err and 'interrupted' in err
    rows = {r['config_hash']: r for r in table(out)}
    assert [rows[r['config_hash']]['simulation.duration_s'] for r in before] == [6.0] * 6
    assert comparable([rows[r['config_hash']] for r in before],
                      skip=('simulation.duration_s',)) == comparable(before)
    assert 7 <= len(rows) < 10
    assert len(pacsv.read_csv(out / 'results.csv').to_pylist()) == len(rows)
    summary = strict_json((out / 'summary.json').read_text())
    assert summary['interrupted'] == signal.Signals(signum).name
    assert summary['complete'] is False and summary['present'] == len(rows)


def test_a_table_of_other_cases_is_not_replaced(swept, tmp_path, capsys):
    """A sweep whose cases are not those of the table in --out is refused before it runs;
    --overwrite lets it replace that table."""
    _, out, _ = swept
    out = copy_of(out, tmp_path)
    shutil.rmtree(out / PARTS)
    before = (out / 'results.parquet').read_bytes(), (out / 'results.csv').read_bytes()
    other = {**SWEEP, 'combine': 'cross', 'parameters': {'simulation.dt_s': [0.2]}}  # no run
    path = tmp_path / 'other.yaml'
    path.write_text(yaml.safe_dump(other, sort_keys=False))
    assert main(['sweep', str(path), '--out', str(out), '--workers', '1']) == 2
    err = capsys.readouterr().err
    assert 'results.parquet holds 6 row(s) of cases that are not in sweep' in err
    assert '--overwrite' in err and len(err.strip().splitlines()) == 1
    assert ((out / 'results.parquet').read_bytes(), (out / 'results.csv').read_bytes()) == before
    (out / 'results.parquet').unlink()
    assert main(['sweep', str(path), '--out', str(out)]) == 2
    assert 'holds results.csv without results.parquet' in capsys.readouterr().err
    assert (out / 'results.csv').read_bytes() == before[1]
    assert main(['sweep', str(path), '--out', str(out), '--overwrite']) == 0
    assert [r['simulation.dt_s'] for r in table(out)] == [0.2]


def test_out_that_is_a_file_is_refused_before_any_case(swept, tmp_path, capsys):
    """--out a file, below a file, or holding another command's results: exit 2 at once."""
    path, _, _ = swept
    file = tmp_path / 'taken'
    file.write_text('mine')
    for out in (file, file / 'below'):
        assert main(['sweep', str(path), '--out', str(out), '--workers', '1']) == 2
        err = capsys.readouterr().err
        assert err.startswith('wavefoil-twin: error: --out ') and 'Traceback' not in err
    assert file.read_text() == 'mine'
    other = tmp_path / 'mission_out'
    other.mkdir()
    (other / 'summary.json').write_text('{"legs": []}')
    assert main(['sweep', str(path), '--out', str(other), '--workers', '1']) == 2
    assert 'already holds summary.json (give --overwrite' in capsys.readouterr().err
    assert (other / 'summary.json').read_text() == '{"legs": []}'


@pytest.mark.parametrize('name', ['../../../escaped', 'ABSOLUTE'])
def test_a_sweep_name_is_a_label_not_a_path(tmp_path, monkeypatch, name):
    """The default output stays under out/sweeps/ whatever the file's name holds (one case
    refused by the config checks: nothing runs on a cluster)."""
    work = tmp_path / 'work'
    work.mkdir()
    monkeypatch.chdir(work)
    if name == 'ABSOLUTE':
        name = str(tmp_path / 'abs')
    path = tmp_path / 'named.yaml'
    path.write_text(yaml.safe_dump({'name': name, 'base': 'fleur',
                                    'parameters': {'simulation.dt_s': [0.2]},
                                    'metrics': ['mean_speed_m_s']}))
    assert main(['sweep', str(path)]) == 0
    written = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob('results.csv'))
    assert written == [f'work/out/sweeps/{files.label(name)}/results.csv']


def test_json_files_are_strict(swept):
    """summary.json, sweep.json and every part parse as strict JSON (NaN written as null)."""
    _, out, _ = swept
    for path in [out / 'summary.json', out / 'sweep.json', *(out / PARTS).glob('*.json')]:
        strict_json(path.read_text())


def test_progress_line_only_on_a_terminal(tmp_path):
    """Two cases refused by the config checks (no cluster): the line counts them as they are
    recorded when enabled, and is silent on a stream that is not a TTY."""
    s = load_sweep_dict({'base': 'fleur', 'parameters': {'simulation.dt_s': [0.2, 0.3]},
                         'metrics': ['mean_speed_m_s']}, tmp_path)
    quiet, shown = io.StringIO(), io.StringIO()
    run_sweep(s, out_dir=tmp_path / 'a', stream=quiet)
    run_sweep(s, out_dir=tmp_path / 'b', stream=shown, progress=True)
    assert quiet.getvalue() == ''
    assert '1/2 cases' in shown.getvalue() and '2/2 cases' in shown.getvalue()
    assert '2 failed' in shown.getvalue() and shown.getvalue().endswith('\n')


def load_sweep_dict(raw, folder):
    path = folder / 'sweep.yaml'
    path.write_text(yaml.safe_dump(raw))
    return load_sweep(path)


def test_workers_read_the_hull_table_kept_between_runs(tmp_path, monkeypatch):
    """A worker reads its hull's table from the folder kept between runs: a table planted
    there with a3 5 % larger moves the sweep's result, and the unchanged one gives the result
    of a table computed afresh."""
    import numpy as np

    from wavefoil_twin.sim import model
    monkeypatch.setenv(model.CACHE_ENV, str(tmp_path / 'cache'))
    one = {**SWEEP, 'name': 'one_case', 'parameters': {'waves.frequency_hz': [0.65]},
           'run': {'duration_s': 2.0, 'settle_s': 1.0}, 'combine': 'cross', 'plots': []}
    path = tmp_path / 'one_case.yaml'
    path.write_text(yaml.safe_dump(one, sort_keys=False))

    def speed(out: str) -> float:
        run_sweep(load_sweep(path), out_dir=tmp_path / out, workers=1, progress=False)
        (row,) = table(tmp_path / out)
        assert row['status'] == 'ok', row['error']
        return row['mean_speed_m_s']

    first = speed('first')
    (cached,) = model.shared_cache_dir().glob('strip_*.npz')
    cfg = load_config('fleur', ['waves.ramp_periods=2', 'simulation.duration_s=2.0',
                                'simulation.settle_s=1.0', 'waves.frequency_hz=0.65'])
    monkeypatch.setenv(model.CACHE_ENV, '')          # computed here, in memory only
    model._STRIPS.clear()
    assert simulate(cfg)[1]['mean_speed_m_s'] == first
    with np.load(cached) as data:
        planted = {k: data[k] for k in data.files}
    planted['a3'] = planted['a3'] * 1.05
    np.savez(cached, **planted)
    monkeypatch.setenv(model.CACHE_ENV, str(tmp_path / 'cache'))
    assert speed('planted') != first
