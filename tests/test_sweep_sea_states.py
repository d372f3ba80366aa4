"""The shipped sea-state sweep of the 5 m AutoNaut and its speed-vs-Hs plot.

The grid is checked as shipped (realisable (Hs, Tp) pairs zipped, crossed with three relative
headings); a real 4-case cut of it (2 zipped Hs x 1 Tp x 2 headings, head and beam, 40 s of sea
time each) runs on a 2-worker LocalCluster, and the plot of that result is drawn with the
shipped plot specs: one panel per heading, one line per Tp, the published band as guides.
"""
import math
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import yaml

from wavefoil_twin.cli.main import main
from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.sim.validity import irregular_steepness_limit
from wavefoil_twin.sweeps.grid import expand_grid
from wavefoil_twin.sweeps.plot import check_spec, figure, load_result
from wavefoil_twin.sweeps.runner import run_sweep
from wavefoil_twin.sweeps.spec import find_sweep, load_sweep

# Speed band of AutoNaut-class wave-propelled vessels: the maker's quoted 1-3 knots (README, "At
# sea scale", names the source), in m/s.
KNOT_M_S = 1852.0 / 3600.0
AUTONAUT_SPEED_BAND_M_S = (1.0 * KNOT_M_S, 3.0 * KNOT_M_S)
# Speed over ground a 5 m AutoNaut logged at sea, per significant-wave-height bin: NTNU's public
# logs (GitHub akselheg/MasterThesis_AutoNaut, commit 475e91b, 2021: Mausund July 2020 and
# Frohavet March 2021, 326 windows of 20 min, Hs from the hull's heave sensor, Tz 3-6 s, i.e.
# Tp about 4-8 s, headings mixed). Per bin the p10-p90 of the windows' mean speed (0.21-0.79,
# 0.33-0.76, 0.51-0.74, 0.50-0.84 m/s for Hs 0.25-0.75, 0.75-1.5, 1.5-2.0, 2.0-3.0 m),
# widened by 0.1 m/s for the tidal current in a speed over ground (README, "At sea scale").
MEASURED_BAND_M_S = {0.5: (0.10, 0.90), 1.0: (0.25, 0.90), 1.75: (0.40, 0.85),
                     2.5: (0.40, 0.95)}

HS_M = [0.25, 0.5]
TP_S = 5.0
HEADING = 'waves.relative_heading_deg'
HEADINGS_DEG = [180.0, 90.0, 0.0]             # head, beam, following
CUT_HEADINGS_DEG = [180.0, 90.0]
G_M_S2 = 9.81


def shipped() -> dict:
    return yaml.safe_load(find_sweep('sea_states_5m').read_text())


def steepness(hs_m: float, tp_s: float) -> float:
    """Significant steepness S_p = 2 pi Hs / (g Tp^2), as sim/validity.py computes it."""
    return 2.0 * math.pi * hs_m / (G_M_S2 * tp_s ** 2)


def test_shipped_grid_covers_the_issue_range_on_the_published_vessel():
    sweep = load_sweep('sea_states_5m')
    values = {p.key: list(p.values) for p in sweep.parameters}
    hs, tp = values['waves.significant_height_m'], values['waves.peak_period_s']
    assert (min(hs), max(hs), min(tp), max(tp)) == (0.25, 2.5, 3.0, 10.0)
    assert values[HEADING] == HEADINGS_DEG
    assert sweep.fixed['hull.horizontal_plane'] == 'held'           # beam seas: heading held
    cases = expand_grid(sweep.parameters, sweep.groups)
    assert len(cases) == 51                                 # the count the file's header states
    assert Path(sweep.base).name == 'autonaut.yaml'
    assert sweep.fixed['waves.type'] == 'jonswap'
    for c in cases:
        settle, duration = c['simulation.settle_s'], c['simulation.duration_s']
        assert settle < duration / 2
        # the averaging window: at least 450 peak periods (the header's wave-group argument)
        assert duration - settle >= 450.0 * c['waves.peak_period_s']


def test_shipped_grid_leaves_out_exactly_the_seas_beyond_breaking():
    sweep = load_sweep('sea_states_5m')
    pairs = {(c['waves.significant_height_m'], c['waves.peak_period_s'])
             for c in expand_grid(sweep.parameters, sweep.groups)}
    crossed = {(h, t) for h in (0.25, 0.5, 1.0, 1.75, 2.5) for t in (3.0, 5.0, 7.0, 10.0)}
    beyond = {(h, t) for h, t in crossed if steepness(h, t) > irregular_steepness_limit(t)}
    assert beyond == {(1.0, 3.0), (1.75, 3.0), (2.5, 3.0)}
    assert pairs == crossed - beyond


def test_speed_plot_marks_the_published_band():
    speed = next(p for p in shipped()['plots'] if p['name'] == 'speed_vs_hs')
    assert speed['marks']['y'] == pytest.approx(AUTONAUT_SPEED_BAND_M_S, abs=5e-4)
    bands = speed['bands']
    assert dict(zip(bands['x'], zip(bands['low'], bands['high']))) == MEASURED_BAND_M_S


