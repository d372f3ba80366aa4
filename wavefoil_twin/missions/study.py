"""Station keeping by circling against damping-based hold (the thesis' proposal, 5.6.6).

AutoNauts keep station by sailing circles about the point. The thesis proposes to hold
instead: face the waves in hybrid mode and raise the PTO damping until the thrust only just
balances the drift, so the vessel stays put and recovers energy. The study runs the mission
pair ``config/missions/station_circle.yaml`` and ``station_hold.yaml`` (same vessel, sea,
tidal stream, point and radius; they differ in the method and the command) and prints, per
method, what the report's navigation metrics say over the kept window: the mean and maximum
distance from the point, whether it stayed inside the radius, the energy recovered and its mean
power, and the distance sailed over ground::

    python -m wavefoil_twin.missions.study                  # ~2 min of wall time
    python -m wavefoil_twin.missions.study --duration 60 --current 0.1

(on the engine: a mission sails the same legs through the node graph, tests/
test_mission_navigation.py).
"""
from __future__ import annotations

import argparse
import copy
import sys
from typing import Sequence

from wavefoil_twin.errors import EXIT_BAD_INPUT, TwinConfigError
from wavefoil_twin.files import load_yaml_mapping, to_json
from wavefoil_twin.missions.spec import Mission, find_mission, mission_from_dict

PAIR = ('station_circle.yaml', 'station_hold.yaml')
COLUMNS = (('method', 'method', '{}'), ('end', 'end reason', '{}'),
           ('mean_m', 'mean distance [m]', '{:.2f}'), ('max_m', 'max distance [m]', '{:.2f}'),
           ('inside', 'inside radius', '{}'), ('energy_j', 'energy recovered [J]', '{:.2f}'),
           ('power_w', 'mean power [W]', '{:.4f}'), ('sailed_m', 'distance sailed [m]',
                                                     '{:.1f}'))


def study_missions(files: Sequence[str] = PAIR, *, duration_s: float | None = None,
                   current_m_s: float | None = None,
                   overrides: Sequence[str] = ()) -> list[Mission]:
    """The study's missions, validated; ``duration_s`` sets every station leg's kept time
    and time limit alike, ``current_m_s`` its current's speed."""
    missions = []
    for name in files:
        path = find_mission(name)
        data = copy.deepcopy(load_yaml_mapping(path, 'mission file'))
        if duration_s is not None:
            for leg in data.get('legs') or []:
                if isinstance(leg, dict) and isinstance(leg.get('station_keep'), dict):
                    leg['station_keep']['duration_s'] = duration_s
                    leg['time_limit_s'] = duration_s
        if current_m_s is not None:
            for leg in data.get('legs') or []:
                if isinstance(leg, dict) and isinstance(leg.get('station_keep'), dict):
                    leg['current'] = {**dict(leg.get('current') or {}), 'speed_m_s': current_m_s}
        missions.append(mission_from_dict(data, source=str(path), base_dir=path.parent,
                                          overrides=overrides))
    return missions


def station_row(summary_leg: dict) -> dict:
    """One table row from a station_keep leg's metrics (report.leg_metrics)."""
    nav = summary_leg['navigation']
    st = nav['station']
    kept = st['kept_s']
    return {'method': st['method'], 'end': nav['end_reason'], 'mean_m': st['mean_distance_m'],
            'max_m': st['max_distance_m'], 'inside': st['within_radius'],
            'energy_j': st['energy_kept_j'],
            'power_w': st['energy_kept_j'] / kept if kept > 0 else 0.0,
            'sailed_m': nav['distance_sailed_m'], 'kept_s': kept, 'radius_m': st['radius_m']}


def run_study(missions: Sequence[Mission]) -> list[dict]:
    """Run each mission on the engine; one row per station_keep leg (``station_row``)."""
    from wavefoil_twin.missions.runner import MissionRunner
    rows = []
    for mission in missions:
        result = MissionRunner(mission).run()
        if not result.complete:
            raise RuntimeError(f'{mission.name}: {result.error}')
        rows += [{'mission': mission.name, **station_row(r.metrics)} for r in result.legs
                 if r.leg.kind == 'station_keep']
    return rows


def format_table(rows: Sequence[dict]) -> str:
    """The rows as a Markdown table."""
    head = '| ' + ' | '.join(title for _, title, _ in COLUMNS) + ' |'
    rule = '|' + '|'.join('---' for _ in COLUMNS) + '|'
    body = ['| ' + ' | '.join('-' if row[key] is None else fmt.format(row[key])
                              for key, _, fmt in COLUMNS) + ' |' for row in rows]
    return '\n'.join([head, rule, *body])


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog='python -m wavefoil_twin.missions.study',
                                     description=__doc__.split('\n\n')[0])
    parser.add_argument('missions', nargs='*', default=list(PAIR),
                        help='mission files (default: the circle / hold pair)')
    parser.add_argument('--duration', type=float, default=None,
                        help='station time kept and time limit [s] (default: the files\')')
    parser.add_argument('--current', type=float, default=None,
                        help='the tidal stream\'s speed [m/s] (default: the files\')')
    parser.add_argument('--set', dest='overrides', action='append', default=[],
                        metavar='KEY=VALUE', help='vessel config override (repeatable)')
    parser.add_argument('--json', action='store_true', help='print the rows as JSON')
    args = parser.parse_args(argv)
    try:
        if args.duration is not None and not args.duration > 0:
            raise TwinConfigError(f'--duration must be > 0 s, got {args.duration!r}')
        missions = study_missions(args.missions, duration_s=args.duration,
                                  current_m_s=args.current, overrides=args.overrides)
    except TwinConfigError as exc:
        print(f'wavefoil-twin: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    rows = run_study(missions)
    print(to_json(rows) if args.json else format_table(rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
