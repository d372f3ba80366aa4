"""The compiled horizontal-plane step of the hull (core/plane_kernel.py) and the irregular sea's
flow (core/sea_kernel.py): identities with the code they stand beside.

- With nothing forcing the horizontal plane the plane kernel's step is the at-rest kernel's
  (core/hull_kernel.py), double for double: the vertical plane is one set of expressions.
- A crossfade is the half-cosine blend of the two seas' forces, the old sea's before it starts
  and the new one's after it ends.
- The lateral flow at the struts and the rudder is SeaState.kinematics' own.
- The wind's loads are core/windage.py's.
- The irregular sea's sums agree with numpy's dot products of the same terms (eq. 3.28-3.30)
  to round-off.
- The hull steps a manoeuvre (rudder, wind, a change of current, a crossfade between oblique
  seas) as the interpreted right-hand side did before the kernel: ``data/hull_manoeuvre.npz``
  was recorded at 546b16b with ``PYTHONPATH=<546b16b checkout> python
  tests/hull_manoeuvre.py``. This machine gives the same doubles; the comparison allows 1e-12
  of each signal's largest value for another libm.
"""

import math

import numpy as np
import pytest
from hull_manoeuvre import GOLDEN, MANOEUVRES, manoeuvre, manoeuvre_names

from wavefoil_twin.core import hull_kernel, plane_kernel
from wavefoil_twin.core.waves import SeaState, crossfade_weight, jonswap_spectrum
from wavefoil_twin.core.windage import WindageParams, wind_loads
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_vessel

OBLIQUE = ['waves.relative_heading_deg=135', 'rudder.angle_deg=10']


def _hull(sets):
    steppers = build_vessel(load_config('autonaut5m', sets)).steppers
    return next(s for s in steppers if s.name == 'hull')


def _held(hull, speed_m_s=0.8):
    """A hold of the hull at speed (no foils: their inputs all zero): (held, free struts)."""
    hull.y[1] = speed_m_s
    held, n = hull_kernel.hold_step(0.0, np.zeros(len(hull.input_signals)), hull._args)
    return held, hull._strut_buf[:n]


def _plane_step(hull, forced=False):
    """plane_kernel's ``step`` of a step without drift, lateral flow or crossfade."""
    step = np.zeros(plane_kernel.N_STEP)
    hull_kernel.fill_plane_step(step, hull.delta, 0.0, 0.0, forced, False, hull._args)
    return step


@pytest.mark.parametrize('speed_m_s', [0.0, 0.4, 1.1])
def test_the_plane_at_rest_steps_as_the_vertical_kernel(speed_m_s):
    hull = _hull(['waves.heading=head'])
    held, struts = _held(hull, speed_m_s)
    y = (0.0, speed_m_s, 0.01, -0.02, 0.003, 0.01, 0.0, 0.0, float(hull.y[8]), 0.0)
    sea = hull.sea
    rest = hull_kernel.advance(held, sea.kernel_sea, sea.kernel_components,
                               hull._phasor_rows, struts, y, 2.0, 0.005, 3, 2.015)
    seas = (sea.kernel_sea, sea.kernel_components, hull._phasor_rows) * 2
    moving = plane_kernel.advance(held, seas, struts, hull._man, hull._surf,
                                  *hull._cross_tables, _plane_step(hull), hull._no_flow, y,
                                  2.0, 0.005, 3, 2.015)
    assert moving == rest
    assert moving[0][7] == 0.0 and moving[0][9] == 0.0       # no sway, no yaw rate


