"""Single-process layout: every node in this process on one EventsExecutor, private context."""
from __future__ import annotations

import os
import time
from typing import Sequence

import rclpy
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions

from wavefoil_twin.ros.graph.domain import LOCAL_DISCOVERY
from wavefoil_twin.ros.nodes import navigation
from wavefoil_twin.ros.nodes.factory import make_node
from wavefoil_twin.ros.nodes.recorder import RecorderNode
from wavefoil_twin.ros.nodes.runner import events_executor
from wavefoil_twin.ros.nodes.sim_clock import SimClockNode, wall_limit_error
from wavefoil_twin.ros.topics import node_name


def _params(values: dict) -> list[Parameter]:
    return [Parameter(k, value=v) for k, v in values.items() if v is not None and v != []]


def _make_nodes(steppers: Sequence, context, common: dict, node_params: dict | None,
                namespace: str) -> list:
    """One node per stepper; a node given its own parameters builds its own steppers from
    them (as a node process does), the others share the launcher's."""
    nodes = []
    for s in steppers:
        own = (node_params or {}).get(node_name(s.name))
        nodes.append(make_node(s.name, context=context, steppers=None if own else steppers,
                               namespace=namespace,
                               parameter_overrides=_params({**common, **(own or {})})))
    if navigation.common_plan(steppers, common) is not None:
        nodes.append(navigation.NavigationNode(context=context, steppers=steppers,
                                               namespace=namespace,
                                               parameter_overrides=_params(common)))
    return nodes


def run_in_process(steppers: Sequence, *, domain: int, common: dict, clock: dict,
                   bag_dir: str | None, node_params: dict | None = None,
                   max_wall_s: float | None = None, stop=None, signals=None,
                   namespace: str = '') -> dict:
    """Run the graph to completion or failure; returns the statuses of clock, nodes, recorder.

    `common` holds the parameters every node gets (dt_s, mode, config_file, overrides);
    `clock` the sim_clock's own (duration_s, rate, step_timeout_s, ...); `node_params`
    {node name: {parameter: value}}; `signals` a CaughtSignals whose SIGINT/SIGTERM end the
    run (rclpy installs no signal handler of its own here); `namespace` the nodes' ('' = /).
    """
    os.environ.update(LOCAL_DISCOVERY)
    context = Context()
    rclpy.init(context=context, domain_id=domain, signal_handler_options=SignalHandlerOptions.NO)
    nodes, recorder, error = [], None, None
    executor = None
    try:
        kw = {'context': context, 'steppers': steppers, 'namespace': namespace}
        nodes = _make_nodes(steppers, context, common, node_params, namespace)
        if bag_dir is not None:
            own = (node_params or {}).get('recorder', {})
            recorder = RecorderNode(parameter_overrides=_params(
                {**common, **own, 'bag_dir': bag_dir}), **kw)
        sim_clock = SimClockNode(parameter_overrides=_params(
            {**common, **clock, 'wait_for_recorder': recorder is not None}), **kw)
        executor = events_executor(context)
        for n in [*nodes, *([recorder] if recorder else []), sim_clock]:
            executor.add_node(n)
        deadline = None if max_wall_s is None else time.monotonic() + max_wall_s
        timed_out = False
        while not sim_clock.finished.done():
            executor.spin_until_future_complete(sim_clock.finished, timeout_sec=0.2)
            failed = [n.failed for n in nodes if n.failed]
            if failed:
                error = '; '.join(failed)
                break
            if deadline is not None and time.monotonic() > deadline:
                timed_out = True
                break
            if stop is not None and stop.is_set():
                error = 'stopped by the caller'
                break
            if signals is not None and signals.received:
                error = f'interrupted by {signals.received}'
                break
        status = sim_clock.status()
        if timed_out:
            error = wall_limit_error(max_wall_s, status)
        error = error or status['error']
    except (KeyboardInterrupt, ExternalShutdownException):
        status, error = (sim_clock.status() if 'sim_clock' in locals() else {}), 'interrupted'
    finally:
        rec_status = recorder.status() if recorder is not None else None
        if recorder is not None:
            recorder.close()
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        node_status = [n.status() for n in nodes]
        for n in [*nodes, *([recorder] if recorder else [])]:
            n.destroy_node()
        if 'sim_clock' in locals():
            sim_clock.destroy_node()
        rclpy.try_shutdown(context=context)
    return {'clock': status, 'nodes': node_status, 'recorder': rec_status, 'error': error}

