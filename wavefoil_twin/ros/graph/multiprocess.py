"""Process layout: one OS process per node plus sim_clock and recorder, supervised."""
from __future__ import annotations

import ctypes
import importlib
import json
import os
import signal
import sys
import threading
import time
import traceback
from contextlib import nullcontext
from pathlib import Path
from typing import Sequence

import rclpy  # noqa: F401  (its import starts its own threads: counted in the baseline below)
import yaml

from wavefoil_twin.ros.graph.domain import graph_env
from wavefoil_twin.ros.graph.supervisor import Child, child_setup, spawn, stop_all, tail
from wavefoil_twin.ros.nodes import navigation
from wavefoil_twin.ros.nodes.factory import executable
from wavefoil_twin.ros.nodes.runner import CaughtSignals
from wavefoil_twin.ros.nodes.sim_clock import wall_limit_error
from wavefoil_twin.ros.topics import EXTRA_TOPICS, NAV_TOPICS, build_topics, node_name

PACKAGE_ROOT = str(Path(__file__).resolve().parents[3])


def os_threads() -> int:
    """This process's OS threads (Linux: /proc/self/task), native ones included: a DDS
    participant leaves threads behind after its context shuts down, and Python's
    ``threading`` does not see them. Elsewhere the Python threads."""
    try:
        return len(os.listdir('/proc/self/task'))
    except OSError:
        return threading.active_count()


# The threads a process has once rclpy is imported and before any ROS context was started.
IMPORT_THREADS = os_threads()


def _read_json(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def how_it_ended(child) -> str:
    """'exited with code N' or 'killed by SIGKILL' (a negative return code is a signal)."""
    code = child.returncode
    if code is not None and code < 0:
        try:
            return f'killed by {signal.Signals(-code).name}'
        except ValueError:
            return f'killed by signal {-code}'
    return f'exited with code {code}'


class ForkedProcess:
    """The part of ``subprocess.Popen`` the supervisor uses, for a forked child."""

    def __init__(self, pid: int):
        self.pid, self.returncode = pid, None

    def poll(self) -> int | None:
        if self.returncode is None:
            try:
                pid, status = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:
                return self.returncode
            if pid == self.pid:
                self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode


def _retitle(title: str) -> None:
    """Show ``title`` as this process's command line (/proc/PID/cmdline, ``ps``), as far as the
    launcher's own fits (Linux; the argv area of the process is overwritten in place), and the
    first 15 bytes as its name: a forked node is then found by its ``__node:=NAME`` as an
    interpreter started for it would be."""
    try:
        fields = Path('/proc/self/stat').read_text().rsplit(')', 1)[1].split()
        start, end = int(fields[45]), int(fields[46])     # arg_start, arg_end (stat 48, 49)
        data = title.encode()[:end - start - 1]
        ctypes.memmove(start, data + b'\0' * (end - start - len(data)), end - start)
        ctypes.CDLL(None).prctl(15, title.split()[0].encode()[:15], 0, 0, 0)   # PR_SET_NAME
    except (OSError, ValueError, IndexError, AttributeError):
        pass


# The ROS interfaces every node's base class serves (parameters, logger levels, type
# descriptions) besides its topics' messages.
NODE_INTERFACES = ('rcl_interfaces/msg/ParameterEvent', 'rcl_interfaces/msg/Log',
                   'rcl_interfaces/srv/DescribeParameters', 'rcl_interfaces/srv/GetParameters',
                   'rcl_interfaces/srv/GetParameterTypes', 'rcl_interfaces/srv/ListParameters',
                   'rcl_interfaces/srv/SetParameters',
                   'rcl_interfaces/srv/SetParametersAtomically',
                   'rcl_interfaces/srv/GetLoggerLevels', 'rcl_interfaces/srv/SetLoggerLevels',
                   'type_description_interfaces/srv/GetTypeDescription')


def preload_for_fork(steppers: Sequence, recording: bool) -> None:
    """Load, in the launcher before it forks, what every node would load for itself after
    the fork: the type support of each message and service the graph's nodes use, and (when
    ``recording``) the rosbags type store the recorder serializes with. Ten processes loading
    the same libraries at once on two cores cost each of them up to a second of start-up."""
    from rclpy.type_support import check_for_type_support

    from wavefoil_twin.bags.rosbag2 import _typestore
    from wavefoil_twin.ros.nodes.lockstep import message_class
    names = {t.type_name for t in build_topics(steppers)} | {
        t.type_name for t in (*EXTRA_TOPICS, *NAV_TOPICS)} | set(NODE_INTERFACES)
    for name in sorted(names):
        check_for_type_support(message_class(name))
    if recording:
        _typestore()


def fork_spawn(name: str, module: str, ros_args: list[str], *, env: dict,
               log_dir: Path) -> Child:
    """Start one node as ``supervisor.spawn`` does (own session, log file, stdin closed,
    SIGTERM when the launcher dies), but forked from the launcher, which has imported the node
    modules and built the vessel already: a node starts in tens of milliseconds, not the
    seconds of a fresh interpreter importing numpy, scipy and rclpy (on two cores, ten of
    them at once took ~15 s). rclpy is initialised only in the child, after the fork."""
    main = importlib.import_module(f'wavefoil_twin.ros.nodes.{module}').main
    log_path = log_dir / f'{name}.log'
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid:
        return Child(name, ForkedProcess(pid), log_path)
    code = 1
    try:
        os.setsid()
        child_setup()
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGPIPE):
            signal.signal(sig, signal.SIG_DFL if sig != signal.SIGINT
                          else signal.default_int_handler)
        fd = os.open(log_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        null = os.open(os.devnull, os.O_RDONLY)
        os.dup2(null, 0)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        os.environ.clear()
        os.environ.update(env)
        sys.argv = [f'wavefoil_twin.ros.nodes.{module}', '--ros-args', *ros_args]
        _retitle(' '.join([name, *ros_args]))
        code = main(list(sys.argv))
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else 1
    except BaseException:
        traceback.print_exc()
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code if isinstance(code, int) else 1)


