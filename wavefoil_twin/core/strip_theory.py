"""Heave and pitch strip theory with forward speed and transom terms (thesis eq. 3.4-3.22;
Salvesen, Tuck and Faltinsen 1970).

Convention: x forward from the LCG, z up, pitch eta5 positive bow down (right-handed about +y,
as in REP-103 and STF), so a hull point at xi rises by eta3 - xi eta5. The sectional added mass
a3 and damping b3 come from Lewis sections (``sections.py``), tabulated once on a frequency grid;
everything the time domain needs at an encounter frequency is a weighted sum of those, so the
sums are tabulated too and the stepper only interpolates one short row per step.

The per-step interpolation and the excitation phasors are compiled (core/hold_kernel.py, the
hull's per-step hold); ``StripTheory.radiation`` and ``Excitation.phasors`` call the same
functions.
"""
from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np

from wavefoil_twin.core import hold_kernel
from wavefoil_twin.core.frames import exact_cos_sin
from wavefoil_twin.core.hull_geometry import HullStations
from wavefoil_twin.core.maneuvering import sway_added_mass_per_length
from wavefoil_twin.core.sections import heave_coefficient_table
from wavefoil_twin.core.waves import SeaState
from wavefoil_twin.errors import TwinConfigError

# Radiation sums tabulated per frequency: int a3, int xi a3, int xi^2 a3, same for b3, and the
# transom (aft-most) section's a3, b3.
_A0, _A1, _A2, _B0, _B1, _B2, _AA, _BA = range(8)


class Radiation(NamedTuple):
    """Global hull coefficients at one encounter frequency (eq. 3.4-3.13), SI units.

    Added mass a [kg, kg m, kg m^2], damping b [kg/s, kg m/s, kg m^2/s] and the forward-speed
    restoring terms k [N/m, N/rad, N, N m/rad] that eq. 3.5-3.9 write as U/omega_e^2 and
    U^2/omega_e^2 parts of the added mass. At the encounter frequency the two forms are the
    same force (-omega_e^2 (U/omega_e^2) B = U B); in the time domain the motion also holds
    other frequencies (the foils' pitch modes, transients, the rest of a spectrum), and there
    the speed terms act on the displacement at every frequency: a sectional damping force
    from the pitch angle times the forward speed, and the Munk moment -U^2 A0. Held as added
    mass at the peak's omega_e instead, they grow without bound as omega_e falls in following
    seas and feed a spurious heave-pitch-foil flutter.

    A named tuple (immutable, the fields by name) because the hull builds one every step.
    """

    a33: float
    a35: float
    a53: float
    a55: float
    b33: float
    b35: float
    b53: float
    b55: float
    k33: float
    k35: float
    k53: float
    k55: float