@pytest.mark.parametrize('rudder_deg', [10.0, -10.0])
def test_a_rudder_turns_the_plane_kernels_vessel(rudder_deg):
    hull = _hull(['waves.heading=head'])
    hull.delta = math.radians(rudder_deg)
    held, struts = _held(hull)
    seas = (hull.sea.kernel_sea, hull.sea.kernel_components, hull._phasor_rows) * 2
    y = (0.0, 0.8, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, float(hull.y[8]), 0.0)
    _, d, _ = plane_kernel.advance(held, seas, struts, hull._man, hull._surf,
                                   *hull._cross_tables, _plane_step(hull, forced=True),
                                   hull._no_flow, y, 10.0, 0.015, 1, 10.015)
    # delta > 0 (trailing edge to port) with the rudder aft: the bow turns to port, r' > 0;
    # the rudder's lift pushes the stern to starboard, v' < 0
    assert math.copysign(1.0, d[9]) == math.copysign(1.0, rudder_deg)
    assert math.copysign(1.0, d[7]) == -math.copysign(1.0, rudder_deg)


@pytest.mark.parametrize('t_s', [9.0, 10.0, 10.7, 12.0, 13.5])
def test_a_crossfade_blends_the_two_seas_forces(t_s):
    hull = _hull(OBLIQUE)
    _held(hull)
    new = (hull.sea.kernel_sea, hull.sea.kernel_components, hull._phasor_out)
    old_sea = SeaState.regular(amplitude_m=0.2, frequency_hz=0.3, heading='head',
                               axis_rad=0.4)
    old = hull._kernel_sea(old_sea, hull._phasors(hull.excitation, 0.8))
    step = _plane_step(hull, forced=True)
    step[plane_kernel.FADE:] = (1.0, 10.0, 3.0)
    work, out = np.empty((5, 4)), np.empty(5)
    x, y = 1.3, -0.7
    blend = plane_kernel.wave_forces(new + old, step, work, out, x, y, t_s)
    f_new = plane_kernel.sea_forces(*new, x, y, t_s, work, out)
    f_old = plane_kernel.sea_forces(*old, x, y, t_s, work, out)
    w = crossfade_weight(t_s, 10.0, 3.0)
    assert blend == tuple(w * a + (1.0 - w) * b for a, b in zip(f_new, f_old))
    if t_s <= 10.0:
        assert blend == tuple(0.0 * a + 1.0 * b for a, b in zip(f_new, f_old))
    if t_s >= 13.0:
        assert blend == f_new
    assert f_new[3] != 0.0                  # oblique: a sway force


@pytest.mark.parametrize('sea', [[], ['waves.type=jonswap', 'waves.n_components=40',
                                      'waves.significant_height_m=1.0',
                                      'waves.peak_period_s=5.0']],
                         ids=['regular', 'jonswap'])
def test_the_lateral_flow_at_the_surfaces_is_kinematics(sea):
    hull = _hull(OBLIQUE + sea)
    rng = np.random.default_rng(5)
    for _ in range(100):
        x, y, psi, U, v, t = (float(a) for a in rng.uniform(-3.0, 3.0, 6))
        t = abs(t) * 5.0
        hull.y[0], hull.y[1], hull.y[6], hull.y[7], hull.y[8] = x, U, y, v, psi
        assert hull_kernel.surface_flow(t, hull._args)
        flow = hull._args[hull_kernel.FLOW].tolist()
        c, s = math.cos(psi), math.sin(psi)
        for (xs, depth), (v0, dv) in zip(hull.maneuvering.surfaces, flow):
            u_lat, _, du_lat, _, _ = hull.sea.kinematics(x + xs * c, -depth, t, U * c - v * s,
                                                         y + xs * s, U * s + v * c,
                                                         psi + 0.5 * math.pi)
            assert (v0, dv) == (u_lat, du_lat)


