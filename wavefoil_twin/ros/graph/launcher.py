"""Launch and supervise the node graph: `wavefoil-twin graph CONFIG ...` and `bench graph`.

run_graph() runs the same steppers as wavefoil_twin.sim.engine, one node each, on the sim clock:
as separate OS processes (default) or all in this process on one EventsExecutor. Every run gets
its own ROS domain (fcntl-locked; a free one, or the one asked for), optionally a namespace and
outside nodes it waits for each step (--wait-for), records a rosbag2 MCAP bag and returns a
summary like the engine's plus real_time_factor, bag_path, late_steps, late_inputs, domain_id,
namespace, layout and mode. Whatever it starts it
stops, also on failure, timeout or SIGINT/SIGTERM.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import signal
import sys
import tempfile
import time
from pathlib import Path
from typing import Sequence

from wavefoil_twin.bags import repair as bag_repair
from wavefoil_twin.bags.rosbag2 import BAG_FILES as BAG_FILE_SUFFIXES
from wavefoil_twin.bags.series import timeseries_from_bag
from wavefoil_twin.errors import (
    EXIT_NON_FINITE,
    EXIT_OK,
    EXIT_WORKER_LOST,
    Interrupted,
    TwinConfigError,
)
from wavefoil_twin.files import check_output_dir, label_dir, to_json, unused_dir, write_json
from wavefoil_twin.ros.graph.domain import (
    LOCAL_DISCOVERY,
    check_domain_id,
    check_namespace,
    domain_lock,
    requested_domain,
)
from wavefoil_twin.ros.nodes.lockstep_core import dt_ns_of
from wavefoil_twin.ros.nodes.params import CLOCK_MODES, DEFAULT_MODEL, resolve_callable
from wavefoil_twin.ros.nodes.runner import CaughtSignals
from wavefoil_twin.ros.nodes.sim_clock import CLOCK_RANGES
from wavefoil_twin.ros.topics import ACK_TOPIC, CLOCK_TOPIC, GRAPH_NODE_NAMES
from wavefoil_twin.sim import time_base
from wavefoil_twin.sim.config import check_navigation, check_run_settings

LAYOUTS = ('processes', 'single')
RUN_DIR_NAME = 'graph_run'        # a failed run's logs, parameters and status, in its bag
GRAPH_FILE = 'graph.json'         # domain, namespace, --wait-for: how an outside node joins
NODE_NAME = re.compile(r'[A-Za-z_][A-Za-z0-9_]*\Z')


def _settings(cfg_path, overrides, model: str) -> tuple[dict | None, float, float]:
    """(resolved config or None, duration_s, dt_s) from the config when it can be read."""
    if model != DEFAULT_MODEL:
        return None, 20.0, 0.01
    from wavefoil_twin.sim.config import load_config
    from wavefoil_twin.sim.model import simulation_settings
    cfg = load_config(cfg_path, list(overrides))
    duration, dt, _ = simulation_settings(cfg)
    return cfg, duration, dt


def check_clock_arguments(clock: dict) -> None:
    """The sim clock's own parameters in their declared ranges (messages name the option)."""
    for key, value in clock.items():
        if key in CLOCK_RANGES:
            option, description, low, high = CLOCK_RANGES[key]
            if not low <= value <= high:         # also refuses NaN
                raise TwinConfigError(f'{option} must be in [{low:g}, {high:g}] '
                                      f'({description}), got {value!r}')


def check_bag_dir(path: str, overwrite: bool) -> None:
    """Refuse a bag location that is empty, a file, not writable, or (without --overwrite)
    holds anything; with --overwrite, one holding files that are not a bag's."""
    bag = check_output_dir(path, '--bag')
    if not bag.is_dir():
        return
    names = sorted(p.name for p in bag.iterdir())
    if names and not overwrite:
        raise TwinConfigError(f'--bag {str(bag)!r} already holds {", ".join(names[:3])}'
                              f'{" ..." if len(names) > 3 else ""} (give --overwrite to '
                              f'replace it)')
    foreign = [n for n in names if n not in (RUN_DIR_NAME, GRAPH_FILE)
               and not n.endswith(BAG_FILE_SUFFIXES)]
    if foreign:
        raise TwinConfigError(f'--bag {str(bag)!r} holds files that are not a bag\'s '
                              f'({", ".join(foreign[:3])}): not replacing it')


