"""Linear (Airy) deep-water waves seen by a vessel moving in the horizontal plane (thesis eq.
3.1, 3.28-3.30, 3.62-3.64).

Frame: the local earth frame is ENU (core/frames.py), fixed to the water (a uniform current
carries the whole wave field with it; the hull adds the current to its position over ground),
z up from the still waterline. Component j has a phase axis, the horizontal unit vector
e_j = (cos a_j, sin a_j), and with the sea's sign s = -1 or +1 its elevation is

    zeta_j(x, y, t) = a_j sin(psi_j),   psi_j = k_j (x cos a_j + y sin a_j) - s omega_j t + phi_j

so it travels along s e_j. The thesis' one line (eq. 3.1) is the case a_j = 0 with the vessel
on the x axis: head waves (s = -1) travel toward -x, following waves (s = +1) toward +x. A sea
given by the direction it comes from has s = -1 and e_j pointing to where the waves come from.
At the vessel's LCG x_B(t) the phase is the encounter phase delta of eq. 3.63-3.64, evaluated
from the vessel's actual position each step, and its rate k (V . e) - s omega has the magnitude
of the encounter frequency omega - k U cos(mu) (eq. 3.62) for the angle mu between the heading
and the waves' direction of travel.
"""
from __future__ import annotations

import math
import operator
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from wavefoil_twin.core import hull_kernel, sea_kernel, wave_kernel
from wavefoil_twin.core.environment import GRAVITY_M_S2
from wavefoil_twin.core.frames import exact_cos_sin
from wavefoil_twin.core.spreading import component_offsets
from wavefoil_twin.core.stepper import load_kernel
from wavefoil_twin.errors import TwinConfigError

G_M_S2 = GRAVITY_M_S2      # the deep-water dispersion relation's g
HEADINGS = {'head': -1.0, 'following': 1.0}


def deep_water_wavenumber(omega_rad_s):
    """Wavenumber k = omega^2 / g [rad/m] of the deep-water dispersion relation."""
    return np.asarray(omega_rad_s) ** 2 / G_M_S2 if np.ndim(omega_rad_s) else \
        omega_rad_s ** 2 / G_M_S2


def encounter_frequency(omega_rad_s: float, k_rad_m: float, speed_m_s: float,
                        heading: str) -> float:
    """Encounter frequency omega_e = |omega - k U cos(mu)| in rad/s (eq. 3.62).

    mu = pi for head waves, 0 for following waves; U is the forward speed in m/s.
    """
    s = heading_sign(heading)
    return abs(k_rad_m * speed_m_s - s * omega_rad_s)


def heading_sign(heading: str) -> float:
    """-1 for head waves (travelling toward -x), +1 for following waves."""
    try:
        return HEADINGS[heading]
    except KeyError:
        raise TwinConfigError(
            f'waves.heading must be one of {sorted(HEADINGS)}, got {heading!r}') from None


