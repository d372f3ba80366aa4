"""`wavefoil-twin bench engine`: wall time and real-time factor of 60 s runs of FLEUR in its three
modes and of the 5 m vessel manoeuvring in an oblique sea (``CASES``)."""
from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.sim import engine
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_vessel

GOAL_REAL_TIME_FACTOR = 60.0
GOAL_GRAPH_START_UP_S = 3.0       # issue 17

# (case, config, --set overrides, dt [s]): FLEUR's three modes and an open-water manoeuvring
# case, the 5 m vessel turning on a 10 deg rudder in an oblique regular sea (waves from 45 deg
# off the bow), which exercises the sway-yaw model, the rudder and the lateral wave forces
CASES = (
    ('propulsion', 'fleur', ('control.mode=propulsion',), 0.01),
    ('recovery', 'fleur', ('control.mode=recovery',), 0.01),
    ('hybrid', 'fleur', ('control.mode=hybrid', 'control.speed_setpoint_m_s=0.3'), 0.01),
    ('manoeuvring', 'autonaut5m', ('waves.relative_heading_deg=135', 'rudder.angle_deg=10'),
     0.015),
)
WARM_UP_STEPS = 2          # run first in each interpreter: imports, caches, compiled kernels


def bench_engine(duration_s: float = 60.0, repeats: int = 3) -> dict:
    """Best of ``repeats`` runs per case; prints the figures and the ratio to the goal.

    Returns per case the best wall time [s] and the real-time factor, and at the top level
    those of the last case.
    """
    out: dict = {}
    for case, config, sets, dt_s in CASES:
        cfg = load_config(config, list(sets))
        t0 = time.perf_counter()
        engine.run(build_vessel(cfg).steppers, WARM_UP_STEPS * dt_s, dt_s)
        warm = time.perf_counter() - t0
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            vessel = build_vessel(cfg)
            t1 = time.perf_counter()
            engine.run(vessel.steppers, duration_s, dt_s)
            times.append(time.perf_counter() - t1)
            build = t1 - t0
        best = min(times)
        rtf = duration_s / best
        out[case] = {'wall_time_s': best, 'real_time_factor': rtf}
        print(f'engine {config} {case:11s}: {duration_s:.0f} s at dt {dt_s} in {best:.3f} s '
              f'wall ({rtf:.1f}x real time, goal {GOAL_REAL_TIME_FACTOR:.0f}x: ratio '
              f'{rtf / GOAL_REAL_TIME_FACTOR:.2f}); set-up {build:.3f} s, first '
              f'{WARM_UP_STEPS} steps {warm:.3f} s')
    out.update(out[CASES[-1][0]])
    return out


# Run in a child interpreter with PYTHONPATH set to a checkout: the same timing for this tree
# and an older one. Checkouts from before the sim/ package kept these modules at the top level.
# A warm-up run of a few steps comes first (imports, lazily built tables, compiled kernels
# loaded from their cache), timed on its own.
_CHILD = r'''
import importlib, json, sys, time
where = sys.argv[5]
load_config = importlib.import_module(where + '.config').load_config
build_vessel = importlib.import_module(where + '.model').build_vessel
engine = importlib.import_module(where + '.engine')
config, duration, dt, sets = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), \
    json.loads(sys.argv[4])
t0 = time.perf_counter()
engine.run(build_vessel(load_config(config, sets)).steppers, int(sys.argv[6]) * dt, dt)
warm = time.perf_counter() - t0
vessel = build_vessel(load_config(config, sets))
t0, c0 = time.perf_counter(), time.process_time()
engine.run(vessel.steppers, duration, dt)
print(json.dumps([time.perf_counter() - t0, time.process_time() - c0, warm]))
'''


