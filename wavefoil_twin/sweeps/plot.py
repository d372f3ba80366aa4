"""`wavefoil-twin plot SWEEP_RESULT`: the figures of a sweep, drawn as the thesis draws them.

The sweep file's ``plots`` list says what to draw; every entry is one PNG::

    plots:
      - name: fig5_1_speed_vs_frequency      # file name (PNG)
        title: Head waves (thesis Fig. 5.1)
        kind: lines                          # lines | heatmap
        x: waves.frequency_hz                # any column: a swept key or a metric
        y: mean_speed_m_s                    # a column, or a list: one panel each
        series: waves.amplitude_m            # lines: one line per value (optional)
        facet: waves.heading                 # optional: one panel per value
        where: {waves.heading: head}         # optional: keep only these rows
        order: control.pto_damping_n_s_m     # optional: join the points in this order (x)
        marks: {x: [-0.98], y: [1.29], label: perpendiculars}   # optional: dashed guides
        bands: {x: [0.5, 1.0], low: [0.1, 0.25], high: [0.9, 0.9], label: measured}
                                             # optional (lines): a grey bar low-high at each x
      - kind: heatmap                        # 2-D sweeps (foil location, Fig. 5.5)
        x: foils.aft.x_m
        y: foils.fwd.x_m
        z: mean_speed_m_s
        facet: waves.frequency_hz
      - kind: polar                          # speed polar against the wave heading
        x: waves.relative_heading_deg        # beta [deg]: 180 head, 90 beam, 0 following
        y: mean_speed_m_s                    # the radius; series, facet, where, marks as lines

A polar is drawn as sailors draw a boat's speed polar against the true wind angle: the angle is
where the waves come from, seen from the vessel (180 - beta off the bow), head seas at the top,
following seas at the bottom, beam seas (beta = 90, travelling to port, so coming from
starboard) on the right; a half rose, as the port half of a vessel without rudder or current is
the mirror image of the starboard half. ``marks.y`` are dashed rings (e.g. a published speed
band), ``marks.x`` dashed rays at those headings.

Failed cases are left out (gaps); cases that had not converged are drawn with open markers
(lines) or a '*' after the value (heat maps). Without a ``plots`` list one line plot per
metric is drawn against the first swept parameter. Axis labels carry units (from the key's
unit suffix).
"""
from __future__ import annotations

import argparse
import json
import math
import textwrap
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from wavefoil_twin.errors import TwinConfigError, is_number
from wavefoil_twin.files import atomic_path, check_output_dir
from wavefoil_twin.files import label as file_label

PLOT_KEYS = ('name', 'title', 'kind', 'x', 'y', 'z', 'series', 'facet', 'where', 'order', 'marks',
             'bands', 'note')
KINDS = ('lines', 'heatmap', 'polar')
MAX_AUTO_PANELS = 6

# (long label, short symbol) per column; units come from UNIT_SUFFIXES
LABELS: dict[str, tuple[str, str]] = {
    'waves.frequency_hz': ('wave frequency', 'f'),
    'waves.amplitude_m': ('wave amplitude', 'ζ₀'),
    'waves.heading': ('wave heading', ''),
    'waves.relative_heading_deg': ('relative wave heading β (180: head, 0: following)', 'β'),
    'mean_speed_over_ground_m_s': ('mean speed over ground', 'SOG'),
    'waves.significant_height_m': ('significant wave height', 'Hs'),
    'waves.peak_period_s': ('spectral peak period', 'Tp'),
    'mean_speed_m_s': ('mean forward speed', 'U'),
    'speed_drift_m_s': ('speed drift, 2nd minus 1st half', 'ΔU'),
    'relative_speed_drift': ('speed drift / mean speed', 'ΔU/U'),
    'froude_number': ('Froude number U/√(gL)', 'Fn'),
    'wavelength_over_length': ('wavelength / hull length λ/L', 'λ/L'),
    'foils.fwd.x_m': ('forward foil position from LCG', 'x_fwd'),
    'foils.aft.x_m': ('aft foil position from LCG', 'x_aft'),
    'foil.span_m': ('foil span', 's'),
    'foil.chord_m': ('foil chord', 'c'),
    'foil.spring_constant_nm_per_rad': ('foil spring constant', 'k'),
    'control.pto_damping_n_s_m': ('PTO damping', 'c_PTO'),
    'total_mean_power_w': ('mean recovered power, all foils', 'P'),
    'total_mean_thrust_n': ('mean foil thrust, all foils', 'T'),
    'pitch_amplitude_deg': ('hull pitch amplitude', 'η5'),
    'heave_amplitude_m': ('hull heave amplitude', 'η3'),
    'mean_added_resistance_n': ('mean added resistance', 'R_AW'),
    'hull.scale': ('geometric scale', 'scale'),
}
UNIT_SUFFIXES = (('_nm_per_rad', 'N m/rad'), ('_n_s_m', 'N s/m'), ('_rad_s', 'rad/s'),
                 ('_m_s', 'm/s'), ('_kg_m2', 'kg m²'), ('_m2', 'm²'), ('_hz', 'Hz'),
                 ('_deg', 'deg'), ('_rad', 'rad'), ('_kg', 'kg'), ('_w', 'W'), ('_j', 'J'),
                 ('_n', 'N'), ('_m', 'm'), ('_s', 's'), ('_ohm', 'Ω'))


