"""The typed top-level API: light import, exports, py.typed installed, and result dataclasses
whose to_dict() is the command line's JSON key for key."""
import copy
import dataclasses
import inspect
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import wavefoil_twin as wt
from wavefoil_twin import api
from wavefoil_twin.ros.graph.launcher import run_graph as launcher_run_graph

ROOT = Path(__file__).resolve().parents[1]
WALL = ('wall_time_s', 'real_time_factor')          # differ from run to run


def python(code: str, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, 'PYTHONPATH': str(ROOT)}
    return subprocess.run([sys.executable, *args, '-c', code], capture_output=True, text=True,
                          timeout=120, env=env, cwd=ROOT)


def test_import_loads_neither_numpy_nor_rclpy():
    proc = python('import sys, wavefoil_twin as wt; '
                  'print(sorted(m for m in ("numpy", "rclpy", "scipy", "wavefoil_twin.api") '
                  'if m in sys.modules)); wt.simulate; print("rclpy" in sys.modules)',
                  '-X', 'importtime')
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split('\n')[:2] == ['[]', 'False']
    own = [line for line in proc.stderr.splitlines() if line.endswith('| wavefoil_twin')]
    assert own and int(own[0].split('|')[1]) < 50_000, own     # cumulative [us]


def test_the_top_level_exports_the_entry_points_and_their_types():
    from wavefoil_twin.autopilot import Autopilot
    from wavefoil_twin.missions.runner import MissionResult
    assert set(wt.__all__) == {'__version__', *wt._EXPORTS}
    assert wt.simulate is api.simulate and wt.run_graph is api.run_graph
    assert wt.run_mission is api.run_mission and wt.load_config is api.load_config
    assert wt.Autopilot is Autopilot and wt.MissionResult is MissionResult
    for name in ('simulate', 'run_graph', 'run_mission', 'load_config'):
        sig = inspect.signature(getattr(wt, name))
        assert sig.return_annotation is not sig.empty, name
        assert all(p.annotation is not p.empty for p in sig.parameters.values()), name
    for cls in (wt.RunSummary, wt.GraphSummary, wt.MissionSummary, wt.SimulationResult,
                wt.GraphResult):
        assert dataclasses.is_dataclass(cls) and cls.__dataclass_params__.frozen
        assert all(f.type for f in dataclasses.fields(cls))
    with pytest.raises(AttributeError, match='no attribute'):
        _ = wt.nothing_here


def test_py_typed_is_installed_with_the_package(tmp_path):
    assert (ROOT / 'wavefoil_twin' / 'py.typed').is_file()
    proc = subprocess.run([sys.executable, 'setup.py', '-q', 'build', '--build-base',
                           str(tmp_path)], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / 'lib' / 'wavefoil_twin' / 'py.typed').is_file()


