"""The regular-sea fast paths agree with the general (irregular-sea) code to round-off.

A regular wave runs every step on scalar code written for one component: the wave excitation
phasors (``Excitation._phasors_regular``, eq. 3.17-3.18, 3.53), the orbital flow
(``SeaState.orbital`` and ``kinematics``, eq. 3.28-3.30, with the elevation above a foil)
and the hull's wave forces (``HullStepper._sea_forces``).
The general code takes the array path for any sea with more than one component, so the same
regular wave plus a second component of zero amplitude goes through it and must give the same
numbers.
"""
import math

import numpy as np
import pytest

from wavefoil_twin.core.hull import HullStepper
from wavefoil_twin.core.hull_geometry import HullStations
from wavefoil_twin.core.strip_theory import Excitation, StripTheory
from wavefoil_twin.core.waves import SeaState
from wavefoil_twin.sim import engine
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_vessel

ROUND_OFF = 1e-12

HEADINGS = ['head', 'following']
SPEEDS = [0.0, 0.4, 1.2]
FREQUENCIES = [0.5, 0.8, 1.2]


def the_pair(frequency_hz, heading, ramp_s=3.0, axis_rad=0.0):
    """(regular sea, the same wave plus a zero-amplitude component: the general path)."""
    omega = 2.0 * math.pi * frequency_hz
    regular = SeaState(amplitudes_m=[0.06], omegas_rad_s=[omega], phases_rad=[0.4],
                       heading=heading, ramp_s=ramp_s, axes_rad=axis_rad)
    general = SeaState(amplitudes_m=[0.06, 0.0], omegas_rad_s=[omega, 1.37 * omega],
                       phases_rad=[0.4, 2.0], heading=heading, ramp_s=ramp_s,
                       axes_rad=axis_rad)
    assert regular.is_regular and not general.is_regular
    return regular, general


@pytest.fixture(scope='module')
def fleur():
    return build_vessel(load_config('fleur'))


@pytest.fixture(scope='module', params=['fleur', 'transom'])
def strip(request, fleur):
    """FLEUR's strip theory, and a hull with a transom (FLEUR's ends have no beam, so only
    this one exercises the transom terms of eq. 3.17-3.18)."""
    if request.param == 'fleur':
        return fleur.strip
    x = np.linspace(-1.0, 1.0, 21)
    stations = HullStations(x_m=x, beam_m=0.3 * (1.0 - ((x + 1.0) / 2.0) ** 2),
                            draft_m=np.full(x.size, 0.1), area_coefficient=np.full(x.size, 0.8))
    return StripTheory(stations, rho_kg_m3=1000.0, g_m_s2=9.81, n_frequencies=40)


def close(fast, general):
    fast, general = np.asarray(fast), np.asarray(general)
    scale = max(float(np.max(np.abs(general))), 1e-300)
    assert np.max(np.abs(fast - general)) <= ROUND_OFF * scale, (fast, general)


@pytest.mark.parametrize('heading', HEADINGS)
@pytest.mark.parametrize('speed_m_s', SPEEDS)
@pytest.mark.parametrize('frequency_hz', FREQUENCIES)
def test_excitation_phasors(strip, heading, speed_m_s, frequency_hz):
    regular, general = the_pair(frequency_hz, heading)
    fast = Excitation(strip, regular, froude_krylov_exponent=1.6).phasors(speed_m_s)
    full = Excitation(strip, general, froude_krylov_exponent=1.6).phasors(speed_m_s)
    for p_fast, p_full in zip(fast, full):
        assert len(p_fast) == 1 and p_full[1] == 0.0
        close(complex(p_fast[0]), complex(p_full[0]))


@pytest.mark.parametrize('heading', HEADINGS)
@pytest.mark.parametrize('speed_m_s', SPEEDS)
@pytest.mark.parametrize('frequency_hz', FREQUENCIES)
@pytest.mark.parametrize('x_m, z_m, t_s', [(1.2, -0.25, 1.7), (-1.2, -0.31, 11.3),
                                           (0.4, 0.05, 25.0)])
def test_orbital_flow(heading, speed_m_s, frequency_hz, x_m, z_m, t_s):
    regular, general = the_pair(frequency_hz, heading)
    close(regular.orbital(x_m, z_m, t_s, speed_m_s), general.orbital(x_m, z_m, t_s, speed_m_s))
    close(regular.elevation(x_m, t_s), general.elevation(x_m, t_s))
    # the orbital flow and the elevation above the foil (its immersion) in one pass
    fast, full = (sea.kinematics(x_m, z_m, t_s, speed_m_s) for sea in (regular, general))
    close(fast, full)
    assert fast[:4] == regular.orbital(x_m, z_m, t_s, speed_m_s)
    close(fast[4], regular.elevation(x_m, t_s))


@pytest.mark.parametrize('heading', HEADINGS)
@pytest.mark.parametrize('speed_m_s', SPEEDS)
@pytest.mark.parametrize('frequency_hz', FREQUENCIES)
@pytest.mark.parametrize('axis_rad', [0.0, 0.6])
def test_hull_sea_forces(strip, heading, speed_m_s, frequency_hz, axis_rad):
    """Heave, pitch, surge and (oblique: axis 0.6 rad off the heading) sway and yaw."""
    regular, general = the_pair(frequency_hz, heading, axis_rad=axis_rad)
    p_reg = HullStepper._phasors(Excitation(strip, regular, froude_krylov_exponent=1.6),
                                 speed_m_s)
    p_gen = HullStepper._phasors(Excitation(strip, general, froude_krylov_exponent=1.6),
                                 speed_m_s)
    for x_m, y_m, t_s in [(0.0, 0.0, 0.9), (3.1, -1.2, 7.4), (-2.0, 0.5, 40.0)]:
        fast = HullStepper._sea_forces(regular, p_reg, x_m, y_m, t_s)
        full = HullStepper._sea_forces(general, p_gen, x_m, y_m, t_s)
        close(fast, full)
        assert (fast[3] != 0.0) == (axis_rad != 0.0)


@pytest.mark.parametrize('case', [
    ['control.mode=propulsion'],
    ['control.mode=recovery', 'hull.surge=locked'],
    ['control.mode=propulsion', 'waves.heading=following', 'waves.frequency_hz=0.8'],
], ids=['propulsion_head', 'recovery_restrained', 'propulsion_following'])
def test_engine_runs_agree(case):
    """Every stepper together: the regular run and the general-path run of the same wave."""
    runs = []
    for general in (False, True):
        v = build_vessel(load_config('fleur', case))
        sea = v.sea
        if general:
            sea = SeaState(amplitudes_m=[*sea.amplitudes_m, 0.0],
                           omegas_rad_s=[*sea.omegas_rad_s, 1.37 * sea.omegas_rad_s[0]],
                           phases_rad=[*sea.phases_rad, 2.0], heading=sea.heading,
                           ramp_s=sea.ramp_s)
            for s in v.steppers:
                if hasattr(s, 'set_sea_state'):
                    s.set_sea_state(sea, 0.0)
        runs.append(engine.run(v.steppers, 8.0, 0.01))
    fast, full = runs
    assert fast.complete and full.complete and fast.names == full.names
    for name in fast.names:
        a, b = fast[name], full[name]
        absent = np.isnan(b)                          # an absent command is NaN in both
        assert np.array_equal(np.isnan(a), absent), name
        a, b = a[~absent], b[~absent]
        if not b.size:
            continue
        scale = max(float(np.max(np.abs(b))), 1e-12)
        # 800 steps of an integrator amplify the per-step round-off a little
        assert np.max(np.abs(a - b)) <= 1e-9 * scale, name