def _child_wall_s(tree: str, config: str, duration_s: float, dt_s: float,
                  sets: tuple[str, ...]) -> tuple[float, float, float]:
    """(wall time and CPU time of the timed run, wall time of the warm-up) [s] in a fresh
    interpreter on ``tree``."""
    env = {**os.environ, 'PYTHONPATH': tree, 'OPENBLAS_NUM_THREADS': '1'}
    where = 'wavefoil_twin.sim' if (Path(tree) / 'wavefoil_twin' / 'sim').is_dir() \
        else 'wavefoil_twin'
    out = subprocess.run([sys.executable, '-c', _CHILD, config, repr(duration_s), repr(dt_s),
                          json.dumps(list(sets)), where, str(WARM_UP_STEPS)], env=env,
                         cwd=tree, capture_output=True, text=True, timeout=900,
                         stdin=subprocess.DEVNULL)
    if out.returncode != 0:
        raise TwinConfigError(f'bench engine --baseline {tree!r}: the run failed: '
                              f'{out.stderr.strip().splitlines()[-1:]}')
    wall, cpu, warm = json.loads(out.stdout.strip().splitlines()[-1])
    return float(wall), float(cpu), float(warm)


def bench_engine_against(baseline: str, duration_s: float = 60.0, rounds: int = 3) -> dict:
    """This tree against the checkout ``baseline``, side by side: per case the two alternate in
    fresh interpreters ``rounds`` times and the median wall times are compared.

    Returns per case (``CASES``) the median wall times [s] of both trees (``baseline_wall_s``,
    ``wall_s``), their best, this tree's median warm-up [s], ``speed_ratio`` = baseline
    median / this tree's median (above 1: this tree is faster) and ``cpu_speed_ratio``, the
    same of the runs' CPU times (steadier than wall time on a machine shared with other jobs).
    """
    base = Path(baseline).resolve()
    if not (base / 'wavefoil_twin' / '__init__.py').is_file():
        raise TwinConfigError(f'bench engine --baseline {baseline!r}: not a wavefoil_twin '
                              'checkout (no wavefoil_twin/__init__.py)')
    here = str(Path(__file__).resolve().parents[2])
    out = {}
    for case, config, sets, dt_s in CASES:
        walls: dict[str, list[float]] = {'baseline': [], 'this': []}
        cpus: dict[str, list[float]] = {'baseline': [], 'this': []}
        warms: list[float] = []
        for _ in range(rounds):
            for name, tree in (('baseline', str(base)), ('this', here)):
                wall, cpu, warm = _child_wall_s(tree, config, duration_s, dt_s, sets)
                walls[name].append(wall)
                cpus[name].append(cpu)
                if name == 'this':
                    warms.append(warm)
        b, t = statistics.median(walls['baseline']), statistics.median(walls['this'])
        cb, ct = statistics.median(cpus['baseline']), statistics.median(cpus['this'])
        out[case] = {'baseline_wall_s': b, 'wall_s': t, 'speed_ratio': b / t,
                     'baseline_best_s': min(walls['baseline']), 'best_s': min(walls['this']),
                     'baseline_cpu_s': cb, 'cpu_s': ct, 'cpu_speed_ratio': cb / ct,
                     'warm_up_s': statistics.median(warms)}
        print(f'engine {config} {case:11s}: {duration_s:.0f} s at dt {dt_s}: this tree '
              f'{t:.3f} s, baseline {b:.3f} s ({base}): speed ratio {b / t:.2f}; CPU '
              f'{ct:.3f} s against {cb:.3f} s: ratio {cb / ct:.2f} (medians of {rounds}, '
              f'alternating; best wall {min(walls["this"]):.3f} s against '
              f'{min(walls["baseline"]):.3f} s; first {WARM_UP_STEPS} steps here '
              f'{statistics.median(warms):.3f} s)')
    return out


# A graph run of a few steps in a fresh interpreter of a checkout: start-up is from the
# interpreter's start to the sim clock's first tick (the clock's status file is written when it
# stops: its time less the stepping's wall time), so imports and table builds count.
_GRAPH_CHILD = r'''
import time
t0 = time.time()
import json, sys, tempfile
from pathlib import Path
import wavefoil_twin.ros.graph as graph
graph.FORK_NODES = True            # as the console script: a fresh process (older trees ignore it)
from wavefoil_twin.ros.graph.launcher import run_graph
with tempfile.TemporaryDirectory(prefix='wavefoil_startup_') as tmp:
    s = run_graph(sys.argv[1], duration_s=0.05, bag_dir=Path(tmp) / 'bag',
                  run_dir=Path(tmp) / 'run')
    status = Path(tmp) / 'run' / 'status' / 'sim_clock.json'
    first_tick = status.stat().st_mtime - s['wall_s']
    t1 = time.time()
    logs = {} if s['error'] is None else {  # the run folder goes with tmp: keep what failed
        p.stem: p.read_text(errors='replace').splitlines()[-5:]
        for p in sorted((Path(tmp) / 'run' / 'logs').glob('*.log'))}
print(json.dumps({'start_up_s': first_tick - t0, 'total_s': t1 - t0, 'error': s['error'],
                  'logs': logs}))
'''