@dataclass(frozen=True, kw_only=True, eq=False)
class SeaState:
    """A sea as a sum of regular components, each along its own phase axis (module docstring).

    Parameters
    ----------
    amplitudes_m, omegas_rad_s, phases_rad : array_like
        Amplitude a_j [m] (>= 0), frequency omega_j [rad/s] (> 0) and phase phi_j [rad] of each
        component, shape (n_components,). One component is a regular wave, which the hot
        paths (``orbital``, ``elevation``, the hull's excitation) evaluate on scalars.
    heading : str
        The sign s: 'head' (s = -1, travelling along -e_j) or 'following' (s = +1).
    ramp_s : float
        Duration of the half-cosine ramp of the amplitude at the start of a run [s] (thesis
        3.3.3: ramp factor 5, i.e. five periods of the peak component).
    axes_rad : array_like or float
        ENU angle a_j of each component's phase axis [rad], shape (n_components,) or one
        value for all (a long-crested sea). 0: the thesis' x axis.
    mean_axis_rad : float or None
        The sea's mean axis [rad] (a short-crested sea's spreading centre), which names its
        encounter frequency and its angle to the heading; None: the first component's axis.
    """

    amplitudes_m: np.ndarray
    omegas_rad_s: np.ndarray
    phases_rad: np.ndarray
    heading: str = 'head'
    ramp_s: float = 0.0
    axes_rad: np.ndarray | float = 0.0
    mean_axis_rad: float | None = None
    sign: float = field(init=False)
    wavenumbers_rad_m: np.ndarray = field(init=False)
    axis_cos: np.ndarray = field(init=False)         # cos a_j, exact at multiples of 90 deg
    axis_sin: np.ndarray = field(init=False)
    long_crested: bool = field(init=False)           # every a_j the same

    def __post_init__(self) -> None:
        for name in ('amplitudes_m', 'omegas_rad_s', 'phases_rad'):
            object.__setattr__(self, name, np.atleast_1d(np.asarray(getattr(self, name), float)))
        n = self.amplitudes_m.size
        if self.omegas_rad_s.size != n or self.phases_rad.size != n:
            raise TwinConfigError('sea state components need equal numbers of amplitudes, '
                                  f'frequencies and phases, got {n}, {self.omegas_rad_s.size}, '
                                  f'{self.phases_rad.size}')
        if np.any(self.amplitudes_m < 0.0) or not np.all(np.isfinite(self.amplitudes_m)):
            raise TwinConfigError(f'wave amplitudes must be >= 0, got {self.amplitudes_m!r}')
        if np.any(self.omegas_rad_s <= 0.0):
            raise TwinConfigError(f'wave frequencies must be > 0, got {self.omegas_rad_s!r}')
        if not self.ramp_s >= 0.0:
            raise TwinConfigError(f'waves.ramp_s must be >= 0, got {self.ramp_s!r}')
        object.__setattr__(self, 'sign', heading_sign(self.heading))
        object.__setattr__(self, 'wavenumbers_rad_m', deep_water_wavenumber(self.omegas_rad_s))
        axes = np.asarray(self.axes_rad, float)
        if axes.ndim > 1 or (axes.ndim == 1 and axes.size != n) or not np.all(np.isfinite(axes)):
            raise TwinConfigError(f'wave directions need one finite angle per component, got '
                                  f'{axes.size} for {n} components')
        axes = np.broadcast_to(axes, (n,)).copy()
        ca, sa = exact_cos_sin(axes)
        object.__setattr__(self, 'axes_rad', axes)
        object.__setattr__(self, 'axis_cos', ca)
        object.__setattr__(self, 'axis_sin', sa)
        object.__setattr__(self, 'long_crested', bool(np.all(axes == axes[0])))
        if self.mean_axis_rad is None:
            object.__setattr__(self, 'mean_axis_rad', float(axes[0]))
        if not math.isfinite(self.mean_axis_rad):
            raise TwinConfigError(f'mean wave axis must be finite, got {self.mean_axis_rad!r}')
        self.__dict__['mean_axis_cs'] = tuple(float(v) for v in exact_cos_sin(
            self.mean_axis_rad))
        # the long-crested hot paths project a position on the one axis (two scalars)
        self.__dict__['_axis'] = (float(ca[0]), float(sa[0]), float(axes[0]))
        self.__dict__['_k_xy'] = (self.wavenumbers_rad_m * ca, self.wavenumbers_rad_m * sa)
        # the components as plain floats (the per-step scalar paths index lists, not arrays)
        self.__dict__['_lists'] = tuple(v.tolist() for v in (
            self.wavenumbers_rad_m, ca, sa, self.omegas_rad_s, self.phases_rad,
            self.amplitudes_m))
        # the components and the sea as the hull's kernel takes them (core/hull_kernel.py)
        self.__dict__['kernel_components'] = np.array([
            self.wavenumbers_rad_m, ca, sa, self._k_xy[0], self._k_xy[1],
            self.sign * self.omegas_rad_s, self.phases_rad])
        self.__dict__['kernel_sea'] = (float(self.ramp_s), float(n == 1),
                                       float(self.long_crested), float(ca[0]), float(sa[0]))
        # an irregular sea's flow and elevation as core/sea_kernel.py takes them
        self.__dict__['kernel_spectrum'] = np.array([self.amplitudes_m, self.omegas_rad_s, axes])
        self.__dict__['kernel_irregular'] = (float(self.sign), float(self.long_crested),
                                             float(ca[0]), float(sa[0]), float(axes[0]))
        # a regular wave as core/wave_kernel.py takes it: component 0, and the ramp and the
        # mean axis of any sea
        self.__dict__['kernel_regular'] = tuple(float(v) for v in (
            self.ramp_s, self.wavenumbers_rad_m[0], self.omegas_rad_s[0], self.phases_rad[0],
            self.amplitudes_m[0], ca[0], sa[0], axes[0], self.sign, *self.mean_axis_cs))

    @classmethod
    def regular(cls, *, amplitude_m: float, frequency_hz: float, heading: str = 'head',
                ramp_periods: float = 5.0, phase_rad: float = 0.0,
                axis_rad: float = 0.0) -> 'SeaState':
        """One regular wave of amplitude zeta0 [m] and frequency f [Hz] (eq. 3.1) along the
        phase axis ``axis_rad`` (ENU)."""
        if not frequency_hz > 0.0:
            raise TwinConfigError(f'waves.frequency_hz must be > 0, got {frequency_hz!r}')
        if not amplitude_m >= 0.0:
            raise TwinConfigError(f'waves.amplitude_m must be >= 0, got {amplitude_m!r}')
        if not ramp_periods >= 0.0:
            raise TwinConfigError(f'waves.ramp_periods must be >= 0, got {ramp_periods!r}')
        return cls(amplitudes_m=[amplitude_m], omegas_rad_s=[2.0 * math.pi * frequency_hz],
                   phases_rad=[phase_rad], heading=heading, ramp_s=ramp_periods / frequency_hz,
                   axes_rad=axis_rad)

    @classmethod
    def jonswap(cls, *, hs_m: float, tp_s: float, gamma: float = 3.3, n_components: int = 200,
                seed: int = 0, heading: str = 'head', ramp_s: float | None = None,
                omega_min_factor: float = 0.6, omega_max_factor: float = 3.0,
                axis_rad: float = 0.0, spreading=None) -> 'SeaState':
        """Irregular sea from a JONSWAP spectrum (gamma = 1: Pierson-Moskowitz), long-crested
        along ``axis_rad`` or short-crested about it.

        The band [omega_min_factor, omega_max_factor] x omega_p is cut into ``n_components``
        equal bins and each component sits at a random frequency inside its bin, so the sum
        never repeats (no common period); a_j = sqrt(2 S(omega_j) d_omega) and the phases are
        uniform in [0, 2 pi). Both draws come from ``numpy.random.default_rng(seed)``, so a seed
        gives the same sea on every machine. The amplitudes are normalised so the discretised
        sea carries exactly m0 = Hs^2 / 16 (the band's truncated tails are put back in).

        Parameters
        ----------
        hs_m : float
            Significant wave height Hs = 4 sqrt(m0) in m, > 0.
        tp_s : float
            Peak period Tp = 2 pi / omega_p in s, > 0.
        gamma : float
            Peak enhancement factor, >= 1 (3.3: mean JONSWAP; 1: Pierson-Moskowitz).
        n_components : int
            Number of regular components, >= 2.
        seed : int
            Seed of the frequency jitter and the random phases.
        ramp_s : float or None
            Start-up ramp in s; default 5 peak periods (thesis 3.3.3).
        axis_rad : float
            ENU angle of the mean phase axis [rad].
        spreading : core.spreading.Spreading or None
            Directional spreading: each component gets its own axis about ``axis_rad``
            (``core.spreading.component_offsets``, drawn after the phases from the same
            generator, so a long-crested sea of a seed is the same with or without it).
        """
        if not (isinstance(hs_m, (int, float)) and math.isfinite(hs_m) and hs_m > 0.0):
            raise TwinConfigError(f'waves.significant_height_m must be > 0, got {hs_m!r}')
        if not (isinstance(tp_s, (int, float)) and math.isfinite(tp_s) and tp_s > 0.0):
            raise TwinConfigError(f'waves.peak_period_s must be > 0, got {tp_s!r}')
        if not (isinstance(gamma, (int, float)) and 1.0 <= gamma <= 20.0):
            raise TwinConfigError(f'waves.gamma must be in [1, 20], got {gamma!r}')
        if isinstance(n_components, bool) or not isinstance(n_components, int) \
                or not 2 <= n_components <= 5000:
            raise TwinConfigError(
                f'waves.n_components must be an int in [2, 5000], got {n_components!r}')
        if not 0.0 < omega_min_factor < 1.0 < omega_max_factor:
            raise TwinConfigError('jonswap band factors must satisfy 0 < min < 1 < max, got '
                                  f'{omega_min_factor!r}, {omega_max_factor!r}')
        omega_p = 2.0 * math.pi / tp_s
        rng = np.random.default_rng(seed)
        lo, hi = omega_min_factor * omega_p, omega_max_factor * omega_p
        d_omega = (hi - lo) / n_components
        omegas = lo + (np.arange(n_components) + rng.uniform(0.0, 1.0, n_components)) * d_omega
        phases = rng.uniform(0.0, 2.0 * math.pi, n_components)
        amplitudes = np.sqrt(2.0 * jonswap_spectrum(omegas, hs_m, tp_s, gamma) * d_omega)
        amplitudes *= math.sqrt(hs_m ** 2 / 16.0 / (0.5 * float(np.sum(amplitudes ** 2))))
        axes = axis_rad
        if spreading is not None:
            axes = axis_rad + component_offsets(n_components, spreading, rng,
                                                energies=amplitudes ** 2)
        return cls(amplitudes_m=amplitudes, omegas_rad_s=omegas, phases_rad=phases,
                   heading=heading, ramp_s=5.0 * tp_s if ramp_s is None else ramp_s,
                   axes_rad=axes, mean_axis_rad=axis_rad)

    @property
    def significant_height_m(self) -> float:
        """Hs = 4 sqrt(m0) of the components, m0 = sum a_j^2 / 2 (a regular wave: 2 sqrt2 a)."""
        return 4.0 * math.sqrt(0.5 * float(np.sum(self.amplitudes_m ** 2)))

    @property
    def is_regular(self) -> bool:
        return self.amplitudes_m.size == 1

    def along(self, yaw_rad: float) -> bool:
        """Whether every component runs along (or against) the axis of yaw ``yaw_rad``."""
        return wave_kernel.runs_along(self.kernel_irregular, float(yaw_rad))

    def ramp(self, t_s: float) -> float:
        """Amplitude factor in [0, 1]: a half-cosine rise over ``ramp_s`` seconds."""
        return hull_kernel.ramp(float(t_s), self.kernel_regular[0])

    def phases(self, x_m: float, t_s: float, y_m: float = 0.0) -> np.ndarray:
        """Phase psi_j = k_j (x cos a_j + y sin a_j) - s omega_j t + phi_j at (x, y, t), rad."""
        if self.long_crested:
            ca, sa, _ = self._axis
            return (self.wavenumbers_rad_m * (x_m * ca + y_m * sa)
                    - self.sign * self.omegas_rad_s * t_s + self.phases_rad)
        kx, ky = self._k_xy
        return kx * x_m + ky * y_m - self.sign * self.omegas_rad_s * t_s + self.phases_rad

    def component_phase(self, j: int, x_m: float, t_s: float, y_m: float = 0.0) -> float:
        """``phases(x, t, y)[j]`` as a float, without building the array (hot path)."""
        k, ca, sa, om, ph, _ = self._lists
        return wave_kernel.axis_phase(k[j], ca[j], sa[j], self.sign * om[j], ph[j], float(x_m),
                                      float(y_m), float(t_s))

    def component_phase_rate(self, j: int, speed_m_s: float, speed_y_m_s: float = 0.0) -> float:
        """``phase_rates(vx, vy)[j]`` as a float (hot path)."""
        v = speed_m_s * float(self.axis_cos[j]) + speed_y_m_s * float(self.axis_sin[j])
        return float(self.wavenumbers_rad_m[j]) * v - self.sign * float(self.omegas_rad_s[j])

    def encounter_rate(self, j: int, speed_m_s: float, speed_y_m_s: float = 0.0) -> float:
        """Signed encounter frequency [rad/s] of component j's frequency on the sea's mean axis
        (eq. 3.62): a short-crested sea's encounter frequency is its peak's on its mean
        direction, not on the direction one component happened to draw."""
        ca, sa = self.mean_axis_cs
        k, _, _, om, _, _ = self._lists
        return wave_kernel.encounter_rate(k[j], self.sign * om[j], ca, sa, float(speed_m_s),
                                          float(speed_y_m_s))

    def phase_rates(self, speed_m_s: float, speed_y_m_s: float = 0.0) -> np.ndarray:
        """d psi_j / dt of a point moving at (vx, vy) [m/s] (ENU): k_j (V . e_j) - s omega_j,
        the signed encounter frequency (eq. 3.62)."""
        if self.long_crested:
            ca, sa, _ = self._axis
            return (self.wavenumbers_rad_m * (speed_m_s * ca + speed_y_m_s * sa)
                    - self.sign * self.omegas_rad_s)
        kx, ky = self._k_xy
        return kx * speed_m_s + ky * speed_y_m_s - self.sign * self.omegas_rad_s

    def elevation(self, x_m: float, t_s: float, y_m: float = 0.0) -> float:
        """Free-surface elevation zeta(x, y, t) in m, ramp included (eq. 3.1)."""
        if self.is_regular:
            return self.ramp(t_s) * self._lists[5][0] * math.sin(
                self.component_phase(0, x_m, t_s, y_m))
        return sea_kernel.elevation(self.kernel_irregular, self.kernel_components,
                                    self.kernel_spectrum, self.ramp(t_s), x_m, y_m, t_s)

    def orbital(self, x_m: float, z_m: float, t_s: float,
                speed_m_s: float = 0.0) -> tuple[float, float, float, float]:
        """Fluid velocity at (x, z) and its rate of change seen from a point moving forward.

        The first four values of ``kinematics`` (which see).
        """
        return self.kinematics(x_m, z_m, t_s, speed_m_s)[:4]

    def kinematics(self, x_m: float, z_m: float, t_s: float, speed_m_s: float = 0.0,
                   y_m: float = 0.0, speed_y_m_s: float = 0.0, yaw_rad: float = 0.0,
                   span_m: float = 0.0) -> tuple[float, float, float, float, float]:
        """Orbital flow at (x, y, z) seen from a moving point, in its axes, and the elevation.

        Deep-water Airy kinematics (eq. 3.28-3.30) from the potential of each component: the
        horizontal velocity s a omega e^{kz} sin(psi) along e_j and w = -s a omega e^{kz}
        cos(psi), resolved on the axis of yaw ``yaw_rad`` (a hull's x axis: the factor
        cos(a_j - yaw)); the moving point sees psi change at k (V . e_j) - s omega (the
        encounter rate), which is the v_f' a foil under way feels in its added-mass force (eq.
        3.37: h_r'' = h'' - v_f'). The turning of the axis itself (yaw rate times the
        transverse flow) is left out: a yaw rate of a few degrees a second against the
        encounter frequency. The exponent uses the instantaneous depth (z <= 0; a point above
        the still waterline is taken at z = 0, the limit of linear theory). The elevation
        zeta above the point (eq. 3.1, as ``elevation``) shares the phases.

        A foil of span s across the yaw axis feels the flow averaged over its span: in an
        oblique sea the phase varies along the span as k_y y, k_y = k sin(a_j - yaw), and the
        average of e^{i k_y y} over |y| <= s/2 is sinc(k_y s / 2), which multiplies each
        component (the limit of sampling many span stations; 1 in head and following seas).

        Parameters
        ----------
        x_m, z_m : float
            Position [m], x east (the thesis' forward x on its one line), z up from the still
            waterline.
        t_s : float
            Time [s].
        speed_m_s : float
            The point's velocity along x [m/s]; 0 gives the local acceleration.
        y_m, speed_y_m_s : float
            Position [m] and velocity [m/s] along y (north).
        yaw_rad : float
            ENU angle of the axis the horizontal flow is resolved on [rad].
        span_m : float
            Span [m] across that axis the flow and the elevation are averaged over.

        Returns
        -------
        tuple of float
            (u [m/s, along the yaw axis], w [m/s], du/dt [m/s^2], dw/dt [m/s^2], zeta [m, up]),
            ramp included.
        """
        r = self.ramp(t_s)
        point = tuple(float(v) for v in (x_m, z_m, t_s, speed_m_s, y_m, speed_y_m_s, yaw_rad,
                                         span_m))
        if self.is_regular:
            return wave_kernel.regular_kinematics(self.kernel_regular, r, *point)
        return sea_kernel.kinematics(self.kernel_irregular, self.kernel_components,
                                     self.kernel_spectrum, r, *point, self.along(yaw_rad))