def unit_of(column: str) -> str:
    """The unit of a column from its name's unit suffix ('' if none)."""
    leaf = column.split('.')[-1]
    for suffix, unit in UNIT_SUFFIXES:
        if leaf.endswith(suffix):
            return unit
    return ''


def axis_label(column: str) -> str:
    """'wave frequency [Hz]' for a known column; otherwise the key spelled out with its unit."""
    unit = unit_of(column)
    if column in LABELS:
        text = LABELS[column][0]
    else:
        parts = column.split('.')
        leaf = parts[-1]
        for suffix, _ in UNIT_SUFFIXES:
            if leaf.endswith(suffix):
                leaf = leaf[:-len(suffix)]
                break
        text = ' '.join([*parts[:-1], leaf.replace('_', ' ')])
        if parts[0] == 'foils' and len(parts) == 3:
            text = f'{parts[1]} foil {leaf.replace("_", " ")}'
    return f'{text} [{unit or "-"}]'


def value_label(column: str, value: Any) -> str:
    """Legend/panel text for one value: 'ζ₀ = 0.06 m'."""
    symbol = LABELS.get(column, ('', column.split('.')[-1]))[1]
    unit = unit_of(column)
    text = f'{value:.3g}' if isinstance(value, (int, float)) else str(value)
    if not symbol:
        return text
    return f'{symbol} = {text}{" " + unit if unit else ""}'


# --------------------------------------------------------------------------------------------

def find_result(path: str | Path) -> Path:
    """The results.parquet of a sweep: the file itself, or a sweep output directory."""
    p = Path(path)
    if p.is_dir():
        p = p / 'results.parquet'
    if not p.is_file():
        raise TwinConfigError(f'no sweep result at {str(path)!r} (give a results.parquet or '
                              'the directory `wavefoil-twin sweep --out` wrote)')
    return p


def load_result(path: str | Path) -> tuple[dict[str, list], dict]:
    """(columns as lists, sweep metadata) of a sweep result."""
    import pyarrow.parquet as pq

    from wavefoil_twin.sweeps.store import METADATA_KEY
    table = pq.read_table(find_result(path))
    meta = json.loads((table.schema.metadata or {}).get(METADATA_KEY, b'{}'))
    return {name: table.column(name).to_pylist() for name in table.column_names}, meta


def auto_plots(meta: Mapping, data: Mapping[str, list]) -> list[dict]:
    """One line plot per metric against the first swept parameter (no ``plots`` in the file)."""
    keys = [k for k in meta.get('sweep', {}).get('parameters', []) if k in data]
    if not keys:
        return []
    metrics = [m for m in meta.get('metrics', []) if m in data
               and any(isinstance(v, float) for v in data[m])][:MAX_AUTO_PANELS]
    spec: dict = {'name': 'sweep', 'kind': 'lines', 'x': keys[0], 'y': metrics}
    if len(keys) > 1:
        spec['series'] = keys[1]
    return [spec] if metrics else []


