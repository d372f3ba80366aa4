"""The model's validity checks (sim/validity.py): published limits, identities, and runs that
say where they leave the range."""
import math

import numpy as np
import pytest

from wavefoil_twin.sim import validity
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.runs import simulate

G = 9.81


@pytest.mark.parametrize('tp_s, limit', [
    # DNV-RP-C205 (2010) 3.5.5.4: S_p = 1/15 for Tp <= 8 s, 1/25 for Tp >= 15 s
    (3.0, 1 / 15), (8.0, 1 / 15), (11.5, 0.5 * (1 / 15 + 1 / 25)), (15.0, 1 / 25),
    (20.0, 1 / 25)])
def test_irregular_steepness_limit_is_dnv_rp_c205(tp_s, limit):
    assert validity.irregular_steepness_limit(tp_s) == pytest.approx(limit, rel=1e-12)


@pytest.mark.parametrize('sea', [
    {'type': 'regular', 'frequency_hz': 0.65, 'amplitude_m': 0.06},
    {'type': 'jonswap', 'significant_height_m': 0.8, 'peak_period_s': 6.5}])
def test_celerity_and_steepness_obey_the_dispersion_relation(sea):
    """Deep water: c = omega / k with k = omega^2 / g; steepness = H / lambda."""
    s = validity.sea_figures(sea, G)
    omega = 2.0 * math.pi / s['period_s']
    k = omega * omega / G
    assert s['celerity_m_s'] == pytest.approx(omega / k, rel=1e-12)
    height = 2 * sea['amplitude_m'] if sea['type'] == 'regular' \
        else sea['significant_height_m']
    assert s['steepness'] == pytest.approx(height * k / (2.0 * math.pi), rel=1e-12)


def _assess(speed, *, heading='following', force=100.0, emerged=0.0, tp=6.5, hs=0.8,
            pitched=0.0):
    return validity.assess(
        mean_speed_m_s=speed, length_m=5.0, g_m_s2=G,
        sea={'type': 'jonswap', 'significant_height_m': hs, 'peak_period_s': tp,
             'heading': heading},
        surge_force_amplitude_n=force, resistance_n=lambda u: 10.0 * u * u,
        emerged_fractions={'fwd': emerged, 'aft': 0.0},
        large_pitch_fractions={'fwd': pitched, 'aft': 0.0})


def test_a_run_inside_every_range_lists_nothing():
    v = _assess(0.5)
    assert v['outside'] == []
    assert v['froude_number']['value'] == pytest.approx(0.5 / math.sqrt(G * 5.0))


@pytest.mark.parametrize('kwargs, words', [
    ({'speed': 3.0}, 'Froude number 0.43 above 0.4'),
    ({'speed': 0.5, 'hs': 2.5, 'tp': 3.0}, 'wave steepness 0.178 above 0.067'),
    ({'speed': 0.5, 'emerged': 0.05}, 'foil fwd out of the water 5.0 %'),
    ({'speed': 0.5, 'pitched': 0.05}, 'foil fwd pitched beyond 45 deg 5.0 % of the time '
                                      '(thesis 3.3.2: theta < pi/4'),
    ({'speed': 0.5, 'tp': 3.0, 'force': 300.0}, 'surf-riding possible')])
def test_each_check_names_its_figure(kwargs, words):
    v = _assess(kwargs.pop('speed'), **kwargs)
    assert len(v['outside']) == 1
    assert words in v['outside'][0]


def test_surf_riding_needs_the_surge_force_to_hold_the_hull_at_the_wave_speed():
    """Grim's equilibrium: possible where F_x >= R(c); never in head seas."""
    c = G * 6.5 / (2.0 * math.pi)
    r_c = 10.0 * c * c
    assert _assess(0.5, force=r_c * 1.01)['surf_riding']['possible']
    assert not _assess(0.5, force=r_c * 0.99)['surf_riding']['possible']
    assert not _assess(0.5, heading='head', force=1e9)['surf_riding']['possible']
    # IMO MSC.1/Circ.1228 4.2.1: 1.8 sqrt(L) knots, L = 5 m -> 4.02 kn
    sr = _assess(0.5)['surf_riding']
    assert sr['imo_threshold_m_s'] == pytest.approx(1.8 * math.sqrt(5.0) * 1852 / 3600)


@pytest.mark.parametrize('fraction, ok', [(0.01, True), (0.0101, False)])
def test_a_foil_may_pitch_beyond_the_small_pitch_limit_one_percent_of_the_time(fraction, ok):
    """Thesis 3.3.2, criterion 2: theta < pi/4; as for emergence, 1 % of the time is let
    through (an irregular sea's rare large pitch)."""
    assert validity.SMALL_PITCH_MAX_RAD == math.pi / 4.0
    assert _assess(0.5, pitched=fraction)['foil_pitch']['fwd']['ok'] is ok


def test_the_tank_run_is_inside_the_range():
    _, summary = simulate(load_config('fleur', ['simulation.duration_s=30',
                                                'simulation.settle_s=15']))
    v = summary['validity']
    assert v['outside'] == []
    assert v['froude_number']['value'] == pytest.approx(
        summary['mean_speed_m_s'] / math.sqrt(G * 2.27), rel=1e-3)
    assert v['surf_riding']['note'] == 'no surf-riding: the waves do not come from astern'
    assert {f: c['value'] for f, c in v['foil_pitch'].items()} == {'fwd': 0.0, 'aft': 0.0}


def test_surf_riding_is_checked_in_following_seas_given_by_a_relative_heading():
    """mu = 20 deg (waves from astern, as a relative heading): the surf-riding check runs as
    for waves.heading: following."""
    from wavefoil_twin.sim.config import load_config
    from wavefoil_twin.sim.runs import simulate
    _, s = simulate(load_config('fleur', ['waves.relative_heading_deg=20',
                                          'simulation.duration_s=12']))
    note = s['validity']['surf_riding']['note']
    assert note != 'no surf-riding: the waves do not come from astern'