@pytest.mark.parametrize('bands, words', [
    ({'x': [1.0], 'low': [0.5]}, 'bands takes x, low, high'),
    ({'x': [1.0, 2.0], 'low': [0.1], 'high': [0.9]}, 'equal-length'),
    ({'x': [1.0], 'low': [0.9], 'high': [0.1]}, 'low <= high'),
    ({'x': [1.0], 'low': ['a'], 'high': [0.9]}, 'lists of numbers'),
    ({'x': [1.0], 'low': [0.1], 'high': [0.9], 'colour': 'red'}, 'got')])
def test_a_bad_band_is_refused_with_its_form(bands, words):
    data = {'waves.significant_height_m': [1.0], 'mean_speed_m_s': [0.5]}
    spec = {'x': 'waves.significant_height_m', 'y': 'mean_speed_m_s', 'bands': bands}
    with pytest.raises(TwinConfigError, match=words):
        check_spec(spec, data, 'speed_vs_hs')


@pytest.fixture(scope='module')
def small_sweep(tmp_path_factory):
    root = tmp_path_factory.mktemp('sea_states')
    raw = shipped()
    raw.update(name='sea_states_ci', base=str(Path(find_sweep('sea_states_5m')).parent
                                               / raw['base']),
               run={**raw['run'], 'duration_s': 40.0, 'settle_s': 20.0},
               parameters={'waves.significant_height_m': HS_M,
                           'waves.peak_period_s': [TP_S] * len(HS_M),
                           HEADING: CUT_HEADINGS_DEG},
               zip=[['waves.significant_height_m', 'waves.peak_period_s']])
    raw['set'] = {**raw['set'], 'waves.ramp_periods': 2}
    path = root / 'sea_states_ci.yaml'
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    out = root / 'out'
    stats = run_sweep(load_sweep(path), out_dir=out, workers=2, progress=False)
    return out, stats


def test_plot_command_writes_the_shipped_plots(small_sweep, tmp_path, capsys):
    out, stats = small_sweep
    assert (stats['cases'], stats['ran'], stats['failed']) == (4, 4, 0)
    assert main(['plot', str(out), '--out', str(tmp_path)]) == 0
    written = sorted(p.name for p in tmp_path.glob('*.png'))
    assert written == ['drift_vs_hs.png', 'speed_vs_hs.png']
    assert all((tmp_path / f).stat().st_size > 10_000 for f in written)


def test_speed_plot_has_a_panel_per_heading_and_a_line_per_tp(small_sweep):
    out, _ = small_sweep
    data, meta = load_result(out)
    raw = next(p for p in meta['sweep']['plots'] if p['name'] == 'speed_vs_hs')
    fig = figure(check_spec(raw, data, 'speed_vs_hs'), data, meta)
    rows = pq.read_table(out / 'results.parquet').to_pylist()
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in panels] == ['β = 90 deg', 'β = 180 deg']
    for ax in panels:
        assert ax.get_xlabel() == 'significant wave height [m]'
        assert ax.get_ylabel() == 'mean forward speed [m/s]'
        lines = [ln for ln in ax.get_lines() if ln.get_linestyle() == '-']
        assert [ln.get_label() for ln in lines] == [f'Tp = {TP_S:g} s']
        want = sorted((r['waves.significant_height_m'], r['mean_speed_m_s']) for r in rows
                      if f"β = {r[HEADING]:g} deg" == ax.get_title())
        assert list(lines[0].get_xdata()) == [w[0] for w in want] == HS_M
        assert list(lines[0].get_ydata()) == pytest.approx([w[1] for w in want])
        guides = sorted(ln.get_ydata()[0] for ln in ax.get_lines()
                        if ln.get_linestyle() == '--')
        assert guides == pytest.approx(AUTONAUT_SPEED_BAND_M_S, abs=5e-4)
        # the measured band: one grey bar per Hs bin, from its low to its high speed
        bars = [c for c in ax.collections if c.get_label() == 'logged at sea (Tp 4-8 s)']
        assert len(bars) == 1
        segments = sorted((seg[0][0], seg[0][1], seg[1][1]) for seg in bars[0].get_segments())
        want = [(h, *MEASURED_BAND_M_S[h]) for h in sorted(MEASURED_BAND_M_S)]
        assert [v for seg in segments for v in seg] == pytest.approx(
            [v for seg in want for v in seg])


def test_the_readme_table_is_what_the_shipped_result_prints(capsys):
    """README "At sea scale": the grid's table comes from docs/results/sea_states_5m through
    scripts/sea_states_table.py, marks read from the result's own band."""
    import importlib.util
    root = Path(__file__).resolve().parents[1]
    spec = importlib.util.spec_from_file_location('sea_states_table',
                                                  root / 'scripts' / 'sea_states_table.py')
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    result = root / 'docs' / 'results' / 'sea_states_5m'
    assert script.measured_band(result) == MEASURED_BAND_M_S
    assert script.main([str(result)]) == 0
    printed = [line for line in capsys.readouterr().out.splitlines() if line]
    readme = (root / 'README.md').read_text()
    assert len(printed) == 2 + 17 + 1                     # header, rule, 17 seas, the count
    for line in printed:
        assert line in readme
