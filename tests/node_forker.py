"""Graph nodes forked from a clean interpreter that has imported them, for the graph tests.

A processes-layout run from library code starts every node as a fresh interpreter
(``ros.graph.multiprocess.start_node`` -> ``supervisor.spawn``): about 1.3 s of CPU per node
importing numpy, scipy, numba and rclpy, ten nodes a run, on CI's two cores. The console script
forks its nodes instead (``multiprocess.fork_spawn``), which a pytest worker cannot do once a
test in it has started a ROS context (a forked child would inherit locks of threads it does
not have). This server is a fresh interpreter that never starts one: it imports the node
modules once, as the console script's launcher has, then runs ``fork_spawn`` for each node, so
every node is the code a console-script run forks, with its own session, log file,
environment, working directory and command line. Like the console script's launcher, which
builds its run's vessel before it forks, the server builds FLEUR and the 5 m vessel once, so a
node finds their compiled kernels loaded (a helm's it still loads itself); each node reads its
run's hull table itself. Exit statuses come back over the pipe; a pidfd tells the test side
when a node has ended, so polling costs no round trip.

The ``forked_nodes`` fixture (tests/conftest.py) puts ``start_node`` on this server for the
tests that ask for it; the tests of starting and supervising processes keep the fresh
interpreters (test_graph_supervision.py, test_graph_fork.py, test_launch.py).
"""
from __future__ import annotations

import json
import os
import select
import subprocess
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REPLY_TIMEOUT_S = 120.0        # a reply to a request on a loaded machine
# the server's start-up: its imports and the vessels' builds, which in a fresh clone compile
# every kernel (about a minute of CPU, more with the other worker compiling too)
READY_TIMEOUT_S = 600.0
REAP_TIMEOUT_S = 10.0          # a node whose pidfd says it ended is reaped within this
# room in the server's argv area for the command line each forked node shows (_retitle)
_TITLE_ROOM = ' ' * 2048
# the kernel signatures of most graph tests' vessels: FLEUR, and the open-water 5 m vessel with
# its rudder and manoeuvring plane (no helm)
LOADED_VESSELS = ('config/fleur.yaml', 'config/autonaut5m.yaml')
NODE_MODULES = ('sim_clock', 'recorder', 'wave_source', 'hull_dynamics', 'foil',
                'pto_generator', 'mode_controller', 'helm', 'navigation', 'lockstep_main')


def serve() -> int:
    """The server's loop: one JSON request a line on stdin, one JSON reply a line on stdout."""
    import importlib

    sys.path[:] = [str(ROOT) if p in ('', '.') else p for p in sys.path]   # nodes may chdir
    from wavefoil_twin.ros import graph
    from wavefoil_twin.ros.graph import multiprocess
    for module in NODE_MODULES:
        importlib.import_module(f'wavefoil_twin.ros.nodes.{module}')
    _load_kernels()
    graph.FORK_NODES = True
    if not multiprocess.may_fork():     # the console script's own condition for forking
        print('node_forker: this interpreter may not fork its nodes', file=sys.stderr)
        return 1
    out = sys.stdout
    children: dict[int, object] = {}

    def reply(doc: dict) -> None:
        out.write(json.dumps(doc) + '\n')
        out.flush()

    reply({'ready': True})
    for line in sys.stdin:
        req = json.loads(line)
        try:
            reply(_handle(req, children))
        except Exception as exc:             # the test side raises it (the launcher would)
            reply({'error': f'{type(exc).__name__}: {exc}'})
    return 0


def _load_kernels() -> None:
    """Build FLEUR and the 5 m vessel once, as the console script's launcher builds its run's
    vessel before it forks: each stepper loads its compiled kernel when built, so a forked node
    finds it in memory instead of loading it from the on-disk cache (about half a second of CPU
    a node, ten nodes a run). The hull tables are dropped again: a node reads its run's table,
    as a console-script node would were the launcher's not in its memory."""
    from wavefoil_twin.ros.nodes.params import load_model
    from wavefoil_twin.sim import model
    with model.strip_cache_dir(model.shared_cache_dir()):
        for config in LOADED_VESSELS:
            load_model(str(ROOT / config), [])
    model._STRIPS.clear()


