"""Mission report: metric definitions on synthetic signals, summary.json, headless PNG plots."""
import json
import math

import numpy as np
import pytest

from wavefoil_twin.missions.report import format_summary, mode_time, write_report
from wavefoil_twin.missions.runner import MissionRunner
from wavefoil_twin.missions.spec import mission_from_dict
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.metrics import flapping_phase_deg, flapping_phase_series_deg
from wavefoil_twin.sim.model import build_vessel


@pytest.mark.parametrize('lag_deg', [30.0, 90.0, 200.0, 330.0])
def test_flapping_phase_is_how_far_pitch_lags_heave(lag_deg):
    """Both estimates, the reports' first harmonic and the plots' running one, give the lag."""
    t = np.arange(0.0, 60.0, 0.01)
    w = 2 * math.pi * 0.65
    heave = 0.05 * np.sin(w * t) + 0.01
    pitch = 0.3 * np.sin(w * t - math.radians(lag_deg))
    assert flapping_phase_deg(t, pitch, heave, w) == pytest.approx(lag_deg, abs=1e-6)
    running = flapping_phase_series_deg(t, pitch, heave, 10.0)
    assert np.median(running[1000:-1000]) == pytest.approx(lag_deg, abs=1.0)
    assert math.isnan(flapping_phase_deg(t, np.zeros_like(t), heave, w))
    assert flapping_phase_series_deg(t, np.zeros_like(t), heave, 10.0) is None


def test_mode_time_counts_each_interval_once():
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.5])
    modes = np.array([0, 0, 2, 2, 1], dtype=float)
    assert mode_time(t, modes) == {'propulsion': 1.0, 'recovery': 1.5, 'hybrid': 2.0}


@pytest.fixture(scope='module')
def report(tmp_path_factory):
    data = {'name': 'report-test', 'vessel': 'fleur', 'sea_transition_s': 1.0,
            'record_interval_s': 0.02, 'settle_s': 1.0,
            'legs': [{'name': 'out', 'duration_s': 4.0, 'command': {'mode': 'propulsion'},
                      'sea': {'type': 'jonswap', 'significant_height_m': 0.1,
                              'peak_period_s': 1.4, 'n_components': 40, 'seed': 1}},
                     {'name': 'charge', 'duration_s': 4.0, 'command': {'mode': 'recovery'},
                      'sea': {'type': 'regular', 'frequency_hz': 0.8, 'amplitude_m': 0.06,
                              'heading': 'following'}}]}
    strip = build_vessel(load_config('fleur')).strip
    result = MissionRunner(mission_from_dict(data), strip=strip).run()
    out = tmp_path_factory.mktemp('report')
    return result, write_report(result, out), out


def test_summary_json_has_legs_totals_and_status(report):
    result, summary, out = report
    saved = json.loads((out / 'summary.json').read_text())
    assert saved == json.loads(json.dumps(summary, default=str))
    assert saved['complete'] is True and saved['incomplete'] is False and saved['error'] is None
    assert [leg['name'] for leg in saved['legs']] == ['out', 'charge']
    for leg in saved['legs']:
        for key in ('mean_speed_m_s', 'distance_m', 'heave_amplitude_m', 'pitch_amplitude_deg',
                    'mean_power_w', 'energy_j', 'mode_time_s', 'foils', 'pto', 'sea',
                    'command'):
            assert key in leg, key
        for f in ('fwd', 'aft'):
            assert leg['foils'][f]['pitch_amplitude_deg'] > 0.0
            assert 'flapping_phase_deg' in leg['foils'][f]
            # FLEUR's foils stay within the thesis' pi/4, and each leg checks it
            assert leg['foils'][f]['large_pitch_fraction'] == 0.0
            assert leg['validity']['foil_pitch'][f]['ok']
            assert {'mean_power_w', 'energy_j'} <= set(leg['pto'][f])
    tot = saved['totals']
    assert tot['sim_time_s'] == pytest.approx(8.0)
    assert tot['energy_j'] == pytest.approx(sum(leg['energy_j'] for leg in saved['legs']))
    assert tot['distance_m'] == pytest.approx(sum(leg['distance_m'] for leg in saved['legs']))
    assert sum(tot['mode_time_s'].values()) == pytest.approx(8.0)
    assert saved['legs'][1]['mode_time_s']['recovery'] == pytest.approx(4.0)
    # the record interval (0.02 s) does not change the exact per-leg energy
    e = result.timeseries['pto.fwd.energy_j']
    assert saved['legs'][1]['pto']['fwd']['energy_j'] == pytest.approx(e[-1] - e[200])
    assert 'report-test' in format_summary(saved)


def test_plots_are_written_headless_and_have_content(report):
    from matplotlib.image import imread
    _, summary, out = report
    for name in ('speed', 'motions', 'foils', 'power', 'waves', 'overview'):
        path = out / f'{name}.png'
        assert summary['files'][f'plot_{name}'] == str(path)
        img = imread(path)
        assert img.shape[0] > 300 and img.shape[1] > 800
        assert img[..., :3].std() > 0.05                       # not a blank canvas
    rows = (out / 'timeseries.csv').read_text().splitlines()
    assert rows[0].startswith('t_s,') and len(rows) == 1 + 401  # t = 0 and every 0.02 s


@pytest.mark.parametrize('target, settled, expected', [
    (None, 0.30, ''),
    (0.37, 0.39, ''),                                   # within 10 %
    (0.0, 0.015, ''),                                   # within the 0.02 m/s floor
    (0.0, 0.272, 'setpoint 0.000 m/s NOT reached (+0.272 m/s'),
    (0.40, 0.30, 'setpoint 0.400 m/s NOT reached (-0.100 m/s)'),
])
def test_a_missed_speed_setpoint_is_said(target, settled, expected):
    from wavefoil_twin.missions.report import setpoint_note
    command = {'mode': 'hybrid'} if target is None else {'mode': 'hybrid',
                                                          'speed_setpoint_m_s': target}
    note = setpoint_note({'command': command, 'mean_speed_settled_m_s': settled})
    assert (expected in note) if expected else note == ''


def test_the_speed_panels_running_mean_is_the_mean_of_the_surge_speed():
    """A hull sailing home (x falling) at U = 0.3 m/s: the running mean is 0.3 m/s, not the
    rate of x, which is negative."""
    from matplotlib.figure import Figure

    from wavefoil_twin.core.signals import CONTROL, HULL
    from wavefoil_twin.missions import plots
    from wavefoil_twin.sim.engine import TimeSeries
    t = np.arange(0.0, 60.0, 0.1)
    u = 0.3 + 0.1 * np.sin(2.0 * np.pi * t)                 # a whole period per second
    names = [HULL.surge_speed_m_s, HULL.x_m, CONTROL.speed_setpoint_m_s]
    values = np.column_stack([u, -0.3 * t, np.full(t.size, np.nan)])
    data = plots._Data(ts=TimeSeries(names, t, values), t=t, sl=slice(None), window_s=10.0,
                       foils=())
    ax = Figure().subplots()
    plots._speed(ax, data)
    mean = next(ln for ln in ax.get_lines() if 'running mean' in ln.get_label())
    assert np.asarray(mean.get_ydata())[t >= 10.0] == pytest.approx(0.3, abs=1e-3)
