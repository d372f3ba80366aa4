"""Mean added resistance in waves from any heading: Gerritsma and Beukelman's radiated energy
method (Gerritsma and Beukelman 1972; thesis 3.2.4 lists it beside Joosen's method, eq. 3.55).

The energy the hull radiates while it moves relative to the water, at the rate
P = 1/2 int b'_33 |V_z|^2 dx, was taken from the incident wave, and with it the wave's
momentum k cos(mu) / omega_e per unit energy:

    R_AW = -k cos(mu) / (2 omega_e) int_L b'_33(x) |V_z(x)|^2 dx            (GB 1972, eq. 18)

with mu = 180 deg in head seas, omega_e = omega - k U cos(mu), b'_33 = b_33 - U da_33/dx the
sectional damping with the speed term, and V_z the vertical velocity of the water relative to
the hull at station x: the hull's d/dt (eta3 - x eta5) + U eta5 (pitch bow down) less
the orbital velocity at the section's mean draft (Smith's correction, exp(-k T_m)). The foils
radiate too: their lift damping pi rho |C| U c s AR/(AR+2) acts at their pivots, the foil
terms the thesis adds to eq. 3.55. Motions come from the frequency-domain model (core/rao.py),
the foils fixed in heave and pitching on their springs.

Head seas keep the thesis' Joosen form (eq. 3.55) in the time domain by default
(``hull.head_added_resistance: joosen``); this method gives the following-sea value the thesis
leaves out (3.2.4: "only considered applicable for head waves"), and the head-sea value at sea
scale (``hull.head_added_resistance: gerritsma_beukelman``). Joosen's form takes the radiated
energy from the hull's absolute motion, B |eta|^2, and keeps it where the hull (and with it
the foils) rides waves much longer than itself: there eta3 -> zeta_a, so R_AW stays near
omega_e^3 B zeta_a^2 / (2 g), while the relative motion that radiates, and with it R_AW, tends
to zero (Salvesen 1978 writes the radiated energy on the relative velocity for that reason).
For the 5 m AutoNaut in Tp 5 s seas (lambda_p / L = 7.8) eq. 3.55 gives 6 times the
relative-motion value. For a vessel
slower than the waves the momentum taken up points along the wave's travel, so in following
seas the mean force is a small push (negative resistance), and zero where the hull rides a
wave much longer than itself (V_z -> 0).
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from wavefoil_twin.core import hull_kernel
from wavefoil_twin.core.foil import FoilParams
from wavefoil_twin.core.strip_theory import StripTheory
from wavefoil_twin.core.theodorsen import TheodorsenTable
from wavefoil_twin.core.waves import SeaState

# mean added resistance in head seas: the thesis' eq. 3.55 on the time-domain state (Joosen
# 1966), or this module's spectral radiated-energy table (Gerritsma and Beukelman 1972)
HEAD_ADDED_RESISTANCE = ('joosen', 'gerritsma_beukelman')


def added_resistance_per_amplitude2(strip: StripTheory, hull, foils: Mapping[str, FoilParams],
                                    *, omega_rad_s: float, speed_m_s: float,
                                    heading: str) -> float:
    """R_AW / zeta_a^2 [N/m^2] in a regular wave of frequency omega [rad/s] (GB 1972).

    ``hull`` is the HullParams the frequency-domain model takes (core/rao.py); ``heading`` is
    'head' or 'following'.
    """
    from wavefoil_twin.core.rao import _solve
    g, U = strip.g, speed_m_s
    k = omega_rad_s * omega_rad_s / g
    cos_mu = -1.0 if heading == 'head' else 1.0
    omega_e = omega_rad_s - k * U * cos_mu
    we = abs(omega_e)
    if we < strip.omega_grid[0]:
        return 0.0                     # the hull rides the wave: no relative motion
    X = _solve(strip, hull, foils, omega_rad_s=omega_rad_s, speed_m_s=U, heading=heading,
               free={})[0]
    st = strip.stations
    x = st.x_m
    a3, b3 = strip.sectional_at(we)
    b_prime = b3 - U * np.gradient(a3, x)
    sign = 1.0 if heading == 'following' else -1.0
    mean_draft = st.section_area_m2 / np.maximum(st.beam_m, 1e-12)
    # orbital w below zeta = exp(i (k x - sign omega t)), as core/rao.py's foil flow
    w_wave = -sign * 1j * omega_rad_s * np.exp(-k * mean_draft) * np.exp(1j * k * x)
    s = 1j * (k * U - sign * omega_rad_s)           # d/dt following the hull (core/rao.py)
    vz = s * (X[0] - x * X[1]) + U * X[1] - w_wave
    integral = float(st.weights_m @ (b_prime * np.abs(vz) ** 2))
    table = TheodorsenTable()
    for f in foils.values():
        if U <= 1e-6:
            continue
        ar = f.span_m / f.chord_m
        c_abs = 1.0 if f.lift_deficiency == 'steady' else math.hypot(
            *table(we * f.chord_m / (2.0 * U)))
        damping = math.pi * strip.rho * c_abs * U * f.chord_m * f.span_m * (
            ar / (ar + 2.0) if f.finite_span else 1.0)
        w_f = -sign * 1j * omega_rad_s * math.exp(-k * f.depth_m) * np.exp(1j * k * f.x_m)
        v_f = s * (X[0] - f.x_m * X[1]) + U * X[1] - w_f
        integral += damping * abs(v_f) ** 2
    return -k * cos_mu / (2.0 * omega_e) * integral


class SpectralAddedResistance:
    """Mean added resistance of a sea state [N] against speed, tabulated once per sea.

    R(U) = sum_j a_j^2 R_AW(omega_j, U) / zeta_a^2 over the sea's components (the second-order
    mean force of a sum of waves is the sum of theirs; Gerritsma and Beukelman's spectral
    form), on ``speeds_m_s``; ``__call__`` interpolates linearly and holds the end values
    outside the grid (``hull_kernel.table_value`` on ``kernel_table``, the rows speeds and
    values, which the hull's compiled step reads).
    """

    def __init__(self, strip: StripTheory, hull, foils: Mapping[str, FoilParams],
                 sea: SeaState, speeds_m_s: Sequence[float], *, n_frequencies: int = 24):
        omegas = np.asarray(sea.omegas_rad_s, float)
        a2 = np.asarray(sea.amplitudes_m, float) ** 2
        heading = 'following' if sea.sign > 0 else 'head'
        # R_AW / zeta^2 is smooth in omega: solved on a grid across the sea's band and
        # interpolated to its components (a spectrum has 100s of components)
        grid = omegas if omegas.size <= n_frequencies else np.linspace(
            omegas.min(), omegas.max(), n_frequencies)
        self.speeds_m_s = [float(u) for u in speeds_m_s]
        self.values_n = []
        for u in self.speeds_m_s:
            per_a2 = [added_resistance_per_amplitude2(strip, hull, foils, omega_rad_s=float(w),
                                                      speed_m_s=u, heading=heading)
                      for w in grid]
            self.values_n.append(float(a2 @ np.interp(omegas, grid, per_a2)))
        self.kernel_table = np.array([self.speeds_m_s, self.values_n], dtype=float)

    def __call__(self, speed_m_s: float) -> float:
        return hull_kernel.table_value(self.kernel_table, float(speed_m_s))


# the mean force's speed: the surge speed low-passed over this many of the sea's peak periods
MEAN_SPEED_PERIODS = 2.0


class MeanSpeedAddedResistance:
    """A sea's R_AW(U) table [N] evaluated at the vessel's mean forward speed.

    R_AW is the second-order mean force on a hull advancing at a steady speed U (Gerritsma and
    Beukelman 1972; Salvesen 1978); the wave-frequency surge is part of the first-order motion
    it is the mean of. A light hull in waves long against its length surges with the orbital
    flow: the 5 m AutoNaut in Hs 2.5 m, Tp 5 s head seas surges 0.6 m/s rms about a 0.47 m/s
    mean, astern a quarter of the time. ``at(U, t)`` feeds the table the surge speed through a
    first-order low-pass of time constant MEAN_SPEED_PERIODS peak periods, which passes the
    surge's slow changes (its time constant m / (dR/dU) is 40-400 s for the 5 m AutoNaut at
    0.5-0.03 m/s) and not the waves'.

    The low-pass is ``hull_kernel.mean_speed`` on ``state`` (started, t [s], mean speed
    [m/s]), which the hull's compiled step advances in place with a SpectralAddedResistance
    ``table``.
    """

    def __init__(self, table, sea: SeaState):
        self.table = table
        peak = int(np.argmax(np.asarray(sea.amplitudes_m)))
        self.tau_s = MEAN_SPEED_PERIODS * 2.0 * math.pi / float(sea.omegas_rad_s[peak])
        self.state = np.zeros(3)

    def at(self, speed_m_s: float, t_s: float) -> float:
        """R_AW [N] at the mean speed, the low-pass advanced to ``t_s`` [s] with ``speed_m_s``."""
        return self.table(hull_kernel.mean_speed(self.state, self.tau_s, float(speed_m_s),
                                                 float(t_s)))

    @property
    def mean_speed_m_s(self) -> float | None:
        """The low-passed speed of the last ``at`` [m/s] (None before the first)."""
        return float(self.state[2]) if self.state[0] != 0.0 else None


def mean_speed_table(strip: StripTheory, hull, foils: Mapping[str, FoilParams],
                     speeds_m_s: Sequence[float]):
    """sea -> MeanSpeedAddedResistance of that sea's SpectralAddedResistance (what the hull
    stepper takes as its following_resistance or head_resistance)."""
    def build(sea: SeaState) -> MeanSpeedAddedResistance:
        return MeanSpeedAddedResistance(
            SpectralAddedResistance(strip, hull, foils, sea, speeds_m_s), sea)
    return build