def check_spec(spec: Mapping, data: Mapping[str, list], where: str) -> dict:
    unknown = sorted(set(spec) - set(PLOT_KEYS))
    if unknown:
        raise TwinConfigError(f'{where}: unknown plot key {unknown[0]!r}; allowed: '
                              f'{list(PLOT_KEYS)}')
    kind = spec.get('kind', 'lines')
    if kind not in KINDS:
        raise TwinConfigError(f'{where}: kind must be one of {list(KINDS)}, got {kind!r}')
    needed = ['x', 'y'] + (['z'] if kind == 'heatmap' else [])
    for key in needed:
        if key not in spec:
            raise TwinConfigError(f'{where}: a {kind} plot needs {needed}; {key!r} is missing')
    cols = [spec['x'], *(_as_list(spec['y'])), spec.get('z'), spec.get('series'),
            spec.get('facet'), spec.get('order'), *(spec.get('where') or {})]
    marks = spec.get('marks')
    if marks is not None and (not isinstance(marks, dict)
                              or set(marks) - {'x', 'y', 'label'}):
        raise TwinConfigError(f'{where}: marks takes x, y (values) and label, got {marks!r}')
    _check_bands(spec.get('bands'), kind, where)
    for c in cols:
        if c is not None and c not in data:
            raise TwinConfigError(f'{where}: column {c!r} is not in the result; columns: '
                                  f'{sorted(data)}')
    return {'kind': kind, **spec}


def _check_bands(bands: Any, kind: str, where: str) -> None:
    """``bands``: x, low, high (equal-length lists of numbers, low <= high) and a label."""
    if bands is None:
        return
    form = 'bands takes x, low, high (equal-length lists of numbers, low <= high) and label'
    if kind != 'lines' or not isinstance(bands, dict) or set(bands) - {'x', 'low', 'high',
                                                                       'label'}:
        raise TwinConfigError(f'{where}: {form}, on a lines plot; got {bands!r}'[:300])
    cols = [bands.get(k) for k in ('x', 'low', 'high')]
    if not all(isinstance(c, list) and c and all(is_number(v) for v in c) for c in cols) \
            or len({len(c) for c in cols}) != 1 \
            or any(lo > hi for lo, hi in zip(cols[1], cols[2])):
        raise TwinConfigError(f'{where}: {form}; got {bands!r}'[:300])


def _as_list(v: Any) -> list:
    return list(v) if isinstance(v, (list, tuple)) else [v]


def _rows(data: Mapping[str, list], where: Mapping | None) -> np.ndarray:
    """Indices of the rows that succeeded and match ``where``."""
    n = len(data['case'])
    keep = np.array([s == 'ok' for s in data['status']], dtype=bool) if n else np.zeros(0, bool)
    for col, want in (where or {}).items():
        wants = _as_list(want)
        keep &= np.array([any(_same(v, w) for w in wants) for v in data[col]], dtype=bool)
    return np.flatnonzero(keep)


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    return a == b


def _unique(values: Sequence[Any]) -> list:
    out: list = []
    for v in values:
        if not any(_same(v, u) for u in out):
            out.append(v)
    try:
        return sorted(out)
    except TypeError:
        return out


def plot_result(path: str | Path, out_dir: str | Path | None = None) -> list[Path]:
    """Draw every plot of a sweep result as PNG; returns the files written."""
    import matplotlib
    matplotlib.use('Agg')
    data, meta = load_result(path)
    result = find_result(path)
    out = Path(out_dir) if out_dir is not None else result.parent / 'plots'
    sweep = meta.get('sweep', {})
    specs = sweep.get('plots') or auto_plots(meta, data)
    if not specs:
        raise TwinConfigError(f'{result}: nothing to plot (no plots in the sweep file and no '
                              'numeric metric)')
    specs = [check_spec(raw, data, f'{sweep.get("source", result)}: plots[{i}]')
             for i, raw in enumerate(specs)]
    check_output_dir(out, '--out')
    out.mkdir(parents=True, exist_ok=True)
    # a plot's name is a file-name label: never a path out of the output directory
    names = [file_label(str(spec.get('name', f'plot{i + 1}'))) for i, spec in enumerate(specs)]
    return [draw(spec, data, meta, out / f'{name}.png') for spec, name in zip(specs, names)]