class StripTheory:
    """Frequency-dependent hull coefficients on a grid of omega sqrt(L/g) in [0.2, 15]."""

    def __init__(self, stations: HullStations, *, rho_kg_m3: float, g_m_s2: float,
                 n_frequencies: int = 80, table: tuple[np.ndarray, np.ndarray] | None = None):
        """``table``: the (a3, b3) arrays of an earlier StripTheory of the same stations, rho,
        g and grid (``.a3``, ``.b3``), so the Lewis sections are not solved again."""
        self.stations = stations
        self.rho = rho_kg_m3
        self.g = g_m_s2
        scale = math.sqrt(stations.length_m / g_m_s2)
        self.omega_grid = np.geomspace(0.2, 15.0, n_frequencies) / scale
        if table is None:
            table = heave_coefficient_table(self.omega_grid, stations.beam_m, stations.draft_m,
                                            stations.area_coefficient, rho_kg_m3=rho_kg_m3,
                                            g_m_s2=g_m_s2)
        a3, b3 = (np.asarray(t, dtype=float) for t in table)
        if a3.shape != (n_frequencies, stations.x_m.size) or b3.shape != a3.shape:
            raise ValueError(f'StripTheory table of shape {a3.shape}, {b3.shape} is not '
                             f'({n_frequencies}, {stations.x_m.size})')
        self.a3, self.b3 = a3, b3                     # (n_omega, n_stations)
        w, xi = stations.weights_m, stations.x_m
        moments = np.stack([w, w * xi, w * xi ** 2])  # (3, n_stations)
        self.xi_transom = float(xi[0])
        self._radiation = np.hstack([a3 @ moments.T, b3 @ moments.T, a3[:, :1], b3[:, :1]])
        self._radiation_rows = self._radiation.tolist()
        self._log_grid = np.log(self.omega_grid)
        # the compiled interpolation's constants (hold_kernel's consts: the grid and the
        # transom's position; the hull fills in the rest)
        self.kernel_consts = np.zeros(hold_kernel.N_CONSTS)
        k = self.kernel_consts
        k[hold_kernel.LG0] = self._log_grid[0]
        k[hold_kernel.DLG] = self._log_grid[1] - self._log_grid[0]
        k[hold_kernel.LO], k[hold_kernel.HI] = self.omega_grid[0], self.omega_grid[-1]
        k[hold_kernel.N_GRID] = n_frequencies
        k[hold_kernel.XI_A] = self.xi_transom
        k[hold_kernel.TWO] = 2.0
        self.kernel_rows = np.ascontiguousarray(self._radiation)
        self.clamped_count = 0

    @functools.cached_property
    def sway_added_mass_kg_m(self) -> np.ndarray:
        """Zero-frequency sway added mass a22 [kg/m] of every station (Lewis sections,
        ``core.maneuvering.sway_added_mass_per_length``), for the sway diffraction force."""
        st = self.stations
        return np.array([sway_added_mass_per_length(b, t, c, self.rho) for b, t, c in
                         zip(st.beam_m, st.draft_m, st.area_coefficient)])

    @property
    def omega_range_rad_s(self) -> tuple[float, float]:
        return float(self.omega_grid[0]), float(self.omega_grid[-1])

    def check_frequency(self, omega_rad_s: float, key: str) -> None:
        lo, hi = self.omega_range_rad_s
        if not lo <= omega_rad_s <= hi:
            raise TwinConfigError(
                f'{key}: {omega_rad_s / (2 * math.pi)!r} Hz is outside the hull coefficient '
                f'table, allowed {lo / (2 * math.pi):.3f} to {hi / (2 * math.pi):.3f} Hz')

    def radiation(self, omega_e: float, speed_m_s: float) -> Radiation:
        """Global coefficients at encounter frequency omega_e [rad/s] and speed U [m/s]
        (``hold_kernel.radiation``: eq. 3.4-3.13 on the interpolated sums)."""
        r, clamped = hold_kernel.radiation(self.kernel_consts, self.kernel_rows, float(omega_e),
                                           float(speed_m_s))
        self.clamped_count += clamped
        return Radiation(*r)

    def sectional_at(self, omega_e: float) -> tuple[np.ndarray, np.ndarray]:
        """Sectional a3 [kg/m], b3 [kg/(m s)] of every station at omega_e (interpolated)."""
        i, f, clamped = hold_kernel.row_position(self.kernel_consts, float(omega_e))
        self.clamped_count += clamped
        return (self.a3[i] * (1 - f) + self.a3[i + 1] * f,
                self.b3[i] * (1 - f) + self.b3[i + 1] * f)