def _summarize(ts, cfg, wall_s: float, steppers=None) -> dict:
    if cfg is not None and len(ts.t_s) > 1:
        from wavefoil_twin.sim.model import simulation_settings
        from wavefoil_twin.sim.summary import summarize
        try:
            settle = min(simulation_settings(cfg)[2], 0.5 * float(ts.t_s[-1]))
            return dict(summarize(ts, cfg, settle_s=settle, wall_time_s=wall_s,
                                  steppers=steppers))
        except (KeyError, TypeError, ValueError, ArithmeticError) as exc:
            return {'summary_error': f'{type(exc).__name__}: {exc}'}
    return {'final': {n: float(ts[n][-1]) for n in ts.names} if len(ts.t_s) else {}}


def _with_start_time(node_params: dict | None, start_ns: int | None) -> dict:
    """node_params with the recorder's start_time parameter (the bag's time base; 'sim': sim
    time from 0, so the recorder need not read the config again)."""
    text = time_base.SIM if start_ns is None else time_base.iso_utc(start_ns)
    own = {**(node_params or {}).get('recorder', {}), 'start_time': text}
    return {**(node_params or {}), 'recorder': own}


def _recorder_start_ns(node_params: dict | None) -> int | None:
    text = (node_params or {}).get('recorder', {}).get('start_time')
    return time_base.parse_start_time(text) if text and text != time_base.SIM else None


def _finish_bag(bag: str | None, error: str | None,
                start_ns: int | None = None) -> tuple[str | None, int | None]:
    """Finish a bag whose recorder was killed; (error, messages kept by the repair)."""
    if bag is None or not any(Path(bag).glob('*.mcap')) or bag_repair.is_finished(bag):
        return error, None
    base = time_base.describe(start_ns)
    try:
        return error, bag_repair.repair(bag, time_base=base['time_base'],
                                        start_time=base['start_time'])
    except (OSError, ValueError) as exc:
        return (f'{error}; ' if error else '') + \
            f'bag {bag} left unfinished: repair failed: {exc}', None


def _keep_run_dir(run_dir: Path | None, own: bool, failed: bool, bag: str | None):
    """A run directory the launcher made is removed after a run that succeeded and moved into
    the bag after one that did not; one given by the caller stays. Returns where it is now."""
    if run_dir is None or not own:
        return run_dir
    if not failed:
        shutil.rmtree(run_dir, ignore_errors=True)
        return None
    if bag is not None and Path(bag).is_dir():
        target = Path(bag) / RUN_DIR_NAME
        shutil.move(str(run_dir), target)
        return target
    return run_dir


