"""The quantities every report gives (`simulate`, `graph`, mission legs), each defined once.

All are taken over a *settled window*, the samples from a start time to the end (the part of a
run or leg after its transient):

- means (speed, thrust, resistance): the time-sample mean over the window;
- amplitudes and phases: the first harmonic at the mean encounter frequency omega_e over the
  window, fitted by least squares (``harmonic``); a regular-wave response is periodic at omega_e
  once converged, and in irregular seas it is the response's component at that frequency;
- ``flapping_phase_deg`` (thesis Fig. 4.35): how far the foil's pitch (nose down) lags its heave
  (up), in [0, 360); NaN when either is flat (a foil held rigid has no phase);
- significant amplitudes (``*_significant_amplitude_*``): 2 standard deviations over the window,
  the mean of the highest third of the amplitudes of a narrow-band response (Rayleigh), the
  figure to read in irregular seas, where a first harmonic at one frequency says little; for a
  sinusoid it is sqrt(2) times the amplitude;
- electrical power: the energy the PTO delivered over the window / the window's length;
- ``wave_significant_height_m``: 4 standard deviations of the elevation (H_m0);
- ``froude_number``: the mean speed over sqrt(g L), L the hull's waterline (station) length;
- ``mean_wave_resistance_n``: the mean over the window of the calm-water wave-making resistance
  R_W(U) at each sample's speed, from the table the hull itself uses (core/wave_resistance.py).
- a foil's ``large_pitch_fraction``: the fraction of the window's samples in which its pitch
  relative to the hull was beyond pi/4, the thesis' small-pitch limit (sim/validity.py);
- a foil's ``near_surface_fraction`` and ``emerged_fraction``: the fraction of the window's
  samples (of its time: the steps are uniform) in which the foil's quarter chord was less than
  one chord below the local free surface, and in which it was out of the water (wetted fraction
  below 1/2, i.e. the quarter chord above the local surface), from ``foil.<id>.immersion_chords``
  and ``foil.<id>.wetted_fraction`` (core/foil.py).
- the horizontal plane (``horizontal_motion``): ``track`` holds the final position over ground
  (east, north of the start) and the distances sailed over ground and through the water (path
  lengths of the whole run); over the settled window, the mean speeds over ground and through
  the water are the means of the velocity's magnitude, ``mean_course_deg`` is the compass
  direction of the mean velocity over ground (the course made good), ``mean_heading_deg`` the
  circular mean of the heading, and ``mean_drift_angle_deg`` the angle from the heading to the
  mean velocity through the water, + to port (atan2 of the mean sway and surge, the leeway);
  ``distance_m`` the net distance through the water along the initial heading, + ahead.
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from wavefoil_twin.core.frames import compass_from_yaw_deg
from wavefoil_twin.core.signals import HULL, foil_signals
from wavefoil_twin.sim.validity import SMALL_PITCH_MAX_RAD

FLAT = 1e-12         # an amplitude below this (in the signal's unit) has no phase


def settled(t_s: np.ndarray, start_s: float) -> np.ndarray:
    """Mask of the settled window, t >= ``start_s``; every sample if that leaves fewer than 2."""
    sel = t_s >= start_s
    return sel if np.count_nonzero(sel) >= 2 else np.ones_like(t_s, dtype=bool)


def harmonic(t_s: np.ndarray, y: np.ndarray, omega_rad_s: float) -> complex:
    """Complex amplitude Y of y(t) ~ mean + Im{Y e^{i omega t}} (least squares).

    ``abs(Y)`` is the amplitude in y's unit; ``angle(Y)`` its phase in rad.
    """
    if omega_rad_s <= 0.0 or t_s.size < 3:
        return 0j
    a = np.column_stack([np.ones_like(t_s), np.sin(omega_rad_s * t_s),
                         np.cos(omega_rad_s * t_s)])
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    return complex(coef[1], coef[2])


def amplitude(t_s: np.ndarray, y: np.ndarray, omega_rad_s: float) -> float:
    """First-harmonic amplitude of y at ``omega_rad_s``, in y's unit."""
    return abs(harmonic(t_s, y, omega_rad_s))


def mean_encounter_frequency(ts, sel: np.ndarray) -> float:
    """omega_e [rad/s]: the mean of ``hull.encounter_frequency_rad_s`` over the window."""
    w = ts[HULL.encounter_frequency_rad_s][sel]
    return float(np.mean(w)) if w.size else 0.0


def flapping_phase_deg(t_s: np.ndarray, pitch_rad: np.ndarray, heave_m: np.ndarray,
                       omega_rad_s: float) -> float:
    """How far the pitch's first harmonic lags the heave's [deg, 0-360); NaN if one is flat."""
    pitch = harmonic(t_s, pitch_rad, omega_rad_s)
    heave = harmonic(t_s, heave_m, omega_rad_s)
    if abs(pitch) < FLAT or abs(heave) < FLAT:
        return math.nan
    return math.degrees(np.angle(heave) - np.angle(pitch)) % 360.0


