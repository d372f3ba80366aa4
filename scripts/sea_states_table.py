"""Print the README's sea-state table from a `sea_states_5m` sweep result.

    python scripts/sea_states_table.py out/sweeps/sea_states_5m

One row per (Tp, Hs), one column per relative heading: the mean speed [m/s] and its drift
between the settled window's halves [% of the mean]. Marks: ``<`` / ``>`` below / above the
speeds a 5 m AutoNaut logged at sea in that Hs bin (Tp 5-7 s only; README "At sea scale"),
``s`` outside the model's validity range on surging or speed peaks, ``e`` a foil out of the
water more than 1 % of the time, ``c`` not converged (|drift| above 5 % of the mean).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pyarrow.parquet as pq

HEADINGS = {180.0: 'head', 90.0: 'beam', 0.0: 'following'}
# the speeds logged at sea per Hs bin [m/s] (tests/test_sweep_sea_states.py MEASURED_BAND_M_S)
MEASURED_BAND_M_S = {0.5: (0.10, 0.90), 1.0: (0.25, 0.90), 1.75: (0.40, 0.85),
                     2.5: (0.40, 0.95)}
BAND_PERIODS_S = (5.0, 7.0)
DRIFT_MAX = 0.05


def marks(row: dict) -> str:
    u, hs, tp = row['mean_speed_m_s'], row['waves.significant_height_m'], row['waves.peak_period_s']
    out = ''
    band = MEASURED_BAND_M_S.get(hs) if tp in BAND_PERIODS_S else None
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


def cell(row: dict | None) -> str:
    if row is None:
        return '-'
    if row['status'] != 'ok':
        return f"failed: {row['error']}"[:60]
    m = marks(row)
    return (f"{row['mean_speed_m_s']:.2f} ({100 * row['relative_speed_drift']:+.1f} %)"
            + (f' {m}' if m else ''))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('result', type=Path, help='the sweep\'s --out directory')
    rows = pq.read_table(parser.parse_args(argv).result / 'results.parquet').to_pylist()
    by = {(r['waves.peak_period_s'], r['waves.significant_height_m'],
           r['waves.relative_heading_deg']): r for r in rows}
    seas = sorted({k[:2] for k in by})
    print('| Tp [s] | Hs [m] | ' + ' | '.join(HEADINGS.values()) + ' |')
    print('|---|---|' + '---|' * len(HEADINGS))
    for tp, hs in seas:
        print(f'| {tp:g} | {hs:g} | '
              + ' | '.join(cell(by.get((tp, hs, mu))) for mu in HEADINGS) + ' |')
    ok = [r for r in rows if r['status'] == 'ok']
    counts = {k: sum(1 for r in ok if k in marks(r)) for k in '<>sec'}
    banded = [r for r in ok if r['waves.peak_period_s'] in BAND_PERIODS_S
              and r['waves.significant_height_m'] in MEASURED_BAND_M_S]
    print(f"\n{len(rows)} cases, {len(ok)} ran; not converged: {counts['c']}; "
          f"in the logged band: {len(banded) - counts['<'] - counts['>']} of {len(banded)} "
          f"(below {counts['<']}, above {counts['>']}); outside validity on surging: "
          f"{counts['s']}; a foil emerged: {counts['e']}")
    return 0


if __name__ == '__main__':
    sys.exit(main())