def _handle(req: dict, children: dict) -> dict:
    from wavefoil_twin.ros.graph import multiprocess
    if req['op'] == 'start':
        os.chdir(req['cwd'])                    # the node's, as a spawned one would have
        child = multiprocess.fork_spawn(req['name'], req['module'], req['ros_args'],
                                        env=req['env'], log_dir=Path(req['log_dir']))
        children[child.pid] = child.popen
        return {'pid': child.pid}
    proc = children.get(req['pid'])             # 'wait'
    code = None if proc is None else proc.poll()
    deadline = time.monotonic() + REAP_TIMEOUT_S
    while code is None and proc is not None and req.get('block') and \
            time.monotonic() < deadline:
        time.sleep(0.005)
        code = proc.poll()
    if code is not None:
        children.pop(req['pid'], None)
    return {'code': code}


class RemoteProcess:
    """The part of ``subprocess.Popen`` the supervisor uses, for a node the server forked."""

    def __init__(self, pid: int, forker: 'NodeForker'):
        self.pid, self.returncode, self._forker = pid, None, forker
        try:
            self._pidfd = os.pidfd_open(pid)
        except ProcessLookupError:       # ended and reaped already: the server has its status
            self._pidfd = None

    def poll(self) -> int | None:
        if self.returncode is None:
            if self._pidfd is None:
                self.returncode = self._forker.wait(self.pid, block=False)
            elif select.select([self._pidfd], [], [], 0)[0]:        # the node has ended
                self.returncode = self._forker.wait(self.pid, block=True)
                os.close(self._pidfd)
                self._pidfd = None
        return self.returncode


class NodeForker:
    """The test side of one server: ``start_node`` with ``multiprocess.start_node``'s call."""

    def __init__(self):
        from wavefoil_twin.ros.graph.supervisor import child_setup
        self._lock = threading.Lock()
        self.proc = subprocess.Popen(
            [sys.executable, '-c', 'import node_forker; raise SystemExit(node_forker.serve())',
             _TITLE_ROOM], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            start_new_session=True, preexec_fn=child_setup, close_fds=True,
            cwd=str(ROOT))
        assert self._read(READY_TIMEOUT_S) == {'ready': True}

    def _read(self, timeout_s: float = REPLY_TIMEOUT_S) -> dict:
        ready = select.select([self.proc.stdout], [], [], timeout_s)[0]
        line = self.proc.stdout.readline() if ready else b''
        if not line:
            raise RuntimeError(f'node_forker did not answer within {timeout_s} s '
                               f'(exit status {self.proc.poll()})')
        return json.loads(line)

    def _ask(self, doc: dict) -> dict:
        with self._lock:
            self.proc.stdin.write((json.dumps(doc) + '\n').encode())
            self.proc.stdin.flush()
            answer = self._read()
        if 'error' in answer:
            raise RuntimeError(f"node_forker: {answer['error']}")
        return answer

    def wait(self, pid: int, block: bool) -> int | None:
        return self._ask({'op': 'wait', 'pid': pid, 'block': block})['code']

    def start_node(self, name: str, module: str, ros_args: list[str], *, env: dict,
                   log_dir: Path):
        from wavefoil_twin.ros.graph.supervisor import Child
        pid = self._ask({'op': 'start', 'name': name, 'module': module,
                         'ros_args': list(ros_args), 'env': dict(env),
                         'log_dir': str(log_dir), 'cwd': os.getcwd()})['pid']
        return Child(name, RemoteProcess(pid, self), Path(log_dir) / f'{name}.log')

    def close(self) -> None:
        try:
            self.proc.stdin.close()
            self.proc.wait(timeout=10)
        except (OSError, subprocess.TimeoutExpired):
            self.proc.kill()
            self.proc.wait(timeout=10)