def may_fork() -> bool:
    """Whether ``start_node`` forks: in the console script's own process
    (``ros.graph.FORK_NODES``), on POSIX, with no thread beyond those of importing rclpy."""
    from wavefoil_twin.ros import graph
    return (graph.FORK_NODES and hasattr(os, 'fork') and threading.active_count() == 1
            and os_threads() <= IMPORT_THREADS)


def start_node(name: str, module: str, ros_args: list[str], *, env: dict,
               log_dir: Path) -> Child:
    """``fork_spawn`` where the launcher may fork (POSIX, no thread running beyond those of
    importing rclpy: a fork copies no thread, so a lock one held would never be released, and
    the threads an earlier ROS context left behind, e.g. of a single-process graph run in this
    process, would deadlock the child), else a fresh interpreter (``supervisor.spawn``)."""
    if may_fork():
        return fork_spawn(name, module, ros_args, env=env, log_dir=log_dir)
    return spawn(name, module, ros_args, env=env, log_dir=log_dir)


def run_processes(steppers: Sequence, *, domain: int, common: dict, clock: dict,
                  bag_dir: str | None, run_dir: Path, node_params: dict | None = None,
                  max_wall_s: float | None = None, stop=None,
                  signals: CaughtSignals | None = None, namespace: str = '') -> dict:
    """Start, supervise and stop the graph; returns statuses like run_in_process plus pids.

    ``signals``: the caller's CaughtSignals (SIGINT/SIGTERM end the run); one of its own if
    None. ``namespace``: every node's ('' = /).
    """
    log_dir, status_dir = run_dir / 'logs', run_dir / 'status'
    log_dir.mkdir(parents=True, exist_ok=True)
    status_dir.mkdir(parents=True, exist_ok=True)
    plan = []  # (node name, module, node parameters)
    for s in steppers:
        module, extra = executable(s.name)
        plan.append((node_name(s.name), module, extra))
    if navigation.common_plan(steppers, common) is not None:
        plan.append((navigation.NAVIGATION_NODE, 'navigation', {}))
    if bag_dir is not None:
        plan.append(('recorder', 'recorder', {'bag_dir': str(bag_dir)}))
    plan.append(('sim_clock', 'sim_clock', {**clock, 'wait_for_recorder': bag_dir is not None}))
    doc = {'/**': {'ros__parameters': {k: v for k, v in common.items() if v not in (None, [])}}}
    for name, _, extra in plan:
        own = {**extra, **(node_params or {}).get(name, {}),
               'status_file': str(status_dir / f'{name}.json')}
        doc[f'{namespace}/{name}' if namespace else name] = {'ros__parameters': own}
    params_file = run_dir / 'params.yaml'
    params_file.write_text(yaml.safe_dump(doc, sort_keys=False))
    env = graph_env(domain, profile_dir=run_dir)
    env['PYTHONPATH'] = PACKAGE_ROOT + (':' + env['PYTHONPATH'] if env.get('PYTHONPATH') else '')
    env.setdefault('RCUTILS_LOGGING_BUFFERED_STREAM', '0')
    children, error, timed_out = [], None, False
    with nullcontext(signals) if signals is not None else CaughtSignals() as signals:
        try:
            remap = ['-r', f'__ns:={namespace}'] if namespace else []
            if may_fork():
                preload_for_fork(steppers, recording=bag_dir is not None)
            for name, module, _ in plan:
                children.append(start_node(name, module, ['-r', f'__node:={name}', *remap,
                                                     '--params-file', str(params_file)],
                                      env=env, log_dir=log_dir))
            clock_child = children[-1]
            deadline = None if max_wall_s is None else time.monotonic() + max_wall_s
            while error is None and not timed_out:
                if signals.received:
                    error = f'interrupted by {signals.received}'
                elif stop is not None and stop.is_set():
                    error = 'stopped by the caller'
                elif clock_child.poll() is not None:
                    break
                else:
                    dead = [c for c in children[:-1] if c.poll() is not None]
                    if dead:
                        error = '; '.join(f'node {c.name} {how_it_ended(c)}:\n'
                                          f'{tail(c.log_path)}' for c in dead)
                    elif deadline is not None and time.monotonic() > deadline:
                        timed_out = True             # the error says where the clock stood
                    else:
                        time.sleep(0.02)
        finally:
            stop_all(children)
    clock_status = _read_json(status_dir / 'sim_clock.json') or {}
    if timed_out:
        error = wall_limit_error(max_wall_s, clock_status)
    if error is None and clock_status.get('error'):
        error = clock_status['error']
    if error is None and not clock_status:
        error = f'sim_clock {how_it_ended(clock_child)} and no status:\n' + tail(
            clock_child.log_path)
    nodes = [st for name, _, _ in plan[:len(steppers)]
             if (st := _read_json(status_dir / f'{name}.json')) is not None]
    return {'clock': clock_status, 'nodes': nodes,
            'recorder': _read_json(status_dir / 'recorder.json'), 'error': error,
            'pids': [c.pid for c in children],
            'exit_codes': {c.name: c.returncode for c in children},
            'log_dir': str(log_dir)}