span_average = wave_kernel.span_average     # sinc(k_y s / 2), the span average (kinematics)


def jonswap_spectrum(omega_rad_s, hs_m: float, tp_s: float, gamma: float = 3.3):
    """JONSWAP wave spectrum S(omega) in m^2 s/rad (gamma = 1: Pierson-Moskowitz).

    S = A_gamma 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega_p/omega)^4) gamma^r with
    r = exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)), sigma = 0.07 below and 0.09 above
    the peak, A_gamma = 1 - 0.287 ln gamma (ITTC; DNV-RP-C205 eq. 3.5.5.4). ``omega_rad_s`` is
    an array of angular frequencies in rad/s; the integral over omega is Hs^2/16 within ~1 %.
    """
    om = np.asarray(omega_rad_s, float)
    wp = 2.0 * math.pi / tp_s
    sigma = np.where(om <= wp, 0.07, 0.09)
    r = np.exp(-((om - wp) ** 2) / (2.0 * sigma ** 2 * wp ** 2))
    pm = 5.0 / 16.0 * hs_m ** 2 * wp ** 4 * om ** -5.0 * np.exp(-1.25 * (wp / om) ** 4)
    return (1.0 - 0.287 * math.log(gamma)) * pm * gamma ** r


def crossfade_weight(t_s: float, t0_s: float, duration_s: float) -> float:
    """Weight in [0, 1] of a sea state faded in from ``t0_s`` over ``duration_s`` (half cosine;
    compiled in core/sea_kernel.py, which the hull's kernel calls too)."""
    return sea_kernel.crossfade_weight(float(t_s), float(t0_s), float(duration_s))


