"""The compiled per-step hold of the hull (core/hold_kernel.py) and the foil's |C(k)| give the
interpreted formulas' doubles exactly: Joosen's added resistance with the foils' lift damping
(eq. 3.55) from core/resistance.py and the Theodorsen table, the calm-water resistance (eq.
3.54-3.57) and the strip-theory coefficients (eq. 3.4-3.13) from the tabulated sums (the wave
stepper's kernel: tests/test_wave_kernel.py).
"""
import math

import numpy as np
import pytest

from wavefoil_twin.core import foil_kernel, hold_kernel
from wavefoil_twin.core.resistance import calm_water_resistance_n, joosen_added_resistance_n
from wavefoil_twin.core.strip_theory import Excitation
from wavefoil_twin.core.theodorsen import TheodorsenTable
from wavefoil_twin.core.waves import SeaState
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_vessel


@pytest.fixture(scope='module')
def hull():
    vessel = build_vessel(load_config('fleur'))
    return next(s for s in vessel.steppers if s.name == 'hull')


def test_hypot_is_cpythons_where_libms_is_not():
    rng = np.random.default_rng(7)
    pairs = list(zip(rng.uniform(0.4, 1.0, 20000), rng.uniform(-0.3, 0.3, 20000)))
    pairs += list(zip(rng.uniform(1e-6, 1e6, 20000), rng.uniform(1e-6, 1e6, 20000)))
    pairs += [(0.0, 0.0), (3.0, 4.0), (-2.5, 0.0), (0.0, -1e-300), (1e300, 1e300)]
    ours = [foil_kernel.correctly_rounded_hypot(float(a), float(b)) for a, b in pairs]
    assert ours == [math.hypot(a, b) for a, b in pairs]


def test_lift_deficiency_is_the_tables_hypot():
    table = TheodorsenTable()
    packed = np.array([table._lk, table._f, table._g])
    ks = [1e-5, 1e-4, *np.geomspace(1.1e-4, 900.0, 3001), 1e3, 5e3]
    assert [foil_kernel.lift_deficiency_abs(packed, float(k)) for k in ks] == \
        [math.hypot(*table(float(k))) for k in ks]


def _reference_added_resistance(hull, we, U, b33, b35, b55, h, hd, q, qd):
    """Eq. 3.55 with the foils' lift damping pi rho |C| U c s AR/(AR+2) at their levers."""
    table, Ua = TheodorsenTable(), abs(U)
    for f in hull.p.foils:
        c = 0.0
        if Ua > 1e-6:
            ar = f.span_m / f.chord_m
            c = (math.pi * hull.p.rho_kg_m3 * math.hypot(*table(we * f.chord_m / (2.0 * Ua)))
                 * Ua * f.chord_m * f.span_m * ar / (ar + 2.0))
        b33, b35, b55 = b33 + c, b35 - c * f.x_m, b55 + c * f.x_m * f.x_m
    return joosen_added_resistance_n(we, hull.p.g_m_s2, b33, b35, b55, h * h + (hd / we) ** 2,
                                     q * q + (qd / we) ** 2, h * q + hd * qd / (we * we))


def test_added_resistance_is_joosens_with_the_foil_terms(hull):
    rng = np.random.default_rng(3)
    for _ in range(3000):
        we, U = float(rng.uniform(1.0, 9.0)), float(rng.choice([0.0, 1e-7, rng.uniform(-1, 1)]))
        args = [float(v) for v in (*rng.uniform(1.0, 80.0, 3), *rng.uniform(-0.05, 0.05, 4))]
        assert hold_kernel.added_resistance(hull._hold_consts, hull._theodorsen, hull._levers,
                                            we, U, *args) == \
            _reference_added_resistance(hull, we, U, *args)


@pytest.mark.parametrize('config', ['fleur', 'autonaut5m'])
def test_calm_water_resistance_is_the_interpreted_one(config):
    vessel = build_vessel(load_config(config))
    hull = next(s for s in vessel.steppers if s.name == 'hull')
    speeds = [0.0, 1e-4, -1e-4, *np.linspace(-3.0, 3.0, 1201), 8.0]
    assert [hold_kernel.calm_water_resistance(hull._hold_consts, hull._wave, float(u))
            for u in speeds] == \
        [calm_water_resistance_n(float(u), hull.p.resistance) for u in speeds]


