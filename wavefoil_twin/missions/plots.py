"""A mission's PNG plots: speed, motions, foils, power, waves and an overview, legs shaded.

matplotlib's Agg canvas is used directly (headless, no pyplot state). Running means are over
10 s x sqrt(hull.scale); the flapping phase is ``metrics.flapping_phase_series_deg``, the same
lag of pitch behind heave as the reports' ``flapping_phase_deg``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Sequence

import numpy as np

from wavefoil_twin.core.signals import CONTROL, HULL, WAVE, foil_signals, pto_signals
from wavefoil_twin.files import atomic_path
from wavefoil_twin.sim import metrics
from wavefoil_twin.sim.engine import TimeSeries

if TYPE_CHECKING:
    from wavefoil_twin.missions.runner import LegRecord, MissionResult

MAX_PLOT_POINTS = 20000
LEG_COLOURS = ('#dbe9f6', '#fbe3d0', '#dff0d8', '#eadcf3', '#f8f3cf')


@dataclass(frozen=True)
class _Data:
    """What every panel draws from: the series, its decimated time axis and the foils."""

    ts: TimeSeries
    t: np.ndarray               # decimated, in the axis unit (s or min)
    sl: slice                   # the decimation
    window_s: float             # running-mean window
    foils: tuple[str, ...]


def _figure(n_rows: int, title: str, height_per_row: float = 2.6):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(11, 0.8 + height_per_row * n_rows), layout='constrained')
    FigureCanvasAgg(fig)
    axes = fig.subplots(n_rows, 1, sharex=True, squeeze=False)[:, 0]
    fig.suptitle(title)
    return fig, axes


def _shade_legs(ax, legs: Sequence['LegRecord'], label: bool) -> None:
    for i, rec in enumerate(legs):
        ax.axvspan(rec.t_start_s, rec.t_end_s, color=LEG_COLOURS[i % len(LEG_COLOURS)],
                   alpha=0.6, lw=0, zorder=0)
        ax.axvline(rec.t_start_s, color='0.4', lw=0.8, ls='--', zorder=1)
        if label:
            text = f'{rec.leg.index + 1}: {rec.leg.name}\n{rec.leg.command.label}'
            ax.text(0.5 * (rec.t_start_s + rec.t_end_s), 1.02, text, ha='center', va='bottom',
                    fontsize=7, transform=ax.get_xaxis_transform(), clip_on=False)
    if legs:
        ax.axvline(legs[-1].t_end_s, color='0.4', lw=0.8, ls='--', zorder=1)


def _decimate(n: int) -> slice:
    return slice(None, None, max(1, math.ceil(n / MAX_PLOT_POINTS)))


def _window_mean(t: np.ndarray, cumulative: np.ndarray, window_s: float) -> np.ndarray:
    """d/dt of a cumulative signal averaged over the trailing ``window_s`` seconds."""
    t_back = np.maximum(t - window_s, t[0])
    c_back = np.interp(t_back, t, cumulative)
    span = t - t_back
    with np.errstate(invalid='ignore', divide='ignore'):
        return np.where(span > 0, (cumulative - c_back) / np.where(span > 0, span, 1.0), 0.0)


# -- panels: each draws one axis ------------------------------------------------------------------
def _speed(ax, d: _Data) -> None:
    ax.plot(d.t, d.ts[HULL.surge_speed_m_s][d.sl], lw=0.6, color='C0', label='surge speed U')
    # the mean of U itself: the displacement along x would turn negative on a leg home
    t, u = d.ts.t_s, d.ts[HULL.surge_speed_m_s]
    run = np.concatenate(([0.0], np.cumsum(0.5 * (u[1:] + u[:-1]) * np.diff(t))))
    ax.plot(d.t, _window_mean(t, run, d.window_s)[d.sl], lw=1.4,
            color='C3', label=f'{d.window_s:.0f} s running mean of U')
    hold = d.ts[CONTROL.speed_setpoint_m_s][d.sl]      # NaN where no speed is held
    if np.isfinite(hold).any():
        ax.plot(d.t, hold, color='k', lw=1.0, ls=':', label='speed setpoint')
    ax.axhline(0.0, color='0.5', lw=0.5)
    ax.set_ylabel('speed [m/s]')


def _heave(ax, d: _Data) -> None:
    ax.plot(d.t, d.ts[HULL.heave_m][d.sl], lw=0.6, color='C0', label='heave eta3')
    ax.set_ylabel('heave [m]')


def _pitch(ax, d: _Data) -> None:
    ax.plot(d.t, np.degrees(d.ts[HULL.pitch_rad][d.sl]), lw=0.6, color='C1',
            label='pitch eta5 (bow down +)')
    ax.set_ylabel('pitch [deg]')


def _foil_pitch(ax, d: _Data) -> None:
    for i, f in enumerate(d.foils):
        ax.plot(d.t, np.degrees(d.ts[foil_signals(f).pitch_rad][d.sl]), lw=0.6, color=f'C{i}',
                label=f'{f} foil pitch theta')
    ax.set_ylabel('foil pitch [deg]')


def _flapping(ax, d: _Data) -> None:
    for i, f in enumerate(d.foils):
        phase = metrics.flapping_phase_series_deg(d.ts.t_s, d.ts[foil_signals(f).pitch_rad],
                                                  d.ts[foil_signals(f).z_m], d.window_s)
        if phase is None:
            continue
        phase = phase[d.sl]
        phase[1:][np.abs(np.diff(phase)) > 180.0] = np.nan     # no lines across 0/360
        ax.plot(d.t, phase, lw=1.0, color=f'C{i}', label=f'{f} foil: pitch lag behind heave')
    ax.set_ylim(0, 360)
    ax.set_yticks([0, 90, 180, 270, 360])
    ax.set_ylabel('flapping phase [deg]')


def _power(ax, d: _Data) -> None:
    for i, f in enumerate(d.foils):
        key = pto_signals(f).energy_j
        if key in d.ts:
            ax.plot(d.t, _window_mean(d.ts.t_s, d.ts[key], d.window_s)[d.sl], lw=1.0,
                    color=f'C{i}', label=f'{f} PTO ({d.window_s:.0f} s mean)')
    ax.set_ylabel('electrical power [W]')


def _energy(ax, d: _Data) -> None:
    total = np.zeros_like(d.ts.t_s)
    for i, f in enumerate(d.foils):
        key = pto_signals(f).energy_j
        if key in d.ts:
            total = total + d.ts[key]
            ax.plot(d.t, d.ts[key][d.sl], lw=1.0, color=f'C{i}', label=f'{f} PTO')
    ax.plot(d.t, total[d.sl], lw=1.4, color='k', label='total')
    ax.set_ylabel('energy [J]')


def _waves(ax, d: _Data) -> None:
    ax.plot(d.t, d.ts[WAVE.elevation_m][d.sl], lw=0.5, color='C0',
            label='elevation at the LCG zeta')
    ax.set_ylabel('wave elevation [m]')


Panel = Callable[[object, _Data], None]
FIGURES: dict[str, tuple[str, list[Panel]]] = {
    'speed': ('surge speed', [_speed]),
    'motions': ('heave and pitch', [_heave, _pitch]),
    'foils': ('foil pitch and flapping phase', [_foil_pitch, _flapping]),
    'power': ('PTO power and cumulative energy', [_power, _energy]),
    'waves': ('wave elevation at the hull', [_waves]),
    'overview': ('overview', [_speed, _heave, _pitch, _foil_pitch, _power, _energy, _waves]),
}


def _scaled(rec: 'LegRecord', k: float):
    """A leg record with its times divided by ``k`` (for a minutes axis)."""
    return replace(rec, t_start_s=rec.t_start_s / k, t_end_s=rec.t_end_s / k)


def _title(result: 'MissionResult') -> str:
    title = f"mission {result.mission.name!r} on {result.mission.vessel_cfg.get('name', '')}"
    return title if result.complete else title + f' (INCOMPLETE: {result.error})'


def _draw(path: Path, title: str, panels: Sequence[Panel], d: _Data, legs, xlabel: str):
    fig, axes = _figure(len(panels), title, height_per_row=1.9 if len(panels) > 3 else 2.6)
    for j, (ax, panel) in enumerate(zip(axes, panels)):
        _shade_legs(ax, legs, label=j == 0)
        panel(ax, d)
        ax.grid(True, lw=0.3, alpha=0.6)
        ax.legend(loc='upper right', fontsize=7, ncol=3, framealpha=0.8)
    axes[-1].set_xlabel(xlabel)
    axes[-1].set_xlim(d.t[0], max(d.t[-1], legs[-1].t_end_s if legs else d.t[-1]))
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110)


def plot_mission(result: 'MissionResult', out_dir: str | Path) -> dict[str, Path]:
    """speed.png, motions.png, foils.png, power.png, waves.png and overview.png."""
    ts = result.timeseries
    minutes = ts.t_s[-1] > 1200
    k = 60.0 if minutes else 1.0
    sl = _decimate(ts.t_s.size)
    scale = dict(result.mission.vessel_cfg.get('hull') or {}).get('scale', 1.0)
    d = _Data(ts=ts, t=ts.t_s[sl] / k, sl=sl, window_s=10.0 * math.sqrt(scale),
              foils=tuple(metrics.foil_ids(ts)))
    legs = [_scaled(r, k) for r in result.legs]
    title = _title(result)
    paths: dict[str, Path] = {}
    for name, (what, panels) in FIGURES.items():
        paths[name] = Path(out_dir) / f'{name}.png'
        _draw(paths[name], f'{title}: {what}', panels, d, legs,
              'time [min]' if minutes else 'time [s]')
    return paths