def draw(spec: Mapping, data: Mapping[str, list], meta: Mapping, path: Path) -> Path:
    """One figure (lines or heat map) written as PNG to ``path``."""
    import matplotlib.pyplot as plt
    fig = figure(spec, data, meta)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
    return path


def figure(spec: Mapping, data: Mapping[str, list], meta: Mapping):
    """The matplotlib figure of one checked plot spec: panels per y column and facet value."""
    import matplotlib.pyplot as plt
    rows = _rows(data, spec.get('where'))
    ys = [spec['z']] if spec['kind'] == 'heatmap' else _as_list(spec['y'])
    facet = spec.get('facet')
    facets = _unique([data[facet][i] for i in rows]) if facet else [None]
    if len(ys) > 1 and len(facets) > 1:         # rows: y columns, columns: facet values
        ncols, nrows = len(facets), len(ys)
    else:
        n = len(ys) * len(facets)
        ncols, nrows = min(n, 3), math.ceil(n / 3)
    polar = spec['kind'] == 'polar'
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.4 * ncols + 0.6, 4.2 * nrows + 0.5),
                             squeeze=False, constrained_layout=True,
                             subplot_kw={'projection': 'polar'} if polar else None)
    panels = [(fv, y) for y in ys for fv in facets]
    norm = _shared_norm(data, rows, spec['z']) if spec['kind'] == 'heatmap' else None
    for k, (fv, y) in enumerate(panels):
        ax = axes.flat[k]
        sel = [i for i in rows if facet is None or _same(data[facet][i], fv)]
        if spec['kind'] == 'lines':
            _lines(ax, spec, data, sel, y)
        elif polar:
            _polar(ax, spec, data, sel, y)
        else:
            mesh = _heatmap(ax, spec, data, sel, norm)
            if mesh is not None and (k % ncols == ncols - 1 or k == len(panels) - 1):
                fig.colorbar(mesh, ax=ax, label=axis_label(spec['z']))
        if fv is not None:
            ax.set_title(value_label(facet, fv), fontsize=10)
        if not polar:
            _bands(ax, spec.get('bands'))
            _marks(ax, spec.get('marks'), legend=spec['kind'] == 'lines')
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    if polar and len({unit_of(y) for y in ys}) == 1:     # one unit: one radial scale to compare
        used = list(axes.flat)[:len(panels)]
        lo, hi = min(ax.get_rmin() for ax in used), max(ax.get_rmax() for ax in used)
        for ax in used:
            ax.set_rlim(lo, hi)
    title = spec.get('title') or meta.get('sweep', {}).get('name', '')
    note = spec.get('note') or _default_note(spec, data, rows)
    width = int(11.5 * fig.get_figwidth())          # characters that fit at fontsize 11
    fig.suptitle(textwrap.fill(title, width) + (f'\n{note}' if note else ''), fontsize=11)
    return fig


def _default_note(spec: Mapping, data: Mapping[str, list], rows: np.ndarray) -> str:
    failed = sum(1 for s in data['status'] if s != 'ok')
    open_ = sum(1 for i in rows if data.get('converged', [True] * (i + 1))[i] is False)
    bits = []
    if failed:
        bits.append(f'{failed} failed case(s) left out')
    if open_:
        bits.append('*: not converged' if spec['kind'] == 'heatmap'
                    else 'open markers: not converged')
    if spec['kind'] == 'heatmap' and (spec.get('marks') or {}).get('label'):
        bits.append(f'dashed: {spec["marks"]["label"]}')
    return '; '.join(bits)