def cli_json(*args: str) -> dict:
    env = {**os.environ, 'PYTHONPATH': str(ROOT)}
    proc = subprocess.run([sys.executable, '-m', 'wavefoil_twin.cli.main', *args, '--json'],
                          capture_output=True, text=True, timeout=300, env=env, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_simulate_summary_is_the_cli_json_key_for_key():
    printed = cli_json('simulate', 'fleur', '--duration', '2')
    result = wt.simulate('fleur', duration_s=2.0)
    mine = json.loads(json.dumps(result.to_dict()))     # through JSON as the CLI prints it
    assert list(mine) == list(printed)
    assert {k: v for k, v in mine.items() if k not in WALL} == \
        {k: v for k, v in printed.items() if k not in WALL}
    s = result.summary
    assert isinstance(s, wt.RunSummary) and s.extra == {}
    assert s.mean_speed_m_s == printed['mean_speed_m_s'] and s.dt_s == 0.01
    assert s.track['east_m'] == printed['track']['east_m']
    assert len(result.timeseries.t_s) == 201 and result.complete
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.mean_speed_m_s = 1.0


def test_simulate_takes_a_loaded_config_and_checks_overrides_before_running():
    cfg = wt.load_config('fleur')
    result = wt.simulate(cfg, ['waves.amplitude_m=0.03'], duration_s=1.0)
    assert result.summary.sim_time_s == 1.0
    assert cfg['simulation'].get('duration_s') != 1.0          # the caller's dict untouched
    with pytest.raises(wt.TwinConfigError, match='simulation.dt_s must be in'):
        wt.simulate(cfg, dt_s=0.5)
    with pytest.raises(wt.TwinConfigError, match="config file 'nowhere' not found"):
        wt.simulate('nowhere')


def test_graph_summary_round_trips_the_launcher_dict(tmp_path):
    """A real single-process run: the dataclass of its summary gives the dict back (the
    `graph --json` content), and the engine metrics are typed under .metrics."""
    summary = launcher_run_graph('config/fleur.yaml', layout='single', duration_s=0.2,
                                 bag_dir=tmp_path / 'bag', max_wall_s=120)
    ts = summary.pop('timeseries')
    assert summary['error'] is None, summary['error']
    record = wt.GraphSummary.from_dict(copy.deepcopy(summary))
    assert record.to_dict() == summary and list(record.to_dict()) == list(summary)
    assert record.steps == 20 and record.completed and record.extra == {}
    assert isinstance(record.metrics, wt.RunSummary)
    assert record.metrics.mean_speed_m_s == summary['mean_speed_m_s']
    result = wt.GraphResult(ts, record)
    assert result.complete and result.to_dict() == summary
    assert len(ts.t_s) == 21


def test_an_unknown_key_is_kept_in_place():
    summary = {'name': 'x', 'new_key': [1], **{k: 0.0 for k in api.RunSummary.required_names()
                                                if k != 'name'}}
    record = api.RunSummary.from_dict(summary)
    assert record.extra == {'new_key': [1]}
    assert list(record.to_dict()) == list(summary) and record.to_dict() == summary
    with pytest.raises(TypeError, match='mean_speed_m_s'):
        api.RunSummary.from_dict({k: v for k, v in summary.items() if k != 'mean_speed_m_s'})


def test_mission_summary_types_summary_json(tmp_path):
    from wavefoil_twin.missions.spec import mission_from_dict
    sea = {'type': 'regular', 'frequency_hz': 0.65, 'amplitude_m': 0.06, 'heading': 'head'}
    mission = mission_from_dict({'name': 'api', 'vessel': 'fleur', 'settle_s': 0.5, 'legs': [
        {'name': 'out', 'duration_s': 1.0, 'command': {'mode': 'propulsion'}, 'sea': sea},
        {'name': 'back', 'duration_s': 1.0, 'command': {'mode': 'recovery'}, 'sea': sea}]})
    result = wt.run_mission(mission, progress=False)
    assert isinstance(result, wt.MissionResult) and result.exit_status == 0
    summary = result.summary()
    record = wt.MissionSummary.from_dict(summary)
    assert record.to_dict() == summary and list(record.to_dict()) == list(summary)
    assert record.extra == {} and record.legs_completed == 2 and record.backend == 'engine'


def test_a_run_directory_may_be_given_as_a_string(tmp_path):
    """run_dir as str (the annotation's str | PathLike), here in the single-process layout,
    which took only a Path before; the summary names it."""
    summary = launcher_run_graph('config/fleur.yaml', layout='single', duration_s=0.05,
                                 bag_dir=False, run_dir=str(tmp_path / 'run'), max_wall_s=120)
    assert summary['error'] is None, summary['error']
    assert summary['run_dir'] == str(tmp_path / 'run')


def test_two_runs_in_one_second_get_a_bag_directory_each(tmp_path, monkeypatch):
    """The default bag directory, bags/<run name>, and bags/<run name>-2 for a second run of
    the same name (the default name has the second and the pid: two runs a second apart)."""
    monkeypatch.chdir(tmp_path)
    for _ in range(2):
        s = launcher_run_graph(str(ROOT / 'config' / 'fleur.yaml'), layout='single',
                               duration_s=0.02, run_name='twice', max_wall_s=120)
        assert s['error'] is None, s['error']
    assert sorted(p.name for p in (tmp_path / 'bags').iterdir()) == ['twice', 'twice-2']