def flapping_phase_series_deg(t_s: np.ndarray, pitch_rad: np.ndarray, heave_m: np.ndarray,
                              window_s: float) -> np.ndarray | None:
    """The flapping phase as it evolves [deg, 0-360): the same lag of pitch behind heave, from
    the analytic signals' product averaged over a running ``window_s`` (for plots).

    None when either signal is flat.
    """
    from scipy.signal import hilbert
    if np.std(pitch_rad) < FLAT or np.std(heave_m) < FLAT:
        return None
    n_win = max(1, int(round(window_s / max(np.median(np.diff(t_s)), 1e-9))))
    kernel = np.ones(min(n_win, t_s.size)) / min(n_win, t_s.size)
    prod = hilbert(heave_m - heave_m.mean()) * np.conj(hilbert(pitch_rad - pitch_rad.mean()))
    return np.degrees(np.angle(np.convolve(prod, kernel, mode='same'))) % 360.0


def mean_power_w(t_s: np.ndarray, energy_j: np.ndarray) -> float:
    """Energy delivered over the window / the window's length [W] (0 for an empty window)."""
    span = float(t_s[-1] - t_s[0]) if t_s.size > 1 else math.nan
    return float((energy_j[-1] - energy_j[0]) / span) if span > 0 else 0.0


def significant_amplitude(y: np.ndarray) -> float:
    """2 standard deviations of y over the window, in y's unit (module docstring)."""
    return 2.0 * float(np.std(y)) if y.size > 1 else 0.0


def significant_height_m(elevation_m: np.ndarray) -> float:
    """H_m0 = 4 standard deviations of the elevation [m]."""
    return 4.0 * float(np.std(elevation_m)) if elevation_m.size > 1 else 0.0


def froude_number(speed_m_s: float, length_m: float, g_m_s2: float) -> float:
    """Fn = U / sqrt(g L) [-]."""
    return float(speed_m_s) / math.sqrt(g_m_s2 * length_m)


def mean_wave_resistance_n(speed_m_s: np.ndarray, table) -> float:
    """Mean of R_W(U) [N] over the samples' speeds; ``table`` a WaveResistanceTable or None
    (no wave making: 0)."""
    if table is None or not speed_m_s.size:
        return 0.0
    return float(np.mean([table.resistance_n(u) for u in speed_m_s.tolist()]))


def convergence(t_s: np.ndarray, u: np.ndarray) -> tuple[float, bool]:
    """Drift of the mean speed between the two halves of the window, and whether it is small.

    Converged when the halves' means differ by less than 2 % of the mean or 5 mm/s.
    """
    if u.size < 4:
        return math.nan, False
    half = u.size // 2
    drift = float(u[half:].mean() - u[:half].mean())
    return drift, abs(drift) <= max(0.02 * abs(float(u.mean())), 0.005)


def path_length_m(x_m: np.ndarray, y_m: np.ndarray) -> float:
    """Length [m] of the polyline through the samples (x, y)."""
    return float(np.sum(np.hypot(np.diff(x_m), np.diff(y_m))))


def distance_along_heading_m(ts) -> float:
    """Net distance [m] sailed through the water along the initial heading, + ahead (the
    thesis' x on its one line; negative when pushed astern)."""
    x = ts[HULL.x_m]
    if HULL.y_m not in ts:
        return float(x[-1])
    yaw0 = float(ts[HULL.yaw_rad][0])
    return float(x[-1] * math.cos(yaw0) + ts[HULL.y_m][-1] * math.sin(yaw0))


def horizontal_motion(ts, sel: np.ndarray) -> dict:
    """Track, speeds over ground and through the water, course, heading and drift angle."""
    east, north = ts[HULL.east_m], ts[HULL.north_m]
    ve, vn = ts[HULL.velocity_east_m_s][sel], ts[HULL.velocity_north_m_s][sel]
    u, v = ts[HULL.surge_speed_m_s][sel], ts[HULL.sway_speed_m_s][sel]
    yaw = ts[HULL.yaw_rad][sel]
    empty = not np.any(sel)
    nan = math.nan
    return {
        'track': {'east_m': float(east[-1]), 'north_m': float(north[-1]),
                  'distance_over_ground_m': path_length_m(east, north),
                  'distance_through_water_m': path_length_m(ts[HULL.x_m], ts[HULL.y_m])},
        'mean_speed_over_ground_m_s': nan if empty else float(np.mean(np.hypot(ve, vn))),
        'mean_speed_through_water_m_s': nan if empty else float(np.mean(np.hypot(u, v))),
        'mean_course_deg': nan if empty else compass_from_yaw_deg(
            math.atan2(float(vn.mean()), float(ve.mean()))),
        'mean_heading_deg': nan if empty else compass_from_yaw_deg(
            math.atan2(float(np.sin(yaw).mean()), float(np.cos(yaw).mean()))),
        'mean_drift_angle_deg': nan if empty else math.degrees(
            math.atan2(float(v.mean()), float(u.mean()))),
    }


