"""Where a run leaves the range the model was built for, with the figure and the limit.

The twin is the thesis' linear strip theory with submerged thin-aerofoil foils: it holds for
moderate Froude numbers, waves well below breaking, foils under the water, and no surf-riding.
Each check returns its value, the limit and the named source; ``outside`` lists in words the
checks a run failed, for summaries and mission reports.

- Froude number Fn = U / sqrt(g L) <= 0.4: strip theory's slender-body, moderate-speed
  assumption (Salvesen, Tuck and Faltinsen 1970) and the thin-ship wave resistance.
- Wave steepness: regular H / lambda <= 1/7 (the Stokes/Michell breaking limit); irregular
  S_p = 2 pi Hs / (g Tp^2) at most 1/15 for Tp <= 8 s, 1/25 for Tp >= 15 s, linear in Tp between
  (DNV-RP-C205, 2010, sec. 3.5.5.4: the steepest seas that occur).
- Foil emergence: each foil out of the water at most 1 % of the time (the lift, added mass and
  Theodorsen terms are those of a submerged foil).
- Foil pitch: each foil pitched beyond pi/4 (relative to the hull) at most 1 % of the time. The
  thesis' section 3.3.2 (criterion 2) asks for small foil pitch angles, theta < pi/4: its
  linear lift has no dynamic stall or hysteresis, which dominate at large pitch.
- Headway: a settled mean speed astern of at most 0.05 m/s. The strip theory's speed terms and
  the foils (pivoted at their leading edges, the flow from ahead) assume headway; astern a
  spring-held foil turns round. In head seas too steep for the foils' thrust (beyond breaking,
  e.g. Hs 1.75 m, Tp 3 s on the 5 m AutoNaut) the mean added resistance pushes the hull astern.
- Surf-riding (following seas): a surf-riding equilibrium exists where the wave's surge force
  can hold the hull at the wave celerity c against its calm-water resistance, F_x >= R(c)
  (Grim 1951; Spyrou 1996), and IMO MSC.1/Circ.1228 (2007, 4.2.1) warns above
  U = 1.8 sqrt(L) knots (L in m) in following and quartering seas. The thrust at c is left out,
  so the force check is the conservative one for a vessel that surfs on its foils as well.
- Surging: the mean of the hull's wave surge force at most a tenth of its mean resistance. At
  steady speed the first-order wave force has zero mean; a mean appears where the hull's own
  surge excursion samples the force field (first-order force times first-order motion, the
  onset of surf-riding: Spyrou 1996). That is second order in the wave amplitude, and the
  model keeps it while leaving out the other second-order surge forces of the same order (the
  second-order pressure, the moving waterline), so where it carries a noticeable part of the
  resistance the mean speed rests on an incomplete second-order balance. A mean below
  F_s T_e / (pi T) is not counted: the most a zero-mean force of significant amplitude F_s and
  encounter period T_e leaves over a window T that is not a whole number of periods (at a
  standstill the share would otherwise divide that residue by a resistance near zero).
- Speed peaks: the surge speed above Fn 0.4 at most 1 % of the time (the Froude number check
  on the instantaneous speed, as the foil emergence check is on the instantaneous depth).
"""
from __future__ import annotations

import math
from typing import Callable, Mapping

FROUDE_MAX = 0.4
REGULAR_STEEPNESS_MAX = 1.0 / 7.0
EMERGED_FRACTION_MAX = 0.01
SMALL_PITCH_MAX_RAD = math.pi / 4.0    # thesis 3.3.2, criterion 2: theta < pi/4
LARGE_PITCH_FRACTION_MAX = 0.01       # time fraction a foil may pitch beyond it
FAST_FRACTION_MAX = 0.01          # time fraction the surge speed may spend above FROUDE_MAX
SURGING_SHARE_MAX = 0.1           # |mean wave surge force| / mean resistance
STERNWAY_MAX_M_S = 0.05           # a settled mean speed astern beyond this leaves the range
IMO_SURF_RIDING_KNOTS_PER_SQRT_M = 1.8
KNOT_M_S = 1852.0 / 3600.0
# where the linear assumptions hold, the spectral estimate (predict) and the time domain agree
# this well (relative mean speed); a mission report names the reason for every leg beyond it
PREDICTION_AGREEMENT = 0.2