def test_radiation_is_eq_3_4_to_3_13_on_the_interpolated_sums(hull):
    strip = hull.strip
    for we, U in [(0.5, 0.0), (3.1, 0.4), (7.7, 1.2), (40.0, 0.3), (1e-3, 0.2)]:
        r = strip.radiation(we, U)
        w = min(max(we, strip.omega_grid[0]), strip.omega_grid[-1])
        sums = [np.interp(math.log(w), strip._log_grid, strip._radiation[:, j])
                for j in range(8)]
        A0, A1, A2, B0, B1, B2, aA, bA = sums
        xa, w2 = strip.xi_transom, w * w
        expected = (A0, -A1, -A1, A2, B0 + U * aA,
                    -B1 + U * A0 - U * xa * aA - U * U / w2 * bA, -B1 - U * A0 - U * xa * aA,
                    B2 + U * U / w2 * B0 + U * xa ** 2 * aA + U * U / w2 * xa * bA, U * bA,
                    U * B0 - U * xa * bA + U * U * aA, -U * B0 - U * xa * bA,
                    -U * U * A0 + U * xa ** 2 * bA - U * U * xa * aA)
        scale = max(abs(v) for v in expected)
        assert np.allclose(r, expected, rtol=0.0, atol=1e-12 * scale)


def test_a_frequency_outside_the_table_is_clamped_and_counted(hull):
    strip = hull.strip
    before = strip.clamped_count
    assert strip.radiation(1e-3, 0.2) == strip.radiation(float(strip.omega_grid[0]), 0.2)
    assert strip.clamped_count == before + 1


def test_grid_position_is_np_interps(hull):
    """An irregular sea's components find their row as the array code's np.interp did."""
    grid = hull.strip._log_grid
    xs = [*np.linspace(grid[0] - 0.5, grid[-1] + 0.5, 5001), *grid, grid[0], grid[-1]]
    expected = np.interp(xs, grid, np.arange(grid.size)).tolist()
    assert [hold_kernel._interp_position(grid, float(x)) for x in xs] == expected


def test_irregular_phasors_from_the_kernel_on_a_numpy_reference(hull):
    """Eq. 3.17-3.18 for every component with numpy arrays, as the interpreted code had them."""
    sea = SeaState.jonswap(hs_m=0.12, tp_s=1.54, n_components=60, seed=3)
    exc = Excitation(hull.strip, sea, froude_krylov_exponent=1.6)
    strip, s, om, U = hull.strip, sea.sign, sea.omegas_rad_s, 0.3
    rate = exc.kx * U - s * om
    we = np.clip(np.abs(rate), strip.omega_grid[0], strip.omega_grid[-1])
    rate = np.where(rate >= 0.0, we, -we)
    x = np.interp(np.log(we), strip._log_grid, np.arange(strip.omega_grid.size))
    i = np.minimum(x.astype(int), strip.omega_grid.size - 2)
    f = (x - i)[:, None]
    comp = np.arange(om.size)
    row = exc.kernel_diff[comp, i] * (1 - f) + exc.kernel_diff[comp, i + 1] * f
    a3A = strip.a3[i, 0] * (1 - f[:, 0]) + strip.a3[i + 1, 0] * f[:, 0]
    b3A = strip.b3[i, 0] * (1 - f[:, 0]) + strip.b3[i + 1, 0] * f[:, 0]
    h = s * om * rate * row[:, 0] - 1j * s * om * row[:, 2]
    hx = s * om * rate * row[:, 1] - 1j * s * om * row[:, 3]
    hA = exc.e_transom * (s * om * rate * a3A - 1j * s * om * b3A)
    u_over = U / (1j * rate)
    p3 = exc.amplitudes * (exc.fk3 + h + u_over * hA)
    p5 = -exc.amplitudes * (exc.fk5 + hx + u_over * h + u_over * strip.xi_transom * hA)
    for got, want in zip(exc.phasors(U), (p3, p5, exc.amplitudes * exc.fk1)):
        assert np.allclose(got, want, rtol=0.0, atol=1e-13 * np.abs(want).max())