def _graph_start_up(tree: str, config: str) -> dict:
    env = {**os.environ, 'PYTHONPATH': tree, 'OPENBLAS_NUM_THREADS': '1'}
    out = subprocess.run([sys.executable, '-c', _GRAPH_CHILD, config], env=env, cwd=tree,
                         capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    if out.returncode != 0:
        raise TwinConfigError(f'bench graph-startup in {tree!r}: the run failed: '
                              f'{out.stderr.strip().splitlines()[-1:]}')
    return json.loads(out.stdout.strip().splitlines()[-1])


def bench_graph_startup(baseline: str | None = None, config: str = 'config/fleur.yaml',
                        rounds: int = 3) -> dict:
    """Seconds from a fresh interpreter to the graph's first tick (one process per node, the
    recorder on), best of ``rounds``; with ``baseline`` (a checkout), the same for it,
    alternating, and the ratio. The first round of this tree may fill the hull-table cache
    (``sim.model.shared_cache_dir``): the best round is a later graph's start-up."""
    here = str(Path(__file__).resolve().parents[2])
    trees = [('this', here)] + ([('baseline', str(Path(baseline).resolve()))] if baseline
                                else [])
    for _, tree in trees:
        if not (Path(tree) / 'wavefoil_twin' / '__init__.py').is_file():
            raise TwinConfigError(f'bench graph-startup --baseline {baseline!r}: not a '
                                  'wavefoil_twin checkout (no wavefoil_twin/__init__.py)')
    runs: dict[str, list[dict]] = {name: [] for name, _ in trees}
    for _ in range(rounds):
        for name, tree in trees:
            r = _graph_start_up(tree, config)
            if r['error']:
                raise TwinConfigError(f'bench graph-startup ({name}): {r["error"]}; the nodes\' '
                                      f'last log lines: {r.get("logs", {})}')
            runs[name].append(r)
    out = {}
    for name, _ in trees:
        best = min(r['start_up_s'] for r in runs[name])
        out[name] = {'start_up_s': best, 'all_s': [r['start_up_s'] for r in runs[name]]}
    line = (f"graph start-up (processes, {config}): this tree {out['this']['start_up_s']:.2f} s "
            f"(goal {GOAL_GRAPH_START_UP_S:g} s: ratio "
            f"{out['this']['start_up_s'] / GOAL_GRAPH_START_UP_S:.2f})")
    if baseline:
        b = out['baseline']['start_up_s']
        out['speed_ratio'] = b / out['this']['start_up_s']
        line += f", baseline {b:.2f} s: speed ratio {out['speed_ratio']:.2f}"
    print(line + f'; best of {rounds}, every round: '
          + ', '.join(f"{n} {' '.join(f'{s:.1f}' for s in out[n]['all_s'])}" for n in out
                      if n in runs))
    return out


BENCH_MISSION = 'config/missions/bench_24h.yaml'
GOAL_MISSION_WALL_S = 300.0       # issue 17: a 24 h mission in 5 minutes on one core

# A mission (or a slice of it: every leg cut to ``cut`` s of time limit and station duration,
# so each kind of leg is timed) on the engine of a checkout, in a fresh interpreter.
_MISSION_CHILD = r'''
import json, sys, time
from pathlib import Path
import yaml
path, cut = Path(sys.argv[1]).resolve(), float(sys.argv[2])
from wavefoil_twin.missions.spec import mission_from_dict
from wavefoil_twin.missions.runner import MissionRunner
data = yaml.safe_load(path.read_text())
import wavefoil_twin.missions.spec as spec
if 'start_time' not in getattr(spec, 'MISSION_KEYS', ('start_time',)):
    data.pop('start_time', None)       # an older checkout: the time base moves no physics
if cut > 0:
    for leg in data['legs']:
        leg['time_limit_s'] = min(leg.get('time_limit_s', cut), cut)
        if 'station_keep' in leg:
            leg['station_keep']['duration_s'] = min(leg['station_keep']['duration_s'], cut)
mission = mission_from_dict(data, source=str(path), base_dir=path.parent)
t0 = time.perf_counter()
runner = MissionRunner(mission)
t1 = time.perf_counter()
result = runner.run()
print(json.dumps({'sim_s': runner.t_s, 'wall_s': result.wall_time_s, 'build_s': t1 - t0,
                  'complete': result.complete, 'error': result.error,
                  'rows': int(result.timeseries.t_s.size)}))
'''


def _mission_child(tree: str, mission: str, cut_s: float) -> dict:
    env = {**os.environ, 'PYTHONPATH': tree, 'OPENBLAS_NUM_THREADS': '1'}
    out = subprocess.run([sys.executable, '-c', _MISSION_CHILD, mission, repr(cut_s)], env=env,
                         cwd=tree, capture_output=True, text=True, timeout=None,
                         stdin=subprocess.DEVNULL)
    if out.returncode != 0:
        raise TwinConfigError(f'bench mission in {tree!r}: the run failed: '
                              f'{out.stderr.strip().splitlines()[-1:]}')
    return json.loads(out.stdout.strip().splitlines()[-1])


def bench_mission(baseline: str | None = None, mission: str = BENCH_MISSION,
                  slice_s: float = 0.0, rounds: int = 1) -> dict:
    """Wall time and real-time factor of the 24 h mission on the engine (``slice_s`` > 0: every
    leg cut to ``slice_s`` / legs of sim time, and the 24 h figure extrapolated from the
    real-time factor); with ``baseline`` the same for that checkout, alternating with this
    tree ``rounds`` times (the best of each counts), and the ratio."""
    if not (slice_s == slice_s and 0.0 <= slice_s <= 86400.0):
        raise TwinConfigError(f'bench mission --slice must be in [0, 86400] s, got {slice_s!r}')
    here = str(Path(__file__).resolve().parents[2])
    path = str((Path(here) / mission) if not Path(mission).is_absolute() else Path(mission))
    cut = slice_s / len(_legs_of(path)) if slice_s > 0 else 0.0
    trees = [('this', here)] + ([('baseline', str(Path(baseline).resolve()))]
                                if baseline else [])
    out: dict = {}
    for _ in range(rounds):
        for name, tree in trees:
            r = _mission_child(tree, path, cut)
            r['real_time_factor'] = r['sim_s'] / r['wall_s'] if r['wall_s'] > 0 else 0.0
            if name not in out or r['real_time_factor'] > out[name]['real_time_factor']:
                out[name] = r
    for name, tree in trees:
        r = out[name]
        r['wall_24h_s'] = 86400.0 / r['real_time_factor'] if r['real_time_factor'] else None
        how = 'measured' if cut == 0 else f'extrapolated from {r["sim_s"]:.0f} s'
        print(f"mission {Path(path).stem} on the engine, {name} ({tree}): {r['sim_s']:.0f} s "
              f"of sim in {r['wall_s']:.1f} s wall ({r['real_time_factor']:.1f}x real time; "
              f"set-up {r['build_s']:.1f} s; {r['rows']} rows; best of {rounds}); 24 h: "
              f"{r['wall_24h_s']:.0f} s wall ({how}; goal {GOAL_MISSION_WALL_S:.0f} s: ratio "
              f"{r['wall_24h_s'] / GOAL_MISSION_WALL_S:.2f})"
              + ('' if r['complete'] else f"; STOPPED: {r['error']}"))
    if baseline:
        out['speed_ratio'] = out['this']['real_time_factor'] / \
            out['baseline']['real_time_factor']
        print(f"speed ratio this tree / baseline: {out['speed_ratio']:.2f}")
    return out


def _legs_of(path: str) -> list:
    from wavefoil_twin.files import load_yaml_mapping
    return list(load_yaml_mapping(path, 'bench mission').get('legs') or [])