def irregular_steepness_limit(tp_s: float) -> float:
    """DNV-RP-C205 (2010) 3.5.5.4: the limiting average steepness S_p for peak period Tp [s]."""
    if tp_s <= 8.0:
        return 1.0 / 15.0
    if tp_s >= 15.0:
        return 1.0 / 25.0
    return 1.0 / 15.0 + (tp_s - 8.0) / 7.0 * (1.0 / 25.0 - 1.0 / 15.0)


def sea_figures(sea: Mapping, g_m_s2: float) -> dict:
    """Steepness, its limit, the peak period [s] and the deep-water celerity [m/s] of a sea.

    ``sea`` is a checked ``waves`` config block (regular: frequency_hz, amplitude_m; jonswap/pm:
    significant_height_m, peak_period_s).
    """
    if sea.get('type', 'regular') == 'regular':
        period = 1.0 / float(sea['frequency_hz'])
        height = 2.0 * float(sea['amplitude_m'])
        limit = REGULAR_STEEPNESS_MAX
    else:
        period = float(sea['peak_period_s'])
        height = float(sea['significant_height_m'])
        limit = irregular_steepness_limit(period)
    steepness = 2.0 * math.pi * height / (g_m_s2 * period * period)
    return {'steepness': steepness, 'steepness_limit': limit, 'period_s': period,
            'celerity_m_s': g_m_s2 * period / (2.0 * math.pi)}


def _check(value: float, limit: float, source: str) -> dict:
    ok = not (value > limit)            # NaN (no figure) is not a failure
    return {'value': value, 'limit': limit, 'ok': ok, 'source': source}


def assess(*, mean_speed_m_s: float, length_m: float, sea: Mapping, g_m_s2: float,
           surge_force_amplitude_n: float, resistance_n: Callable[[float], float],
           emerged_fractions: Mapping[str, float], heading: str | None = None,
           surging: Mapping[str, float] | None = None,
           large_pitch_fractions: Mapping[str, float] | None = None) -> dict:
    """The validity checks of one run or leg.

    Parameters
    ----------
    mean_speed_m_s : float
        Settled mean forward speed U [m/s].
    length_m : float
        Waterline length L [m].
    sea : mapping
        The ``waves`` block of the run or leg (``heading`` head|following).
    g_m_s2 : float
        Gravitational acceleration [m/s^2].
    surge_force_amplitude_n : float
        Significant amplitude (2 sigma) of the hull's wave surge force [N].
    resistance_n : callable
        Calm-water resistance R(U) [N] of the hull and appendages.
    emerged_fractions : mapping of str to float
        Per foil, the fraction of the settled time it was out of the water.
    heading : str or None
        'following' when the waves travel within 90 deg of the heading, else 'head'
        (``sim.model.sea_axis``); None: the sea's ``heading``.
    surging : mapping or None
        The settled window's ``mean_wave_surge_force_n`` [N], ``mean_resistance_n`` [N],
        ``fast_fraction`` (time fraction above Fn 0.4), ``peak_speed_m_s`` [m/s],
        ``peak_froude``, ``encounter_frequency_rad_s`` and ``window_s`` [s]
        (``surging_figures``); None: no ``surging`` and ``speed_peaks`` checks.
    large_pitch_fractions : mapping of str to float or None
        Per foil, the fraction of the settled time its pitch relative to the hull was beyond
        ``SMALL_PITCH_MAX_RAD``; None: no foils to check.

    Returns
    -------
    dict
        ``froude_number``, ``wave_steepness``, ``foil_emergence`` and ``foil_pitch`` (per
        foil), ``headway`` (the value is -U), ``surf_riding``, and with ``surging`` the
        ``surging`` and ``speed_peaks`` checks, each with value, limit, ok and source;
        ``outside``: one line per failed check.
    """
    from wavefoil_twin.sim.metrics import froude_number
    U = mean_speed_m_s
    fn = froude_number(U, length_m, g_m_s2)
    s = sea_figures(sea, g_m_s2)
    out = {
        'froude_number': _check(fn, FROUDE_MAX, 'strip theory, moderate speed (STF 1970)'),
        'wave_steepness': _check(s['steepness'], s['steepness_limit'],
                                 'breaking limit H/lambda 1/7' if sea.get('type', 'regular')
                                 == 'regular' else 'DNV-RP-C205 3.5.5.4'),
        'foil_emergence': {f: _check(v, EMERGED_FRACTION_MAX, 'submerged-foil model')
                           for f, v in emerged_fractions.items()},
        'foil_pitch': {f: _check(v, LARGE_PITCH_FRACTION_MAX,
                                 'thesis 3.3.2: theta < pi/4, linear lift without dynamic stall')
                       for f, v in (large_pitch_fractions or {}).items()},
        # the strip theory's speed terms and the foils, pivoted at their leading edges with
        # the flow from ahead, assume headway; astern a spring-held foil turns round
        'headway': _check(-U, STERNWAY_MAX_M_S,
                          'strip theory and foil model with the flow from the bow'),
        'surf_riding': surf_riding(U, length_m, s['celerity_m_s'],
                                   heading or sea.get('heading', 'head'),
                                   surge_force_amplitude_n, resistance_n),
    }
    if surging is not None:
        out.update(_surging_checks(surging, surge_force_amplitude_n))
    outside = []
    if not out['froude_number']['ok']:
        outside.append(f'Froude number {fn:.2f} above {FROUDE_MAX} (strip theory)')
    if not out['wave_steepness']['ok']:
        outside.append(f"wave steepness {s['steepness']:.3f} above "
                       f"{s['steepness_limit']:.3f} ({out['wave_steepness']['source']})")
    if not out['headway']['ok']:
        outside.append(f'mean speed {U:.3f} m/s: sternway ({out["headway"]["source"]})')
    for f, c in out['foil_emergence'].items():
        if not c['ok']:
            outside.append(f"foil {f} out of the water {100 * c['value']:.1f} % of the time")
    for f, c in out['foil_pitch'].items():
        if not c['ok']:
            outside.append(f"foil {f} pitched beyond 45 deg {100 * c['value']:.1f} % of the "
                           f"time ({c['source']})")
    if out['surf_riding']['possible']:
        outside.append(out['surf_riding']['note'])
    if 'surging' in out and not out['surging']['ok']:
        c = out['surging']
        outside.append(f"surging: the mean wave surge force {c['mean_wave_surge_force_n']:.1f} N"
                       f" is {100 * c['value']:.0f} % of the mean resistance "
                       f"{c['mean_resistance_n']:.1f} N (limit {100 * c['limit']:.0f} %; "
                       f"second-order, {c['source']})")
    if 'speed_peaks' in out and not out['speed_peaks']['ok']:
        c = out['speed_peaks']
        outside.append(f"surge speed above Fn {FROUDE_MAX} {100 * c['value']:.1f} % of the "
                       f"time (peak {c['peak_speed_m_s']:.2f} m/s, Fn {c['peak_froude']:.2f})")
    out['outside'] = outside
    return out