class WaveStepper:
    """Wave source subsystem: elevation at the hull, and the orbital flow at each foil and the
    free-surface elevation above it (eq. 3.1, 3.28-3.30).

    Uses the hull's and the foils' positions from the previous step (zero-order hold, in the
    water's ENU frame) and the encounter phase at the hull's LCG (eq. 3.63-3.64); the foils'
    flow is resolved on the hull's heading. A step outside a crossfade is the compiled
    ``wave_kernel.whole_step``; a crossfade blends two seas' ``wave_kernel.sea_outputs``.
    """

    name = 'wave'

    def __init__(self, sea: SeaState, foil_ids: tuple[str, ...] = ('fwd', 'aft'), *,
                 initial_yaw_rad: float = 0.0, spans_m: Mapping[str, float] | None = None):
        """``spans_m``: each foil's span [m], over which its flow is averaged (0: a point)."""
        self.foil_ids = foil_ids
        self._yaw0 = float(initial_yaw_rad)
        self.input_signals = ('hull.x_m', 'hull.y_m', 'hull.yaw_rad', 'hull.surge_speed_m_s',
                              'hull.sway_speed_m_s') + tuple(
            f'foil.{f}.{q}' for f in foil_ids for q in ('x_m', 'y_m', 'z_m'))
        self.output_signals = ('wave.elevation_m', 'wave.encounter_phase_rad',
                               'wave.encounter_frequency_rad_s', 'wave.ramp') + tuple(
            f'wave.orbital.{f}.{q}' for f in foil_ids for q in
            ('u_m_s', 'w_m_s', 'u_accel_m_s2', 'w_accel_m_s2', 'elevation_m'))
        self._pick = operator.itemgetter(*self.input_signals)
        self._inputs = np.zeros(len(self.input_signals))
        self._out = np.empty(len(self.output_signals))
        self._old_out = np.empty(len(self.output_signals))
        self._template = dict.fromkeys(self.output_signals, 0.0)
        # wave_kernel's args: the heading's cos and sin (state), kept while the yaw holds
        self._heading = np.array([self._yaw0, math.cos(self._yaw0), math.sin(self._yaw0)])
        self._spans = np.array([float((spans_m or {}).get(f, 0.0)) for f in foil_ids])
        self._sea = sea
        self._args = self._sea_args(sea)
        self._fade: tuple[tuple, float, float] | None = None     # (old sea's args, t0, duration)
        load_kernel(wave_kernel.whole_step, self._args, len(self.input_signals),
                    len(self.output_signals))

    @property
    def sea(self) -> SeaState:
        """The sea (the new one during a crossfade); changed by ``set_sea_state``."""
        return self._sea

    def _sea_args(self, sea: SeaState) -> tuple:
        """``wave_kernel.whole_step``'s args for ``sea`` (core/wave_kernel.py); the dominant
        component names the encounter phase and frequency of an irregular sea."""
        return (self._heading, self._spans, sea.kernel_regular, sea.kernel_irregular,
                sea.kernel_components, sea.kernel_spectrum, float(np.argmax(sea.amplitudes_m)))

    def compiled_step(self) -> tuple[str, tuple] | None:
        """``('wave', args)`` for ``wave_kernel.whole_step``, or None during a crossfade."""
        return None if self._fade is not None else ('wave', self._args)

    def set_sea_state(self, sea: SeaState, t_s: float, transition_s: float = 0.0) -> None:
        """Change the sea without restarting, crossfading from the old one.

        The old sea fades out while ``sea`` fades in (a half-cosine crossfade, so the elevation
        and the orbital flow stay continuous); ``sea``'s own start ramp still applies.

        Parameters
        ----------
        sea : SeaState
            The new sea.
        t_s : float
            Start of the change [s].
        transition_s : float
            Crossfade duration [s], >= 0 (0 switches at once).
        """
        if not transition_s >= 0.0:
            raise TwinConfigError(f'sea transition_s must be >= 0, got {transition_s!r}')
        self._fade = (self._args, float(t_s), float(transition_s)) if transition_s > 0 else None
        self._sea = sea
        self._args = self._sea_args(sea)

    def _named(self, values: np.ndarray) -> dict[str, float]:
        out = self._template.copy()         # a dict of the same keys: no resizing
        out.update(zip(self.output_signals, values.tolist()))
        return out

    def _faded(self, t_s: float, lcg: tuple[float, ...], inputs: np.ndarray) -> dict[str, float]:
        """The outputs at ``t_s`` [s], in a crossfade the blend of the old and the new sea's;
        ``lcg``: (x, y, yaw, vx, vy) of the hull, ENU through the water, ``inputs`` the foils'
        positions (wave_kernel's layout)."""
        wave_kernel.sea_outputs(t_s, *lcg, inputs, self._args, self._out)
        if self._fade is not None:
            old_args, t0, duration = self._fade
            w = crossfade_weight(t_s, t0, duration)
            if w >= 1.0:
                self._fade = None
            else:
                wave_kernel.sea_outputs(t_s, *lcg, inputs, old_args, self._old_out)
                wave_kernel.crossfade(w, self._old_out, self._out)
        return self._named(self._out)

    def initial_outputs(self) -> dict[str, float]:
        return self._faded(0.0, (0.0, 0.0, self._yaw0, 0.0, 0.0), np.zeros_like(self._inputs))

    def step(self, t_s: float, dt_s: float, inputs: Mapping[str, float]) -> dict[str, float]:
        """Elevation and orbital flow at ``t_s + dt_s`` [s] from the step n-1 positions
        (``wave_kernel.whole_step`` outside a crossfade)."""
        self._inputs[:] = self._pick(inputs)
        if self._fade is None:
            wave_kernel.whole_step(t_s, dt_s, self._inputs, self._out, self._args)
            return self._named(self._out)
        lcg = wave_kernel.predicted_lcg(dt_s, self._inputs, self._heading)
        return self._faded(t_s + dt_s, lcg, self._inputs)
