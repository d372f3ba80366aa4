"""Airy waves (thesis eq. 3.1, 3.28-3.30, 3.62): dispersion, continuity, surface kinematics."""
import math

import numpy as np
import pytest

from wavefoil_twin.core.waves import G_M_S2, SeaState, deep_water_wavenumber, encounter_frequency
from wavefoil_twin.errors import TwinConfigError


@pytest.mark.parametrize('period_s', [1.0, 1.54, 4.0, 8.0])
def test_deep_water_dispersion(period_s):
    omega = 2 * math.pi / period_s
    k = deep_water_wavenumber(omega)
    assert omega ** 2 == pytest.approx(G_M_S2 * k, rel=1e-12)


@pytest.mark.parametrize('heading', ['head', 'following'])
@pytest.mark.parametrize('x, z, t', [(0.3, -0.25, 7.1), (-1.2, -0.1, 3.3), (2.0, -0.6, 12.0)])
def test_orbital_flow_is_divergence_free_and_matches_the_surface(heading, x, z, t):
    sea = SeaState.regular(amplitude_m=0.06, frequency_hz=0.65, heading=heading,
                           ramp_periods=0.0)
    h = 1e-5
    du_dx = (sea.orbital(x + h, z, t)[0] - sea.orbital(x - h, z, t)[0]) / (2 * h)
    dw_dz = (sea.orbital(x, z + h, t)[1] - sea.orbital(x, z - h, t)[1]) / (2 * h)
    assert du_dx + dw_dz == pytest.approx(0.0, abs=1e-7)
    # kinematic surface condition: w(z=0) = d zeta / dt, and the accelerations are d/dt
    dzeta_dt = (sea.elevation(x, t + h) - sea.elevation(x, t - h)) / (2 * h)
    u, w, du, dw = sea.orbital(x, 0.0, t)
    assert w == pytest.approx(dzeta_dt, rel=1e-6, abs=1e-9)
    u2, w2 = sea.orbital(x, z, t + h)[:2]
    u1, w1 = sea.orbital(x, z, t - h)[:2]
    assert sea.orbital(x, z, t)[2] == pytest.approx((u2 - u1) / (2 * h), rel=1e-6, abs=1e-9)
    assert sea.orbital(x, z, t)[3] == pytest.approx((w2 - w1) / (2 * h), rel=1e-6, abs=1e-9)


@pytest.mark.parametrize('sea', [
    SeaState.regular(amplitude_m=0.06, frequency_hz=0.65, heading='head', ramp_periods=0.0),
    SeaState.regular(amplitude_m=0.06, frequency_hz=0.8, heading='following', ramp_periods=0.0),
    SeaState.jonswap(hs_m=0.2, tp_s=1.5, n_components=20, seed=5, ramp_s=0.0)],
    ids=['head', 'following', 'jonswap'])
@pytest.mark.parametrize('speed', [0.0, 0.4, 1.5])
def test_orbital_accelerations_follow_a_point_under_way(sea, speed):
    """The rate of change a foil moving at U sees (v_f' of eq. 3.37): d/dt of the flow sampled
    at x0 + U t."""
    x0, z, t, h = 0.7, -0.25, 6.3, 1e-5
    ahead = sea.orbital(x0 + speed * (t + h), z, t + h)
    behind = sea.orbital(x0 + speed * (t - h), z, t - h)
    _, _, du, dw = sea.orbital(x0 + speed * t, z, t, speed)
    assert du == pytest.approx((ahead[0] - behind[0]) / (2 * h), rel=1e-6, abs=1e-8)
    assert dw == pytest.approx((ahead[1] - behind[1]) / (2 * h), rel=1e-6, abs=1e-8)


def test_horizontal_orbital_velocity_points_along_propagation_under_a_crest():
    for heading, sign in (('head', -1.0), ('following', 1.0)):
        sea = SeaState.regular(amplitude_m=0.1, frequency_hz=0.5, heading=heading,
                               ramp_periods=0.0)
        k = sea.wavenumbers_rad_m[0]
        x_crest = (math.pi / 2) / k                          # sin(k x) = 1 at t = 0
        assert sea.elevation(x_crest, 0.0) == pytest.approx(0.1)
        u = sea.orbital(x_crest, 0.0, 0.0)[0]
        assert u == pytest.approx(sign * 0.1 * sea.omegas_rad_s[0])     # u0 = zeta0 omega


def test_orbital_amplitude_decays_with_depth_eq_3_28():
    sea = SeaState.regular(amplitude_m=0.06, frequency_hz=0.65, ramp_periods=0.0)
    k, om = sea.wavenumbers_rad_m[0], sea.omegas_rad_s[0]
    speeds = [math.hypot(*sea.orbital(0.4, -0.25, t)[:2]) for t in np.linspace(0, 2, 7)]
    assert speeds == pytest.approx([0.06 * om * math.exp(-k * 0.25)] * 7, rel=1e-12)


@pytest.mark.parametrize('heading, expected', [('head', lambda w, k, U: w + k * U),
                                               ('following', lambda w, k, U: abs(w - k * U))])
def test_encounter_frequency_eq_3_62(heading, expected):
    w = 2 * math.pi * 0.65
    k = w * w / G_M_S2
    for U in (0.0, 0.3, 0.62, 3.0):
        assert encounter_frequency(w, k, U, heading) == pytest.approx(expected(w, k, U))
        sea = SeaState.regular(amplitude_m=0.06, frequency_hz=0.65, heading=heading)
        assert abs(sea.phase_rates(U)[0]) == pytest.approx(expected(w, k, U))


def test_encounter_phase_tracks_a_moving_vessel():
    """The phase at x_B(t) = U t advances at omega_e (eq. 3.63-3.64)."""
    sea = SeaState.regular(amplitude_m=0.06, frequency_hz=0.65, heading='head')
    U = 0.5
    d = sea.phases(U * 10.0, 10.0)[0] - sea.phases(0.0, 0.0)[0]
    assert d == pytest.approx(encounter_frequency(sea.omegas_rad_s[0],
                                                  sea.wavenumbers_rad_m[0], U, 'head') * 10)


def test_ramp_rises_smoothly_to_one():
    sea = SeaState.regular(amplitude_m=0.06, frequency_hz=0.5, ramp_periods=5.0)
    assert sea.ramp_s == pytest.approx(10.0)
    assert sea.ramp(0.0) == 0.0 and sea.ramp(5.0) == pytest.approx(0.5)
    assert sea.ramp(10.0) == 1.0 and sea.ramp(30.0) == 1.0


@pytest.mark.parametrize('kwargs, match', [
    ({'frequency_hz': 0.0}, 'waves.frequency_hz must be > 0, got 0.0'),
    ({'amplitude_m': -0.1}, 'waves.amplitude_m must be >= 0, got -0.1'),
    ({'heading': 'beam'}, "waves.heading must be one of .*got 'beam'"),
])
def test_bad_sea_state_is_rejected(kwargs, match):
    args = {'amplitude_m': 0.06, 'frequency_hz': 0.65, 'heading': 'head', **kwargs}
    with pytest.raises(TwinConfigError, match=match):
        SeaState.regular(**args)
