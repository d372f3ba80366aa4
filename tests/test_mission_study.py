"""The circle-vs-hold station-keeping study (thesis 5.6.6): the shipped mission pair differs
only in the method and the command, and the study prints one table row per method."""
import json

import pytest

from wavefoil_twin.missions.spec import load_mission
from wavefoil_twin.missions.study import PAIR, format_table, main, study_missions


def test_the_pair_keeps_station_at_the_same_point_in_the_same_sea():
    circle, hold = (load_mission(name) for name in PAIR)
    (a,), (b,) = circle.legs, hold.legs
    assert (a.navigation.station_method, b.navigation.station_method) == ('circle', 'hold')
    assert a.navigation.waypoints_m == b.navigation.waypoints_m
    assert a.navigation.station_radius_m == b.navigation.station_radius_m
    assert a.sea_spec == b.sea_spec and a.current_spec == b.current_spec
    assert circle.vessel_cfg == hold.vessel_cfg
    assert (a.command.mode, b.command.mode) == ('propulsion', 'hybrid')
    short = study_missions(duration_s=5.0, current_m_s=0.1)
    assert [m.legs[0].duration_s for m in short] == [5.0, 5.0]
    assert [m.legs[0].current_spec['speed_m_s'] for m in short] == [0.1, 0.1]


def test_the_study_prints_a_row_per_method(capsys):
    assert main(['--duration', '6', '--json']) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r['method'] for r in rows] == ['circle', 'hold']
    circle, hold = rows
    assert circle['energy_j'] == 0.0            # circling under way: the heave is locked
    assert hold['energy_j'] > 0.0               # hold: the PTO recovers energy
    for r in rows:
        assert r['end'] == 'kept' and r['kept_s'] == pytest.approx(6.0)
        assert 0.0 <= r['mean_m'] <= r['max_m'] and r['sailed_m'] > 0.0
    table = format_table(rows).splitlines()
    assert table[0].startswith('| method | end reason | mean distance [m]') and len(table) == 4


def test_bad_study_options_exit_2_before_running(capsys):
    assert main(['--duration', '-1']) == 2
    assert '--duration must be > 0 s, got -1.0' in capsys.readouterr().err
    assert main(['--duration', '5', '--current', '20']) == 2
    assert 'legs[0].current.speed_m_s must be in [0, 10]' in capsys.readouterr().err
