"""Realtime mode: the lockstep schedule paced to the wall clock. The physics is the lockstep
run's bit for bit; a step that goes out behind the wall clock is counted (late_steps) with the
node the clock waited for (late_inputs), never held or dropped."""
import pytest
from toy_model import build

from wavefoil_twin.ros.graph.launcher import run_graph
from wavefoil_twin.sim import engine

# processes-layout graphs start their nodes as the console script does (node_forker.py)
pytestmark = pytest.mark.usefixtures('forked_nodes')

TOY = 'toy_model:build'


@pytest.mark.parametrize('layout', ['single', 'processes'])
def test_realtime_paces_to_the_wall_clock(layout, tmp_path):
    s = run_graph('', layout=layout, model=TOY, mode='realtime', duration_s=1.0, dt_s=0.01,
                  rate=2.0, bag_dir=tmp_path / 'bag', run_dir=tmp_path / 'run', max_wall_s=60)
    assert s['error'] is None, s['error']
    assert s['mode'] == 'realtime' and s['steps'] == 100
    assert 1.5 < s['real_time_factor'] < 2.3
    assert len(s['timeseries'].t_s) == 101          # every step recorded
    assert s['timeseries'].values.tobytes() == engine.run(build(), 1.0, 0.01).values.tobytes()


def test_a_slow_node_makes_late_steps_counted_against_it_not_held_inputs(tmp_path):
    """foil_fwd takes 0.02 s a step at dt 0.01 s, rate 1: the run goes at half real time, every
    step after the first few is late and the clock names foil_fwd as the node it waited for;
    no input is held, so the series is still the engine's."""
    s = run_graph('', ['toy.slow_s=0.02'], layout='processes', model=TOY, mode='realtime',
                  duration_s=0.5, dt_s=0.01, bag_dir=tmp_path / 'bag', run_dir=tmp_path / 'run',
                  max_wall_s=60)
    assert s['error'] is None, s['error']
    assert s['late_steps'] > 25 and sum(s['late_inputs'].values()) == s['late_steps']
    assert s['late_inputs']['foil_fwd'] > 0.5 * s['late_steps'], s['late_inputs']
    assert s['real_time_factor'] < 0.8
    assert len(s['timeseries'].t_s) == 51           # nothing dropped: every step is in the bag
    assert s['timeseries'].values.tobytes() == engine.run(build(), 0.5, 0.01).values.tobytes()


def test_a_realtime_run_records_the_lockstep_run(tmp_path):
    """FLEUR at 1x, a process per node: the decoded bag of the realtime run is the lockstep
    run's bit for bit, whatever steps a loaded machine made late."""
    runs = {mode: run_graph('config/fleur.yaml', layout=layout, mode=mode, duration_s=2.0,
                            dt_s=0.01, bag_dir=tmp_path / mode, run_dir=tmp_path / f'{mode}.run',
                            max_wall_s=90)
            for mode, layout in (('lockstep', 'single'), ('realtime', 'processes'))}
    for s in runs.values():
        assert s['error'] is None, s['error']
    rt, ls = runs['realtime'], runs['lockstep']
    assert rt['timeseries'].names == ls['timeseries'].names
    assert rt['timeseries'].values.shape == (201, len(ls['timeseries'].names))
    assert rt['timeseries'].values.tobytes() == ls['timeseries'].values.tobytes()
    assert rt['real_time_factor'] < 1.05                      # paced, not as fast as it can
    assert sum(rt['late_inputs'].values()) == rt['late_steps']   # each late step accounted