def surging_figures(force_n, resistance_n, speed_m_s, length_m: float, g_m_s2: float, *,
                    encounter_frequency_rad_s: float, window_s: float) -> dict:
    """The ``surging`` input of ``assess`` from a settled window's samples.

    ``force_n``, ``resistance_n`` and ``speed_m_s`` are the window's wave surge force [N],
    resistance [N] and surge speed [m/s] (equal-length arrays, uniform samples);
    ``encounter_frequency_rad_s`` its mean encounter frequency, ``window_s`` its length [s].
    """
    import numpy as np
    u = np.asarray(speed_m_s, dtype=float)
    fast = FROUDE_MAX * math.sqrt(g_m_s2 * length_m)
    return {'encounter_frequency_rad_s': float(encounter_frequency_rad_s),
            'window_s': float(window_s),
            'mean_wave_surge_force_n': float(np.mean(force_n)),
            'mean_resistance_n': float(np.mean(resistance_n)),
            'fast_fraction': float(np.mean(u > fast)), 'peak_speed_m_s': float(u.max()),
            'peak_froude': float(u.max()) / math.sqrt(g_m_s2 * length_m)}


def _surging_checks(f: Mapping[str, float], surge_force_amplitude_n: float) -> dict:
    r, mean = f['mean_resistance_n'], f['mean_wave_surge_force_n']
    share = abs(mean) / r if r > 0.0 else math.nan
    surging = _check(share, SURGING_SHARE_MAX,
                     'linear wave loads: zero mean at steady speed (Spyrou 1996)')
    # a finite window's residue of a zero-mean force: F_s T_e / (pi T)
    we, window = f['encounter_frequency_rad_s'], f['window_s']
    floor = surge_force_amplitude_n * 2.0 / (we * window) if we > 0.0 and window > 0.0 \
        else 0.0
    if abs(mean) <= floor:
        surging['ok'] = True
    surging.update(mean_wave_surge_force_n=mean, mean_resistance_n=r, residue_n=floor)
    peaks = _check(f['fast_fraction'], FAST_FRACTION_MAX,
                   'strip theory, moderate speed (STF 1970), on the instantaneous speed')
    peaks.update(peak_speed_m_s=f['peak_speed_m_s'], peak_froude=f['peak_froude'])
    return {'surging': surging, 'speed_peaks': peaks}