def run_graph(cfg_path: str | os.PathLike[str], overrides: Sequence[str] = (), *,
              layout: str = 'processes',
              mode: str = 'lockstep', duration_s: float | None = None,
              dt_s: float | None = None, bag_dir=None, run_name: str | None = None,
              rate: float = 1.0, step_timeout_s: float = 5.0, startup_timeout_s: float = 60.0,
              model: str = DEFAULT_MODEL, node_params: dict | None = None,
              max_wall_s: float | None = None, run_dir: str | os.PathLike[str] | None = None,
              domain_id: int | None = None,
              namespace: str = '', wait_for: Sequence[str] = (), announce: bool = False,
              stop=None, overwrite: bool = False, live=None,
              start_time: str | None = None) -> dict:
    """Run the node graph; returns the summary dict ('error' is None on success).

    Every argument is checked before anything starts (TwinConfigError). bag_dir: the rosbag2
    directory to write (default bags/<run-name>/); False = no recording; one that holds
    anything is refused unless ``overwrite``. node_params: {node name: {parameter: value}}
    (e.g. a foil's spring). run_dir: where the processes layout keeps node logs, parameters and
    status (default: a temporary directory, removed after a run that succeeded and otherwise
    moved into the bag as graph_run/). domain_id: run on this ROS domain, locked for the run
    (TwinConfigError if another process holds it; a caller of this process holding it may pass
    it on); None: a free private one. namespace: every topic but /clock under it. wait_for:
    outside nodes whose control/ack each step waits for. announce: print the domain on stderr
    when the graph starts. stop: a threading.Event that ends the run early. SIGINT/SIGTERM (in
    the main thread) end the run alike: bag finished, summary with ``interrupted`` set to the
    signal's name. The run's connection facts (domain, namespace, wait_for) are written to
    GRAPH_FILE in the run directory as it starts and in the bag after the run. live: a
    wavefoil_twin.live.options.LiveOptions to serve the run on a Foxglove WebSocket (opened
    before any node starts; summary['live'] holds its counts). start_time (ISO 8601 UTC;
    default the config's simulation.start_time): the bag's stamps are start_time + sim time
    (sim/time_base.py); the graph itself and /clock stay on sim time from 0.
    """
    if layout not in LAYOUTS:
        raise TwinConfigError(f'layout must be one of {LAYOUTS}, got {layout!r}')
    if mode not in CLOCK_MODES:
        raise TwinConfigError(f'mode must be one of {CLOCK_MODES}, got {mode!r}')
    namespace = check_namespace(namespace)
    wait_for = check_wait_for(wait_for)
    if domain_id is not None:
        domain_id = check_domain_id(domain_id)
    cfg, cfg_duration, cfg_dt = _settings(cfg_path, overrides, model)
    duration_s = cfg_duration if duration_s is None else float(duration_s)
    dt_s = cfg_dt if dt_s is None else float(dt_s)
    check_run_settings(dt_s=dt_s, duration_s=duration_s)
    dt_ns_of(dt_s)
    if cfg is not None:
        check_navigation(cfg, dt_s)               # the navigation rates at this run's dt
    node_params = _with_start_time(node_params, time_base.parse_start_time(
        start_time, 'start_time') if start_time is not None else (
        time_base.start_ns_of(cfg) if cfg is not None else None))
    clock = {'duration_s': duration_s, 'rate': float(rate),
             'step_timeout_s': float(step_timeout_s),
             'startup_timeout_s': float(startup_timeout_s)}
    check_clock_arguments(clock)
    run_name = run_name or f'{Path(str(cfg_path)).stem}-{time.strftime("%Y%m%d-%H%M%S")}-' \
                           f'{os.getpid()}'
    if bag_dir is None:                       # a new directory also for a second run this second
        bag_dir = unused_dir(label_dir('bags', run_name))
    bag = None if bag_dir is False else str(bag_dir)
    if bag is not None:
        check_bag_dir(bag, overwrite)
    own_run_dir = run_dir is None and layout == 'processes'
    live_view = _open_live(live, announce)
    try:
        summary = _locked_run(cfg_path, overrides, cfg, layout=layout, model=model, bag=bag,
                              run_dir=run_dir, own_run_dir=own_run_dir, clock=clock, dt_s=dt_s,
                              mode=mode, node_params=node_params, max_wall_s=max_wall_s,
                              domain_id=domain_id, namespace=namespace, wait_for=wait_for,
                              announce=announce, stop=stop, live=live_view)
    finally:
        if live_view is not None:
            live_status = live_view.close()
    if live_view is not None:
        summary['live'] = live_status
    return summary


def _open_live(live, announce: bool):
    """The --foxglove server, opened before anything starts (None without it)."""
    if live is None:
        return None
    from wavefoil_twin.live.view import Live
    return Live(live, announce=announce)


def _locked_run(cfg_path, overrides, cfg, *, layout, model, bag, run_dir, own_run_dir, clock,
                dt_s, mode, node_params, max_wall_s, domain_id, namespace, wait_for, announce,
                stop, live) -> dict:
    """Run on a locked domain; the run directory kept or removed as run_graph says."""
    with domain_lock(domain_id) as domain:
        if layout == 'processes' and run_dir is None:
            run_dir = tempfile.mkdtemp(prefix='wavefoil_graph_')
        run_dir = None if run_dir is None else Path(run_dir)
        joined = {'domain_id': domain, 'namespace': namespace or '/', 'wait_for': wait_for,
                  'ack_topic': f'{namespace}/{ACK_TOPIC}', 'clock_topic': CLOCK_TOPIC,
                  'ros_automatic_discovery_range': LOCAL_DISCOVERY[
                      'ROS_AUTOMATIC_DISCOVERY_RANGE'], 'mode': mode, 'layout': layout,
                  'dt_s': dt_s, 'bag_path': bag}
        try:
            with CaughtSignals() as signals:
                summary = _run(cfg_path, overrides, cfg, layout=layout, model=model, bag=bag,
                               run_dir=run_dir, clock=clock, dt_s=dt_s, mode=mode,
                               node_params=node_params, max_wall_s=max_wall_s, joined=joined,
                               announce=announce, stop=stop, signals=signals, live=live)
        except BaseException:
            _keep_run_dir(run_dir, own_run_dir, True, bag)
            raise
    if bag is not None and Path(bag).is_dir():
        write_json(Path(bag) / GRAPH_FILE, joined)
    failed = summary['error'] is not None
    summary['run_dir'] = str(_keep_run_dir(run_dir, own_run_dir, failed, bag) or '') or None
    summary['log_dir'] = str(Path(summary['run_dir']) / 'logs') if summary['run_dir'] else None
    return summary