def _lines(ax, spec: Mapping, data: Mapping[str, list], sel: Sequence[int], y: str) -> None:
    x, series = spec['x'], spec.get('series')
    order = spec.get('order') or x
    groups = _unique([data[series][i] for i in sel]) if series else [None]
    colors = _colors(len(groups))
    cross_zero = False
    for color, gv in zip(colors, groups):
        idx = [i for i in sel if series is None or _same(data[series][i], gv)]
        conv_col = data.get('converged') or [True] * len(data[x])
        pts = sorted((data[order][i], data[x][i], data[y][i], conv_col[i])
                     for i in idx if data[y][i] is not None and data[x][i] is not None)
        if not pts:
            continue
        xs = np.array([p[1] for p in pts], dtype=float)
        vs = np.array([p[2] for p in pts], dtype=float)
        conv = np.array([p[3] is not False for p in pts])
        label = value_label(series, gv) if series else None
        ax.plot(xs, vs, '-', color=color, label=label, lw=1.6)
        ax.plot(xs[conv], vs[conv], 'o', color=color, ms=4.5)
        ax.plot(xs[~conv], vs[~conv], 'o', mfc='white', mec=color, ms=5)
        cross_zero |= bool(np.nanmin(vs) < 0.0 < np.nanmax(vs))
    if cross_zero:
        ax.axhline(0.0, color='0.5', lw=0.8)
    ax.set_xlabel(axis_label(x))
    ax.set_ylabel(axis_label(y))
    ax.grid(True, alpha=0.3)
    if series and len(groups) > 1:
        ax.legend(fontsize=8, ncol=2 if len(groups) > 6 else 1,
                  title=axis_label(series).split(' [')[0], title_fontsize=8)


def polar_angle_rad(relative_heading_deg) -> np.ndarray:
    """Polar-axes angle [rad] of a relative wave heading beta [deg]: where the waves come
    from, clockwise off the bow (180 - beta), so head seas plot at the top."""
    return np.radians(180.0 - np.asarray(relative_heading_deg, dtype=float))


def _polar(ax, spec: Mapping, data: Mapping[str, list], sel: Sequence[int], y: str) -> None:
    """Speed polar: radius ``y`` against the heading column ``x`` [deg] (see the docstring)."""
    x, series = spec['x'], spec.get('series')
    groups = _unique([data[series][i] for i in sel]) if series else [None]
    conv_col = data.get('converged') or [True] * len(data[x])
    radii = []
    for color, gv in zip(_colors(len(groups)), groups):
        pts = sorted((data[x][i], data[y][i], conv_col[i]) for i in sel
                     if (series is None or _same(data[series][i], gv))
                     and data[y][i] is not None and data[x][i] is not None)
        if not pts:
            continue
        ang = polar_angle_rad([p[0] for p in pts])
        r = np.array([p[1] for p in pts], dtype=float)
        conv = np.array([p[2] is not False for p in pts])
        ax.plot(ang, r, '-', color=color, lw=1.6, label=value_label(series, gv) if series
                else None)
        ax.plot(ang[conv], r[conv], 'o', color=color, ms=4.5)
        ax.plot(ang[~conv], r[~conv], 'o', mfc='white', mec=color, ms=5)
        radii.extend(r[np.isfinite(r)])
    marks = spec.get('marks') or {}
    rings = [float(v) for v in _as_list(marks.get('y') or [])]
    label = marks.get('label')
    for v in rings:
        ax.plot(np.linspace(0.0, math.pi, 181), np.full(181, v), '--', color='0.35', lw=0.9,
                label=label)
        label = None
    for v in _as_list(marks.get('x') or []):
        ax.axvline(float(polar_angle_rad(v)), color='0.35', ls='--', lw=0.9, label=label)
        label = None
    ax.set_theta_zero_location('N')
    ax.set_theta_direction(-1)
    ax.set_thetamin(0.0)
    ax.set_thetamax(180.0)
    ticks = np.arange(0.0, 181.0, 30.0)
    names = {180.0: ' head', 90.0: ' beam', 0.0: ' following'}
    ax.set_thetagrids(180.0 - ticks, [f'{b:g}°{names.get(b, "")}' for b in ticks], fontsize=8)
    values = radii + rings
    hi = max(values) if values else 1.0
    ax.set_rlim(min(0.0, min(values, default=0.0)), 1.08 * hi if hi > 0 else 1.0)
    ax.set_xlabel(axis_label(x), fontsize=9)
    ax.text(-0.1, 0.5, axis_label(y), transform=ax.transAxes, rotation=90, va='center',
            ha='right', fontsize=9)
    ax.grid(True, alpha=0.3)
    if (series and len(groups) > 1) or marks.get('label'):
        ax.legend(fontsize=8, loc='lower right', bbox_to_anchor=(1.1, -0.02),
                  title=axis_label(series).split(' [')[0] if series else None, title_fontsize=8)