def surf_riding(speed_m_s: float, length_m: float, celerity_m_s: float, heading: str,
                surge_force_amplitude_n: float,
                resistance_n: Callable[[float], float]) -> dict:
    """Whether the sea can carry the hull at its wave speed, from c, U and the surge force.

    Returns a dict with the celerity c [m/s], U/c, the IMO threshold speed [m/s], R(c) [N],
    the surge force [N], ``possible`` (following seas with F_x >= R(c)) and a one-line note.
    """
    imo = IMO_SURF_RIDING_KNOTS_PER_SQRT_M * math.sqrt(length_m) * KNOT_M_S
    r_c = float(resistance_n(celerity_m_s))
    force = float(surge_force_amplitude_n)
    following = heading == 'following'
    possible = bool(following and force >= r_c)
    if not following:
        note = 'no surf-riding: the waves do not come from astern'
    elif possible:
        note = (f'surf-riding possible: wave surge force {force:.0f} N >= calm-water '
                f'resistance {r_c:.0f} N at the celerity {celerity_m_s:.2f} m/s '
                f'(U/c = {speed_m_s / celerity_m_s:.2f})')
    else:
        note = (f'no surf-riding: wave surge force {force:.0f} N < resistance {r_c:.0f} N at '
                f'the celerity {celerity_m_s:.2f} m/s; U/c = {speed_m_s / celerity_m_s:.2f}, '
                f'IMO threshold {imo:.2f} m/s')
    return {'celerity_m_s': celerity_m_s, 'speed_over_celerity': speed_m_s / celerity_m_s,
            'imo_threshold_m_s': imo, 'above_imo_threshold': bool(following and speed_m_s > imo),
            'resistance_at_celerity_n': r_c, 'surge_force_n': force, 'possible': possible,
            'note': note}


def hull_stepper(steppers):
    """The run's hull stepper (it knows L, g and R(U)), or None for a model without one."""
    from wavefoil_twin.core.hull import HullStepper
    return next((s for s in steppers if isinstance(s, HullStepper)), None)


def assess_settled(ts, sel, summary: Mapping, hull, sea: Mapping) -> dict:
    """``assess`` for a run's settled window ``sel`` (a boolean mask of ``ts.t_s``)."""
    from wavefoil_twin.core.signals import HULL
    from wavefoil_twin.sim.model import sea_axis
    force = ts[HULL.wave_surge_force_n][sel]
    length = hull.p.resistance.length_m
    t = ts.t_s[sel]
    surging = surging_figures(
        force, ts[HULL.resistance_n][sel], ts[HULL.surge_speed_m_s][sel], length,
        hull.p.g_m_s2, encounter_frequency_rad_s=float(ts[HULL.encounter_frequency_rad_s][sel]
                                                       .mean()),
        window_s=float(t[-1] - t[0])) if force.size > 1 else None
    # a regular wave's surge force is a sine: its amplitude is sqrt(2) sigma; a spectrum's
    # significant amplitude 2 sigma
    sigmas = math.sqrt(2.0) if sea.get('type', 'regular') == 'regular' else 2.0
    return assess(
        mean_speed_m_s=summary['mean_speed_m_s'], length_m=length,
        sea=sea, g_m_s2=hull.p.g_m_s2,
        surge_force_amplitude_n=sigmas * float(force.std()) if force.size > 1 else 0.0,
        resistance_n=hull.calm_water_resistance_n,
        emerged_fractions={f: m['emerged_fraction'] for f, m in summary['foils'].items()
                           if 'emerged_fraction' in m},
        large_pitch_fractions={f: m['large_pitch_fraction']
                               for f, m in summary['foils'].items()},
        heading=sea_axis(sea, hull.p.initial_yaw_rad)[0], surging=surging)