def check_wait_for(names: Sequence[str]) -> list[str]:
    """--wait-for: distinct ROS node names, none of them a graph node's."""
    out = []
    for name in names or ():
        if not NODE_NAME.match(name) or name in GRAPH_NODE_NAMES:
            raise TwinConfigError(
                f'--wait-for takes outside node names (letters, digits, _; not starting with a '
                f'digit; not one of the graph\'s {", ".join(sorted(GRAPH_NODE_NAMES))}), '
                f'got {name!r}')
        if name in out:
            raise TwinConfigError(f'--wait-for names {name!r} twice')
        out.append(name)
    return out


def announce_start(joined: dict) -> None:
    """One line on stderr as the graph starts: where an outside node joins it."""
    wait = f"; waiting each step for {', '.join(joined['wait_for'])} on " \
           f"{joined['ack_topic']}" if joined['wait_for'] else ''
    print(f"graph starting on ROS domain {joined['domain_id']}, namespace "
          f"{joined['namespace']}: join with ROS_DOMAIN_ID={joined['domain_id']} "
          f"ROS_AUTOMATIC_DISCOVERY_RANGE={joined['ros_automatic_discovery_range']}{wait}",
          file=sys.stderr, flush=True)


def _run(cfg_path, overrides, cfg, *, layout, model, bag, run_dir, clock, dt_s, mode,
         node_params, max_wall_s, joined, announce, stop, signals, live=None) -> dict:
    """Build the model once, start the layout, finish the bag and summarize."""
    from wavefoil_twin.sim.model import shared_cache_dir, strip_cache_dir
    cache = run_dir / 'vessel' if run_dir is not None else None
    with strip_cache_dir(shared_cache_dir()), strip_cache_dir(cache):
        steppers = list(resolve_callable(model)(str(cfg_path), list(overrides)))
    if bag is not None and Path(bag).exists():          # --overwrite, checked above
        shutil.rmtree(bag)
    domain, namespace = joined['domain_id'], joined['namespace']
    common = {'config_file': str(cfg_path), 'overrides': list(overrides), 'model': model,
              'dt_s': dt_s, 'mode': mode, 'vessel_cache': str(cache) if cache else '',
              'wait_for': list(joined['wait_for'])}
    if run_dir is not None:
        write_json(run_dir / GRAPH_FILE, joined)
    if announce:
        announce_start(joined)
    if live is not None:
        live.start_view(steppers, common, domain, '' if namespace == '/' else namespace)
    wall0 = time.monotonic()
    kw = dict(steppers=steppers, domain=domain, common=common, clock=clock, bag_dir=bag,
              node_params=node_params, max_wall_s=max_wall_s, stop=stop, signals=signals,
              namespace='' if namespace == '/' else namespace)
    if signals.received:
        result = {'clock': {}, 'nodes': [], 'recorder': None,
                  'error': f'interrupted by {signals.received}'}
    elif layout == 'single':
        from wavefoil_twin.ros.graph.inprocess import run_in_process
        result = run_in_process(**kw)
    else:
        from wavefoil_twin.ros.graph.multiprocess import run_processes
        result = run_processes(run_dir=run_dir, **kw)
    status = result['clock'] or {}
    start_ns = _recorder_start_ns(node_params)
    error, repaired = _finish_bag(bag, result['error'], start_ns)
    ts = timeseries_from_bag(bag, steppers, dt_s, error=error, namespace=kw['namespace'],
                             start_ns=start_ns) if (
        bag is not None and any(Path(bag).glob('*.mcap'))) else None
    wall = status.get('wall_s') or 0.0
    summary = _summarize(ts, cfg, wall, steppers) if ts is not None else {}
    summary.update({
        'layout': layout, 'mode': mode, 'error': error, 'completed': error is None,
        'interrupted': signals.received, 'non_finite': any(
            n.get('non_finite') for n in result['nodes']) or bool(result.get('non_finite')),
        'duration_s': clock['duration_s'], 'dt_s': dt_s, 'steps': status.get('steps', 0),
        'sim_s': status.get('sim_s', 0.0), 'wall_s': wall,
        'real_time_factor': status.get('sim_s', 0.0) / wall if wall > 0 else 0.0,
        'launcher_wall_s': time.monotonic() - wall0, 'bag_path': bag,
        'late_steps': status.get('late_steps', 0), 'late_inputs': status.get('late_by', {}),
        'missing_nodes': status.get('missing', []),
        'domain_id': domain, 'namespace': namespace, 'wait_for': joined['wait_for'],
        'recorder': result.get('recorder'), 'bag_repaired': repaired,
        'nodes': result['nodes'], 'pids': result.get('pids', []),
        'exit_codes': result.get('exit_codes', {}),
        **{k: v for k, v in time_base.describe(start_ns).items() if k != 'meaning'}})
    summary['timeseries'] = ts
    return summary