def _assess_surging(speed, hs, tp, forces, resistances, speeds):
    """``assess`` in a following sea with a 100 N significant surge force and the surging
    figures of the given samples (omega_e 1 rad/s over a 1000 s window)."""
    return validity.assess(
        mean_speed_m_s=speed, length_m=5.0, g_m_s2=G,
        sea={'type': 'jonswap', 'significant_height_m': hs, 'peak_period_s': tp,
             'heading': 'following'},
        surge_force_amplitude_n=100.0, resistance_n=lambda u: 10.0 * u * u,
        emerged_fractions={},
        surging=validity.surging_figures(forces, resistances, speeds, 5.0, G,
                                         encounter_frequency_rad_s=1.0, window_s=1000.0))


def test_surging_names_the_mean_wave_force_and_the_speed_peaks():
    v = _assess_surging(1.2, 1.0, 5.0, [-2.0, 10.0], [15.0, 17.0], [1.0, 3.0])
    assert v['surging']['value'] == pytest.approx(4.0 / 16.0)
    assert v['speed_peaks']['value'] == pytest.approx(0.5)    # 3 m/s > 0.4 sqrt(g 5 m)
    assert v['speed_peaks']['peak_froude'] == pytest.approx(3.0 / math.sqrt(G * 5.0))
    assert v['outside'] == [
        'surging: the mean wave surge force 4.0 N is 25 % of the mean resistance 16.0 N '
        '(limit 10 %; second-order, linear wave loads: zero mean at steady speed '
        '(Spyrou 1996))',
        'surge speed above Fn 0.4 50.0 % of the time (peak 3.00 m/s, Fn 0.43)']


@pytest.mark.parametrize('mean_force_n, counted', [(0.19, False), (0.21, True)])
def test_a_mean_wave_force_within_a_windows_residue_is_not_counted(mean_force_n, counted):
    """Near a standstill the resistance is near zero and any share is large: the mean counts
    only beyond what a window of T = 1000 s leaves of a zero-mean force of significant
    amplitude F_s = 100 N at omega_e = 1 rad/s: F_s T_e / (pi T) = 0.2 N."""
    v = _assess_surging(0.05, 0.25, 10.0, [mean_force_n] * 2, [0.02] * 2, [0.05] * 2)
    assert v['surging']['value'] > 5.0           # the share alone would fail
    assert v['surging']['residue_n'] == pytest.approx(100.0 * 2.0 * math.pi / (math.pi * 1000))
    assert v['surging']['ok'] is not counted


# the 5 m AutoNaut in a following JONSWAP sea, heading held (config/sweeps/sea_states_5m.yaml)
SEA_5M = ['hull.horizontal_plane=held', 'waves.type=jonswap', 'waves.significant_height_m=1.0',
          'waves.peak_period_s=5.0', 'waves.relative_heading_deg=0', 'waves.n_components=150',
          'waves.seed=18', 'simulation.dt_s=0.02', 'simulation.duration_s=400',
          'simulation.settle_s=100']


def test_the_linear_wave_force_has_no_mean_at_steady_speed():
    """Towed at constant speed the hull samples each component's first-order surge force at a
    uniform phase rate: over 300 s its mean is only the window's residue of a force whose
    spectrum lies at the encounter frequencies (3 % of the resistance here), well inside the
    10 % limit the free-running hull exceeds below."""
    _, s = simulate(load_config('autonaut', SEA_5M + ['hull.surge=towed',
                                                      'hull.towed_speed_m_s=1.2']))
    c = s['validity']['surging']
    assert c['ok'] and c['value'] < 0.05
    assert s['validity']['speed_peaks']['value'] == 0.0


def test_free_surging_in_following_seas_leaves_the_range():
    """Free in surge the light hull surges with the wave force and rides the fronts: the
    force's mean becomes a noticeable part of the resistance, and the summary says so."""
    _, s = simulate(load_config('autonaut', SEA_5M))
    c = s['validity']['surging']
    assert not c['ok'] and c['mean_wave_surge_force_n'] > 0.0
    assert any(line.startswith('surging: the mean wave surge force')
               for line in s['validity']['outside'])


def test_steep_head_seas_pitch_the_foils_beyond_the_thesis_limit():
    """Hs 2.5 m, Tp 5 s head seas (the sea-state grid's steepest, foil pitch significant
    amplitudes about 50-80 deg there): the foils swing beyond pi/4 for more than 1 % of the
    time, the fraction is the settled samples' count, and the summary says so."""
    from wavefoil_twin.sim.metrics import settled
    cfg = load_config('autonaut', SEA_5M[:2] + [
        'waves.significant_height_m=2.5', 'waves.peak_period_s=5.0',
        'waves.relative_heading_deg=180', 'waves.n_components=150', 'waves.seed=18',
        'simulation.dt_s=0.02', 'simulation.duration_s=160', 'simulation.settle_s=60'])
    ts, s = simulate(cfg)
    sel = settled(ts.t_s, 60.0)
    for foil in ('fwd', 'aft'):
        expected = float(np.mean(np.abs(ts[f'foil.{foil}.pitch_rad'][sel]) > math.pi / 4))
        assert s['foils'][foil]['large_pitch_fraction'] == expected
        assert s['validity']['foil_pitch'][foil]['value'] == expected
    assert s['validity']['foil_pitch']['fwd']['value'] > 0.01
    assert any(line.startswith('foil fwd pitched beyond 45 deg')
               for line in s['validity']['outside'])