@pytest.mark.parametrize('ua, va', [(3.0, 0.0), (-2.0, 1.5), (0.4, -6.0)])
def test_the_kernels_wind_is_windages(ua, va):
    p = WindageParams(frontal_area_m2=0.45, lateral_area_m2=2.0, lateral_centre_x_m=0.3,
                      drag_coefficient_x=0.7, drag_coefficient_y=0.9)
    man = np.zeros(plane_kernel.N_MAN)
    q = 0.5 * p.rho_air_kg_m3
    man[plane_kernel.WIND_QX] = q * p.drag_coefficient_x * p.frontal_area_m2
    man[plane_kernel.WIND_QY] = q * p.drag_coefficient_y * p.lateral_area_m2
    man[plane_kernel.WIND_CENTRE] = p.lateral_centre_x_m
    step = np.zeros(plane_kernel.N_STEP)
    # a vessel at rest heading east (cos 1, sin 0): the apparent wind is the wind itself
    step[plane_kernel.WIND_E], step[plane_kernel.WIND_N] = ua, va
    assert plane_kernel.wind_loads(man, step, 0.0, 0.0, 1.0, 0.0) == wind_loads(p, ua, va)


def _jonswap(long_crested: bool, heading: str) -> SeaState:
    om = np.linspace(0.6, 2.4, 60)
    amps = np.sqrt(2.0 * jonswap_spectrum(om, 1.0, 5.0) * (om[1] - om[0]))
    rng = np.random.default_rng(11)
    axes = np.full(om.size, 0.5) if long_crested else rng.uniform(0.0, 1.2, om.size)
    return SeaState(amplitudes_m=amps, omegas_rad_s=om, phases_rad=rng.uniform(0, 6.3, om.size),
                    axes_rad=axes, heading=heading, ramp_s=0.0)


@pytest.mark.parametrize('long_crested', [True, False])
@pytest.mark.parametrize('span_m', [0.0, 2.2])
@pytest.mark.parametrize('heading', ['head', 'following'])
def test_the_irregular_seas_sums_are_the_dot_products(long_crested, span_m, heading):
    """u, w, du/dt, dw/dt, zeta of eq. 3.28-3.30 written as numpy dot products."""
    sea = _jonswap(long_crested, heading)
    k, om, a, axes = sea.wavenumbers_rad_m, sea.omegas_rad_s, sea.amplitudes_m, sea.axes_rad
    s = -1.0 if heading == 'head' else 1.0
    x, y, z, t, vx, vy, yaw = 3.0, -1.5, -0.55, 17.0, 0.7, 0.2, 0.1
    psi = k * (x * np.cos(axes) + y * np.sin(axes)) - s * om * t + sea.phases_rad
    amp = a * np.sinc(k * np.sin(axes - yaw) * span_m / (2.0 * np.pi))
    decay = amp * om * np.exp(k * z)
    rate = s * (k * (vx * np.cos(axes) + vy * np.sin(axes)) - s * om)
    along = decay * np.cos(axes - yaw)
    expected = (s * (along @ np.sin(psi)), -s * (decay @ np.cos(psi)),
                (along * rate) @ np.cos(psi), (decay * rate) @ np.sin(psi), amp @ np.sin(psi))
    got = sea.kinematics(x, z, t, vx, y, vy, yaw, span_m)
    scale = float(np.sum(decay * (1.0 + np.abs(rate))))
    assert np.allclose(got, expected, rtol=0.0, atol=1e-13 * scale)
    assert sea.elevation(x, t, y) == pytest.approx(float(a @ np.sin(psi)), abs=1e-13)



@pytest.mark.parametrize('case', sorted(MANOEUVRES))
def test_the_hull_manoeuvres_as_the_interpreted_step_did(case):
    expected = np.load(GOLDEN)[case]
    got = manoeuvre(case)
    assert got.shape == expected.shape
    scale = np.max(np.abs(expected), axis=0)
    assert np.all(np.abs(got - expected) <= 1e-12 * scale)
    # the manoeuvre exercised the plane: the vessel swayed and turned both ways
    names = manoeuvre_names(case)
    r = got[:, names.index('hull.yaw_rate_rad_s')]
    assert r.max() > 0.0 > r.min() and np.ptp(got[:, names.index('hull.sway_speed_m_s')]) > 0

