"""Missions through the node graph reproduce the engine mission exactly (both layouts)."""
import numpy as np
import pytest

from wavefoil_twin.files import to_json
from wavefoil_twin.missions.graph_backend import run_mission_graph
from wavefoil_twin.missions.runner import MissionRunner
from wavefoil_twin.missions.spec import load_mission

# processes-layout graphs start their nodes as the console script does (node_forker.py)
pytestmark = pytest.mark.usefixtures('forked_nodes')

MISSION = """
name: tiny
vessel: fleur
overrides: [foil.spring_constant_nm_per_rad=20]
sea_transition_s: 2.0
settle_s: 0                      # honoured (the leg without its own settle_s averages from 0)
record_interval_s: 0.01
legs:
  - name: out
    duration_s: 5
    sea: {type: regular, frequency_hz: 0.65, amplitude_m: 0.06, heading: head}
    command: {mode: propulsion}
  - name: recover
    duration_s: 5
    settle_s: 1.5
    sea: {type: jonswap, significant_height_m: 0.1, peak_period_s: 1.5, gamma: 3.3,
          n_components: 40, seed: 3, relative_heading_deg: 150,
          spreading: {function: cos2s, exponent: 8}}
    command: {mode: recovery}
    current: {speed_m_s: 0.1, direction_to_deg: 30}
report: {plots: false, csv: false, predict: false}
"""


@pytest.fixture(scope='module')
def mission_file(tmp_path_factory):
    path = tmp_path_factory.mktemp('mission') / 'tiny.yaml'
    path.write_text(MISSION)
    return path


@pytest.fixture(scope='module')
def engine_result(mission_file):
    return MissionRunner(load_mission(mission_file)).run()


@pytest.mark.parametrize('layout', ['single', 'processes'])
def test_graph_mission_equals_engine_mission(mission_file, engine_result, layout, tmp_path):
    result, summary = run_mission_graph(mission_file, out_dir=tmp_path, layout=layout,
                                        step_timeout_s=30.0)
    assert summary['error'] is None and result.complete
    a, b = engine_result.timeseries, result.timeseries
    assert a.t_s.shape == b.t_s.shape
    for key in ('hull.surge_speed_m_s', 'hull.heave_m', 'hull.pitch_rad', 'foil.fwd.pitch_rad',
                'foil.aft.pitch_rad', 'foil.fwd.relative_heave_m', 'pto.fwd.energy_j',
                'control.mode', 'wave.elevation_m'):
        assert np.max(np.abs(a[key] - b[key])) <= 1e-9, key
    assert [r.metrics['mean_speed_m_s'] for r in result.legs] == pytest.approx(
        [r.metrics['mean_speed_m_s'] for r in engine_result.legs], abs=1e-12)
    # every leg metric, on the one schedule (leg windows, settle defaults)
    assert [r.metrics['settle_s'] for r in result.legs] == [0.0, 1.5]
    for g, e in zip(result.legs, engine_result.legs):
        assert g.metrics.keys() == e.metrics.keys()
        for key, value in e.metrics.items():
            if isinstance(value, float):
                assert g.metrics[key] == pytest.approx(value, rel=1e-9, abs=1e-9), key
            else:
                assert to_json(g.metrics[key]) == to_json(value) or key in ('foils', 'pto'), key
        for part in ('foils', 'pto'):
            for f, values in e.metrics[part].items():
                assert g.metrics[part][f] == pytest.approx(values, rel=1e-9, abs=1e-9,
                                                           nan_ok=True), (part, f)
    assert result.summary()['backend'] == 'graph'
    assert (tmp_path / 'bag' / 'metadata.yaml').is_file()


def test_leg_lengths_off_the_step_grid_run_to_the_end(tmp_path):
    """Legs of 0.306 s at dt 0.01 s: each is round(0.306 / 0.01) = 31 steps, 93 in all, where
    the summed length would give 92; the graph runs the schedule's steps, as the engine does."""
    path = tmp_path / 'offgrid.yaml'
    legs = ''.join(f"  - {{name: leg{i}, duration_s: 0.306, sea: {{type: regular, "
                   f"frequency_hz: 0.65, amplitude_m: 0.06}}, command: {{mode: propulsion}}}}\n"
                   for i in range(3))
    path.write_text(f'name: offgrid\nvessel: fleur\nsettle_s: 0.1\nlegs:\n{legs}'
                    'report: {plots: false, csv: false, predict: false}\n')
    engine = MissionRunner(load_mission(path)).run()
    result, summary = run_mission_graph(path, out_dir=tmp_path / 'out', layout='single',
                                        step_timeout_s=30.0)
    assert engine.complete and result.complete, summary['error']
    assert result.timeseries.t_s.shape == engine.timeseries.t_s.shape
    assert all(leg.complete for leg in result.legs)