def _bands(ax, bands: Mapping | None) -> None:
    """A grey bar from ``low`` to ``high`` at each ``x`` (e.g. a measured range per bin)."""
    if bands:
        ax.vlines(bands['x'], bands['low'], bands['high'], colors='0.6', lw=7, alpha=0.45,
                  label=bands.get('label'), zorder=0)


def _marks(ax, marks: Mapping | None, *, legend: bool) -> None:
    """Dashed guide lines at ``marks.x`` / ``marks.y`` values, in the legend if ``legend``."""
    if not marks:
        return
    label = marks.get('label') if legend else None
    for v in _as_list(marks.get('x') or []):
        ax.axvline(v, color='0.35', ls='--', lw=0.9, label=label)
        label = None
    for v in _as_list(marks.get('y') or []):
        ax.axhline(v, color='0.35', ls='--', lw=0.9, label=label)
        label = None
    if legend and marks.get('label'):
        old = ax.get_legend()
        title = old.get_title().get_text() if old is not None else None
        n = len(ax.get_legend_handles_labels()[0])
        ax.legend(fontsize=8, title=title or None, title_fontsize=8, ncol=2 if n > 7 else 1)


def _colors(n: int) -> list:
    import matplotlib.pyplot as plt
    cmap = plt.get_cmap('viridis' if n > 10 else 'tab10')
    return [cmap(i / max(n - 1, 1)) if n > 10 else cmap(i) for i in range(n)]


def _shared_norm(data: Mapping[str, list], rows: np.ndarray, z: str):
    from matplotlib.colors import Normalize, TwoSlopeNorm
    vals = np.array([data[z][i] for i in rows if data[z][i] is not None], dtype=float)
    vals = vals[np.isfinite(vals)]
    if not vals.size:
        return Normalize(0.0, 1.0)
    lo, hi = float(vals.min()), float(vals.max())
    if lo < 0.0 < hi:
        return TwoSlopeNorm(0.0, lo, hi)
    return Normalize(lo, hi if hi > lo else lo + 1e-12)


def _heatmap(ax, spec: Mapping, data: Mapping[str, list], sel: Sequence[int], norm):
    x, y, z = spec['x'], spec['y'], spec['z']
    xs = _unique([data[x][i] for i in sel])
    ys = _unique([data[y][i] for i in sel])
    if not xs or not ys:
        ax.text(0.5, 0.5, 'no successful case', ha='center', transform=ax.transAxes)
        return None
    grid = np.full((len(ys), len(xs)), np.nan)
    unconv = []
    for i in sel:
        c = next(j for j, v in enumerate(xs) if _same(v, data[x][i]))
        r = next(j for j, v in enumerate(ys) if _same(v, data[y][i]))
        grid[r, c] = np.nan if data[z][i] is None else data[z][i]
        if data.get('converged') and data['converged'][i] is False:
            unconv.append((xs[c], ys[r]))
    cmap = 'RdBu_r' if norm is not None and type(norm).__name__ == 'TwoSlopeNorm' else 'viridis'
    mesh = ax.pcolormesh(np.asarray(xs, float), np.asarray(ys, float), grid, shading='nearest',
                         cmap=cmap, norm=norm)
    if len(xs) * len(ys) <= 100:
        for r, yv in enumerate(ys):
            for c, xv in enumerate(xs):
                v = grid[r, c]
                star = '*' if (xv, yv) in unconv else ''
                ax.text(xv, yv, '×' if np.isnan(v) else f'{v:.2g}{star}', ha='center',
                        va='center', fontsize=7, color='k')
    ax.set_xlabel(axis_label(x))
    ax.set_ylabel(axis_label(y))
    return mesh


# --------------------------------------------------------------------------------------------

def add_plot_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of `wavefoil-twin plot`."""
    parser.add_argument('result', help='a sweep output directory or its results.parquet')
    parser.add_argument('--out', default=None,
                        help='directory for the PNGs (default: <result dir>/plots/)')


def plot_command(args: argparse.Namespace) -> int:
    """Run `wavefoil-twin plot`; prints the files written."""
    for path in plot_result(args.result, args.out):
        print(path)
    return 0