class Excitation:
    """Wave excitation phasors P3, P5, P1 (and P2, P6 in oblique seas) per sea-state component
    (eq. 3.17-3.22, 3.53), for a hull on one heading.

    The force of component j is Im{P_j e^{i psi_j}} with psi_j the component's phase at the
    LCG (``SeaState.phases``). The diffraction part uses the fluid's vertical velocity
    w = -s i omega zeta and its rate of change seen from the moving section i psi' w, where
    psi' = k_x U - s omega is the signed phase rate; with psi' in place of omega_e the same
    formulas hold for head seas and for following seas that overtake the hull.

    Oblique seas (Salvesen, Tuck and Faltinsen 1970, sec. 4): the wave number projected on the
    hull's axis, k_x = k cos(beta_j) with beta_j = a_j - yaw the angle of the component's
    phase axis to the heading, sets the phase along the hull and the encounter frequency; the
    variation across the beam, e^{i k_y y} with k_y = k sin(beta_j), averages over a
    section's waterline to sinc(k_y B / 2), which multiplies the sectional Froude-Krylov and
    diffraction forces. The sway force and yaw moment are the Froude-Krylov force of the
    transverse pressure gradient, i k_y rho g zeta e^{-k T/2} times the section area (the
    lateral twin of eq. 3.53's surge force), and its diffraction part in G.I. Taylor's
    long-wave form, the section's sway added mass times the fluid's transverse acceleration
    (Newman 1977 sec. 4.17; the Lewis section's zero-frequency a22, core/maneuvering.py): the
    sectional factor 1 + a22 / (rho A).
    """

    def __init__(self, strip: StripTheory, sea: SeaState, *, froude_krylov_exponent: float,
                 yaw_rad: float = 0.0):
        st = strip.stations
        self.strip, self.sea, self.yaw_rad = strip, sea, yaw_rad
        cb, sb = exact_cos_sin(sea.axes_rad - yaw_rad)
        kk = sea.wavenumbers_rad_m
        self.kx = kk * cb                                                   # k cos(beta)
        ky = kk * sb
        self.lateral = bool(np.any(ky != 0.0))
        k, kx = kk[:, None], self.kx[:, None]                               # (n_comp, 1)
        xi, w = st.x_m[None, :], st.weights_m[None, :]
        e = np.exp(1j * kx * xi - k * st.area_coefficient * st.draft_m)    # (n_comp, n_st)
        if self.lateral:
            e = e * np.sinc(ky[:, None] * st.beam_m[None, :] / (2.0 * math.pi))
        rg = strip.rho * strip.g
        self.fk3 = (w * e * rg * st.beam_m).sum(axis=1)                     # int f3
        self.fk5 = (w * xi * e * rg * st.beam_m).sum(axis=1)                # int xi f3
        # a3, b3 weighted by e and xi e, for every grid frequency: (n_comp, n_omega, 4)
        we, wxe = w * e, w * xi * e
        self._diff = np.stack([strip.a3 @ we.T, strip.a3 @ wxe.T, strip.b3 @ we.T,
                               strip.b3 @ wxe.T], axis=-1).transpose(1, 0, 2)
        self.e_transom = e[:, 0]
        # Froude-Krylov surge force with the diffraction correction mu_d = k^-m for k >= 1
        # (eq. 3.53, Appendix B)
        mu = np.where(kk >= 1.0, kk ** (-froude_krylov_exponent), 1.0)
        area = st.section_area_m2[None, :]
        e_mid = np.exp(1j * kx * xi - k * st.draft_m / 2)
        if self.lateral:
            e_mid = e_mid * np.sinc(ky[:, None] * st.beam_m[None, :] / (2.0 * math.pi))
        self.fk1 = -1j * mu * rg * self.kx * (w * area * e_mid).sum(axis=1)
        if self.lateral:
            # Froude-Krylov plus diffraction: rho A + a22 times the transverse acceleration
            sway_area = area + strip.sway_added_mass_kg_m[None, :] / strip.rho
            self.fk2 = -1j * rg * ky * (w * sway_area * e_mid).sum(axis=1)
            self.fk6 = -1j * rg * ky * (w * xi * sway_area * e_mid).sum(axis=1)
        else:
            self.fk2 = self.fk6 = np.zeros(kk.size, complex)
        self.amplitudes = sea.amplitudes_m
        # the compiled phasors' arrays (hold_kernel.phasors): the diffraction sums, per
        # component (k_x, omega, amplitude, FK3, FK5, FK1, transom e), and per grid frequency
        # the transom's a3, b3 and log omega
        self.kernel_consts = strip.kernel_consts.copy()
        self.kernel_consts[hold_kernel.SIGN] = sea.sign
        self.kernel_diff = np.ascontiguousarray(self._diff)
        self.kernel_comp = np.ascontiguousarray(np.stack(
            [self.kx, sea.omegas_rad_s, self.amplitudes, self.fk3, self.fk5, self.fk1,
             self.e_transom], axis=1).astype(complex))
        self.kernel_edge = np.ascontiguousarray(np.stack(
            [strip.a3[:, 0], strip.b3[:, 0], strip._log_grid]))
        self._regular = sea.is_regular

    def lateral_phasors(self) -> tuple[np.ndarray, np.ndarray]:
        """(P2 [N], P6 [N m]) per component: sway force and yaw moment (Froude-Krylov)."""
        return self.amplitudes * self.fk2, self.amplitudes * self.fk6

    def phasors(self, speed_m_s: float) -> tuple:
        """(P3 [N], P5 [N m], P1 [N]) per component at forward speed U [m/s] (eq. 3.17-3.18,
        3.53; ``hold_kernel.phasors``): complex arrays, in a regular sea 1-tuples of Python
        complex."""
        out = np.empty((3, self.kernel_comp.shape[0]), complex)
        hold_kernel.phasors(self.kernel_consts, self.kernel_diff, self.kernel_comp,
                            self.kernel_edge, float(speed_m_s), out)
        if self._regular:
            return (complex(out[0, 0]),), (complex(out[1, 0]),), (complex(out[2, 0]),)
        return out[0], out[1], out[2]
