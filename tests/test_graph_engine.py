"""Main correctness test: the lockstep graph reproduces the engine's trajectories.

Both layouts, the real FLEUR config (20 s) and the toy model (graph == engine for any stepper
set). The graph's numbers are read back from its bag, so this also proves the recording.
"""
import numpy as np
import pytest
from toy_model import build as toy

from wavefoil_twin.ros.graph.launcher import run_graph
from wavefoil_twin.ros.graph.supervisor import group_members
from wavefoil_twin.ros.nodes import fast_paths
from wavefoil_twin.sim import engine
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_steppers
from wavefoil_twin.sim.runs import simulate

# processes-layout graphs start their nodes as the console script does (node_forker.py)
pytestmark = pytest.mark.usefixtures('forked_nodes')

TOY = 'toy_model:build'
SIGNALS = ['hull.surge_speed_m_s', 'hull.heave_m', 'hull.pitch_rad', 'foil.fwd.pitch_rad',
           'foil.aft.pitch_rad']


def assert_no_children(summary):
    for pid in summary['pids']:
        assert group_members(pid) == [], f'process group {pid} still has live processes'


@pytest.fixture(scope='module')
def fleur_reference():
    return engine.run(build_steppers(load_config('config/fleur.yaml')), 20.0, 0.01)


@pytest.fixture(scope='module')
def fleur_engine_summary():
    """simulate's summary of the same 20 s (one run for both layouts)."""
    return simulate(load_config('config/fleur.yaml', ['simulation.duration_s=20']))[1]


@pytest.mark.parametrize('layout', ['single', 'processes'])
def test_fleur_graph_reproduces_engine(layout, fleur_reference, fleur_engine_summary, tmp_path):
    s = run_graph('config/fleur.yaml', layout=layout, duration_s=20.0, dt_s=0.01,
                  bag_dir=tmp_path / 'bag', run_dir=tmp_path / 'run', max_wall_s=150)
    assert s['error'] is None, s['error']
    ts, ref = s['timeseries'], fleur_reference
    assert ts.values.shape == ref.values.shape == (2001, len(ref.names))
    for name in SIGNALS:
        np.testing.assert_allclose(ts[name], ref[name], rtol=0, atol=1e-9, err_msg=name)
    # in fact bit-identical (NaN where no command is in force)
    assert ts.values.tobytes() == ref.values.tobytes()
    assert s['real_time_factor'] > 0 and s['late_inputs'] == {}
    assert s['layout'] == layout and s['mode'] == 'lockstep'
    assert 'mean_speed_m_s' in s and 'summary_error' not in s
    assert s['mode_timeline'] == [{'t_s': 0.0, 'mode': 'propulsion'}]     # by name
    # the model's validity checks come from the same series as simulate's
    assert s['validity'] == fleur_engine_summary['validity'] and s['validity']['outside'] == []
    if layout == 'processes':      # the launcher computed the hull table once for every node
        assert len(list((tmp_path / 'run' / 'vessel').glob('strip_*.npz'))) == 1
    assert_no_children(s)


@pytest.mark.parametrize('layout', ['single', 'processes'])
def test_node_params_reach_their_node_in_both_layouts(layout, fleur_reference, tmp_path):
    """A foil's spring given as a node parameter is the run's spring, in either layout."""
    s = run_graph('config/fleur.yaml', layout=layout, duration_s=2.0, dt_s=0.01,
                  node_params={'foil_fwd': {'spring_constant_nm_per_rad': 20.0}},
                  bag_dir=tmp_path / 'bag', run_dir=tmp_path / 'run', max_wall_s=150)
    assert s['error'] is None, s['error']
    stiff = engine.run(build_steppers(load_config(
        'config/fleur.yaml', ['foils.fwd.spring_constant_nm_per_rad=20.0'])), 2.0, 0.01)
    assert s['timeseries'].values.tobytes() == stiff.values.tobytes()
    assert stiff.values.tobytes() != fleur_reference.values[:201].tobytes()


@pytest.mark.parametrize('public', [False, True])
@pytest.mark.parametrize('layout', ['single', 'processes'])
def test_toy_graph_reproduces_engine(layout, public, tmp_path, monkeypatch):
    """Also on rclpy's public API alone (fast_paths off): the same floats."""
    if public:
        monkeypatch.setenv(fast_paths.PUBLIC_ENV, '1')
    s = run_graph('', layout=layout, model=TOY, duration_s=1.0, dt_s=0.005,
                  bag_dir=tmp_path / 'bag', run_dir=tmp_path / 'run', max_wall_s=60)
    assert s['error'] is None, s['error']
    ref = engine.run(toy(), 1.0, 0.005)
    assert s['timeseries'].names == ref.names
    assert s['timeseries'].values.tobytes() == ref.values.tobytes()
    assert s['recorder']['progress'] == 200
    assert_no_children(s)


OPEN_WATER = ['hull.initial_heading_deg=200', 'waves.relative_heading_deg=125',
              'current.speed_m_s=0.05', 'current.direction_to_deg=30', 'rudder.x_m=-0.86',
              'rudder.chord_m=0.09', 'rudder.span_m=0.18', 'rudder.angle_deg=15']


def test_open_water_graph_reproduces_engine(tmp_path):
    """Oblique seas, a current, a heading off the x axis and the rudder over: the new degrees
    of freedom (position, yaw, sway, yaw rate, the rudder, the position over ground) and the
    rudder command cross the graph bit for bit."""
    ref = engine.run(build_steppers(load_config('config/fleur.yaml', OPEN_WATER)), 8.0, 0.01)
    s = run_graph('config/fleur.yaml', overrides=OPEN_WATER, layout='processes',
                  duration_s=8.0, dt_s=0.01, bag_dir=tmp_path / 'bag', run_dir=tmp_path / 'run',
                  max_wall_s=150)
    assert s['error'] is None, s['error']
    ts = s['timeseries']
    assert ts.names == ref.names
    assert abs(ref['hull.yaw_rate_rad_s'][-1]) > 1e-3 and abs(ref['hull.sway_speed_m_s'][-1]) > 0
    assert ts.values.tobytes() == ref.values.tobytes()
    assert_no_children(s)
