"""Print the README's sea-state table from a `sea_states_5m` sweep result.

    python scripts/sea_states_table.py out/sweeps/sea_states_5m

One row per (Tp, Hs), one column per relative heading: the mean speed [m/s] and its drift
between the settled window's halves [% of the mean]. Marks: ``<`` / ``>`` below / above the
speeds a 5 m AutoNaut logged at sea in that Hs bin (Tp 5-7 s only; README "At sea scale"; the
bars the sweep's ``speed_vs_hs`` plot draws, read from the result),
``s`` outside the model's validity range on surging or speed peaks, ``e`` a foil out of the
water more than 1 % of the time, ``c`` not converged (|drift| above 5 % of the mean).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pyarrow.parquet as pq

from wavefoil_twin.sweeps.plot import load_result

HEADINGS = {180.0: 'head', 90.0: 'beam', 0.0: 'following'}
BAND_PERIODS_S = (5.0, 7.0)       # the logs' Tp is about 4-8 s (README, "At sea scale")
DRIFT_MAX = 0.05


def measured_band(result: Path) -> dict[float, tuple[float, float]]:
    """Hs [m] -> (low, high) [m/s]: the ``bands`` of the result's ``speed_vs_hs`` plot."""
    _, meta = load_result(result)
    plot = next(p for p in meta['sweep']['plots'] if p['name'] == 'speed_vs_hs')
    b = plot['bands']
    return {float(x): (lo, hi) for x, lo, hi in zip(b['x'], b['low'], b['high'])}


def marks(row: dict, bands: dict[float, tuple[float, float]]) -> str:
    u, hs, tp = row['mean_speed_m_s'], row['waves.significant_height_m'], row['waves.peak_period_s']
    out = ''
    band = bands.get(hs) if tp in BAND_PERIODS_S else None
    if band is not None:
        out += '<' if u < band[0] else '>' if u > band[1] else ''
    lines = row.get('validity_outside') or ''
    if 'surging' in lines or 'surge speed above' in lines:
        out += 's'
    if 'out of the water' in lines:
        out += 'e'
    if abs(row['relative_speed_drift']) > DRIFT_MAX:
        out += 'c'
    return out


def cell(row: dict | None, bands: dict[float, tuple[float, float]]) -> str:
    if row is None:
        return '-'
    if row['status'] != 'ok':
        return f"failed: {row['error']}"[:60]
    m = marks(row, bands)
    return (f"{row['mean_speed_m_s']:.2f} ({100 * row['relative_speed_drift']:+.1f} %)"
            + (f' {m}' if m else ''))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('result', type=Path, help='the sweep\'s --out directory')
    result = parser.parse_args(argv).result
    rows = pq.read_table(result / 'results.parquet').to_pylist()
    bands = measured_band(result)
    by = {(r['waves.peak_period_s'], r['waves.significant_height_m'],
           r['waves.relative_heading_deg']): r for r in rows}
    seas = sorted({k[:2] for k in by})
    print('| Tp [s] | Hs [m] | ' + ' | '.join(HEADINGS.values()) + ' |')
    print('|---|---|' + '---|' * len(HEADINGS))
    for tp, hs in seas:
        print(f'| {tp:g} | {hs:g} | '
              + ' | '.join(cell(by.get((tp, hs, mu)), bands) for mu in HEADINGS) + ' |')
    ok = [r for r in rows if r['status'] == 'ok']
    counts = {k: sum(1 for r in ok if k in marks(r, bands)) for k in '<>sec'}
    banded = [r for r in ok if r['waves.peak_period_s'] in BAND_PERIODS_S
              and r['waves.significant_height_m'] in bands]
    print(f"\n{len(rows)} cases, {len(ok)} ran; not converged: {counts['c']}; "
          f"in the logged band: {len(banded) - counts['<'] - counts['>']} of {len(banded)} "
          f"(below {counts['<']}, above {counts['>']}); outside validity on surging: "
          f"{counts['s']}; a foil emerged: {counts['e']}")
    return 0


if __name__ == '__main__':
    sys.exit(main())