def add_layout_arguments(parser: argparse.ArgumentParser) -> None:
    """--processes (default) | --single-process, for every command that starts the graph."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument('--processes', dest='layout', action='store_const', const='processes',
                       help='one OS process per node (default)')
    group.add_argument('--single-process', dest='layout', action='store_const', const='single',
                       help='every node in this process on one EventsExecutor')
    parser.set_defaults(layout='processes')


def add_join_arguments(parser: argparse.ArgumentParser) -> None:
    """--domain-id, --namespace, --wait-for: how outside nodes join the graph (graph and
    mission --graph)."""
    parser.add_argument('--domain-id', default=None, metavar='N',
                        help='ROS domain 0-101 to run on (default: ROS_DOMAIN_ID if set, else a '
                        'free private one); printed on stderr as the graph starts')
    parser.add_argument('--namespace', default='', metavar='NS',
                        help='put every topic but /clock under NS')
    parser.add_argument('--wait-for', nargs='+', default=[], metavar='NAME',
                        help='outside nodes that acknowledge every step on control/ack '
                        '(std_msgs/Header, stamp t(n), frame_id NAME): each step waits for them')


def join_options(args: argparse.Namespace) -> dict:
    """run_graph's domain_id, namespace and wait_for from the options and the environment,
    checked (TwinConfigError) before anything starts."""
    return {'domain_id': requested_domain(args.domain_id),
            'namespace': check_namespace(args.namespace),
            'wait_for': check_wait_for(args.wait_for)}


def add_graph_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of `wavefoil-twin graph`."""
    parser.add_argument('config', help='run configuration YAML (e.g. config/fleur.yaml)')
    add_layout_arguments(parser)
    parser.add_argument('--mode', choices=CLOCK_MODES, default='lockstep')
    parser.add_argument('--duration', type=float, default=None, help='sim time [s]')
    parser.add_argument('--dt', type=float, default=None, help='macro step [s]')
    parser.add_argument('--rate', type=float, default=1.0,
                        help='realtime mode: sim seconds per wall second')
    parser.add_argument('--bag', default=None, help='bag directory (default bags/<run-name>/)')
    parser.add_argument('--set', dest='overrides', action='append', default=[],
                        metavar='KEY=VALUE', help='config override (repeatable)')
    parser.add_argument('--step-timeout', type=float, default=5.0,
                        help='a node silent this long [s] ends the run')
    parser.add_argument('--json', action='store_true', help='print the summary as JSON')
    parser.add_argument('--model', default=DEFAULT_MODEL,
                        help="advanced: 'module:function(config_file, overrides) -> steppers'")
    parser.add_argument('--run-dir', default=None,
                        help='directory for node logs, parameters and status, kept (default: '
                        'a temporary one, removed after a run that succeeded, else moved into '
                        f'the bag as {RUN_DIR_NAME}/)')
    parser.add_argument('--overwrite', action='store_true',
                        help='replace the bag directory if it holds an earlier bag')
    add_join_arguments(parser)
    from wavefoil_twin.live.options import add_live_arguments
    add_live_arguments(parser)


def print_summary(summary: dict) -> None:
    """The run in a few lines: steps and speed, bag, late inputs, repair, run directory."""
    print(f"{summary['layout']} {summary['mode']}: {summary['steps']} steps, "
          f"{summary['sim_s']:.2f} s sim in {summary['wall_s']:.2f} s wall "
          f"(x{summary['real_time_factor']:.1f} real time), bag {summary['bag_path']}")
    if summary['late_steps']:
        waited = ', '.join(f'{n} {c}' for n, c in sorted(summary['late_inputs'].items()))
        print(f"late steps: {summary['late_steps']} of {summary['steps']} went out more than "
              f"a step behind the wall clock (waiting for: {waited})")
    if summary['bag_repaired'] is not None:
        print(f"the recorder did not close the bag: rewritten with its "
              f"{summary['bag_repaired']} complete messages")
    if summary['layout'] == 'processes':
        print(f"node logs, parameters and status: {summary['run_dir']}" if summary['run_dir']
              else 'node logs, parameters and status: removed (the run succeeded)')


