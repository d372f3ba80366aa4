"""The benchmarks run and report their figures (their goals are checked by people, not here)."""
import io
from pathlib import Path

import pytest

from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.ros.graph.launcher import bench_graph
from wavefoil_twin.sim.bench import bench_engine, bench_engine_against

# processes-layout graphs start their nodes as the console script does (node_forker.py)
pytestmark = pytest.mark.usefixtures('forked_nodes')

ROOT = Path(__file__).resolve().parents[1]


def test_engine_bench_reports_the_real_time_factor(capsys):
    result = bench_engine(duration_s=1.0, repeats=1)
    assert result['real_time_factor'] > 0.0
    assert 'goal 60x' in capsys.readouterr().out


def test_graph_bench_reports_both_layouts():
    out = io.StringIO()
    result = bench_graph(duration_s=0.5, repeats=1, out=out)
    for layout in ('single', 'processes'):
        assert result[layout]['error'] is None
        assert result[layout]['real_time_factor'] > 0.0
        assert result[layout]['recorder_bytes_per_sim_s'] > 0.0
    assert 'goal 10x' in out.getvalue() and 'goal 1.5x' in out.getvalue()


def test_engine_bench_against_a_baseline_checkout_alternates_fresh_interpreters(capsys):
    """The tree against itself: both sides run the same engine, the ratio is their noise."""
    result = bench_engine_against(str(ROOT), duration_s=0.5, rounds=1)
    for mode in ('propulsion', 'recovery'):
        assert result[mode]['wall_s'] > 0.0 and result[mode]['baseline_wall_s'] > 0.0
        assert result[mode]['speed_ratio'] == pytest.approx(
            result[mode]['baseline_wall_s'] / result[mode]['wall_s'])
    assert 'speed ratio' in capsys.readouterr().out


def test_engine_bench_refuses_a_baseline_that_is_not_a_checkout(tmp_path):
    with pytest.raises(TwinConfigError, match=r'--baseline .*not a wavefoil_twin checkout'):
        bench_engine_against(str(tmp_path), duration_s=0.5, rounds=1)