def foil_ids(ts) -> list[str]:
    """The foils whose signals a time series holds (``foil.<id>.pitch_rad``), sorted."""
    return sorted({n.split('.')[1] for n in ts.names if n.startswith('foil.')
                   and n.endswith('.pitch_rad')})


def hull_motion(ts, sel: np.ndarray, omega_rad_s: float) -> dict:
    """Hull heave and pitch amplitudes over the window."""
    t = ts.t_s[sel]
    heave, pitch = ts[HULL.heave_m][sel], ts[HULL.pitch_rad][sel]
    return {'heave_amplitude_m': amplitude(t, heave, omega_rad_s),
            'pitch_amplitude_deg': math.degrees(amplitude(t, pitch, omega_rad_s)),
            'heave_significant_amplitude_m': significant_amplitude(heave),
            'pitch_significant_amplitude_deg': math.degrees(significant_amplitude(pitch))}


def foil_motion(ts, sel: np.ndarray, foil: str, omega_rad_s: float) -> dict:
    """One foil's amplitudes, flapping phase, mean thrust, RMS angle of attack and the time
    fraction it pitched beyond the thesis' small-pitch limit."""
    t = ts.t_s[sel]
    pitch = ts[foil_signals(foil).pitch_rad][sel]
    heave = ts[foil_signals(foil).z_m][sel]
    aoa = ts[foil_signals(foil).angle_of_attack_rad][sel]
    return {
        'pitch_amplitude_deg': math.degrees(amplitude(t, pitch, omega_rad_s)),
        'pitch_significant_amplitude_deg': math.degrees(significant_amplitude(pitch)),
        'heave_amplitude_m': amplitude(t, heave, omega_rad_s),
        'flapping_phase_deg': flapping_phase_deg(t, pitch, heave, omega_rad_s),
        'mean_thrust_n': float(ts[foil_signals(foil).force_x_n][sel].mean()),
        'rms_angle_of_attack_deg': math.degrees(float(np.sqrt(np.mean(aoa ** 2)))),
        'relative_heave_amplitude_m': amplitude(t, ts[foil_signals(foil).relative_heave_m][sel],
                                                omega_rad_s),
        'large_pitch_fraction': float(np.mean(np.abs(pitch) > SMALL_PITCH_MAX_RAD))
        if pitch.size else math.nan,
    }


def surface_exposure(ts, sel: np.ndarray, foil: str) -> dict:
    """One foil's time fractions near (within a chord of) and out of the free surface."""
    names = foil_signals(foil)
    if names.immersion_chords not in ts or not np.any(sel):
        return {'near_surface_fraction': math.nan, 'emerged_fraction': math.nan}
    depth = ts[names.immersion_chords][sel]
    wetted = ts[names.wetted_fraction][sel]
    return {'near_surface_fraction': float(np.mean(depth < 1.0)),
            'emerged_fraction': float(np.mean(wetted < 0.5))}


DEFINITIONS: Mapping[str, str] = {
    'settled window': 'from settle_s to the end (of the run, or of the leg)',
    'amplitudes': 'first harmonic at the mean encounter frequency over the settled window '
                  '(least squares)',
    'flapping_phase_deg': 'how far foil pitch (nose down) lags foil heave (up), first '
                          'harmonics, in [0, 360); null when either is flat',
    'significant amplitudes': '2 x standard deviation over the settled window (irregular '
                              'seas: the mean of the highest third of the amplitudes)',
    'wave_significant_height_m': '4 x standard deviation of the elevation at the hull',
    'froude_number': 'mean speed / sqrt(g L), L the waterline length',
    'mean_wave_resistance_n': 'mean of the calm-water wave resistance R_W(U) (Michell, the '
                              "hull's table) at the sampled speeds",
    'near_surface_fraction': "fraction of the settled window's time a foil's quarter chord was "
                             'less than one chord below the local free surface',
    'emerged_fraction': "fraction of the settled window's time a foil was out of the water "
                        '(wetted fraction below 1/2)',
    'large_pitch_fraction': "fraction of the settled window's time a foil's pitch relative to "
                            'the hull was beyond pi/4 (thesis 3.3.2)',
    'distance_m': 'net distance through the water along the initial heading, + ahead',
    'track': 'final position over ground (east, north of the start) and the path lengths '
             'over ground and through the water of the whole run',
    'mean speeds over ground / through the water': 'mean magnitude of the velocity',
    'mean_course_deg': 'compass direction of the mean velocity over ground',
    'mean_heading_deg': 'circular mean of the heading (compass)',
    'mean_drift_angle_deg': 'atan2(mean sway, mean surge), + to port',
}