def graph_command(args: argparse.Namespace) -> int:
    """Run `wavefoil-twin graph`: 0 done, 3 non-finite, 4 a node died or fell silent;
    SIGINT/SIGTERM raise Interrupted once the bag is finished and the partial summary
    printed (the exit statuses of wavefoil_twin.errors)."""
    from wavefoil_twin.live.options import options_of
    live = options_of(args)
    summary = run_graph(args.config, args.overrides, layout=args.layout, mode=args.mode,
                        duration_s=args.duration, dt_s=args.dt, bag_dir=args.bag,
                        rate=args.rate, step_timeout_s=args.step_timeout,
                        model=args.model, run_dir=args.run_dir, overwrite=args.overwrite,
                        announce=True, live=live, **join_options(args))
    summary.pop('timeseries', None)
    if args.json:
        print(to_json(summary, indent=1))
    else:
        print_summary(summary)
    sys.stdout.flush()
    if summary['interrupted']:
        raise Interrupted(signal.Signals[summary['interrupted']])
    if summary['non_finite']:
        print(f"wavefoil-twin: simulation failed (non-finite): {summary['error']}",
              file=sys.stderr)
        return EXIT_NON_FINITE
    if summary['error']:
        print(f"wavefoil-twin: graph run failed: {summary['error']}", file=sys.stderr)
        return EXIT_WORKER_LOST
    return EXIT_OK


GOAL_REAL_TIME_FACTOR = {'single': 10.0, 'processes': 1.5}   # on the 2-core CI machine


def bench_graph(config: str = 'config/fleur.yaml', duration_s: float = 5.0, dt_s: float = 0.01,
                repeats: int = 3, out=sys.stdout) -> dict:
    """Lockstep real-time factor at dt 0.01 for both layouts (best of ``repeats``, as
    `bench engine`; the median is printed too) and the recorder's bytes/s."""
    results = {}
    with tempfile.TemporaryDirectory(prefix='wavefoil_bench_') as tmp:
        for layout in ('single', 'processes'):
            runs = []
            for i in range(repeats):
                s = run_graph(config, layout=layout, duration_s=duration_s, dt_s=dt_s,
                              bag_dir=Path(tmp) / f'{layout}{i}',
                              run_dir=Path(tmp) / f'{layout}{i}.run')
                if s['error']:
                    print(f'{layout:9s}: ERROR {s["error"]}', file=out)
                    break
                runs.append(s)
            if not runs:
                results[layout] = {'error': s['error']}
                continue
            best = max(runs, key=lambda r: r['real_time_factor'])
            median = sorted(r['real_time_factor'] for r in runs)[len(runs) // 2]
            rec = best['recorder'] or {}
            bps = rec.get('bytes', 0) / best['wall_s'] if best['wall_s'] else 0.0
            results[layout] = {'real_time_factor': best['real_time_factor'],
                               'median_real_time_factor': median,
                               'ms_per_step': 1e3 * best['wall_s'] / max(best['steps'], 1),
                               'recorder_bytes_per_s': bps,
                               'recorder_bytes_per_sim_s': rec.get('bytes', 0) / duration_s,
                               'error': None}
            r = results[layout]
            goal = GOAL_REAL_TIME_FACTOR[layout]
            print(f"{layout:9s}: x{r['real_time_factor']:.2f} real time (goal {goal:g}x: ratio "
                  f"{r['real_time_factor'] / goal:.2f}; {r['ms_per_step']:.2f} ms/step; median "
                  f"of {len(runs)} x{median:.2f}), "
                  f"recorder {bps / 1e3:.0f} kB/s wall "
                  f"({r['recorder_bytes_per_sim_s'] / 1e3:.0f} kB per sim s)", file=out)
    return results


def main(argv=None) -> int:
    """`python -m wavefoil_twin.ros.graph.launcher ARGS` = `wavefoil-twin graph ARGS`."""
    from wavefoil_twin.cli.main import main as cli_main
    return cli_main(['graph', *(sys.argv[1:] if argv is None else argv)])


if __name__ == '__main__':
    raise SystemExit(main())
