"""One case on a Dask worker: ``run_case`` turns a task into a table row.

Each worker process keeps the hull's strip-theory table of the last few hulls it built
(``sim.model.strip_theory``, which every run uses): the table depends on the hull and
environment sections only, and the cases of a sweep mostly share one hull. The tables are
also read from and written to the folder kept between runs (``sim.model.shared_cache_dir``,
as graph runs do): the driver's probe computes a hull's table once, and each worker reads it
back (the same float64 values) instead of spending ~2 s computing it again.
"""
from __future__ import annotations

import copy
import functools
import hashlib
import logging
import math
import time
import warnings
from pathlib import Path
from typing import Mapping, Sequence

from wavefoil_twin.errors import is_number
from wavefoil_twin.sim.config import set_dotted
from wavefoil_twin.sim.model import shared_cache_dir, strip_cache_dir
from wavefoil_twin.sim.runs import simulate
from wavefoil_twin.sweeps.cases import Case
from wavefoil_twin.sweeps.metrics import lookup

ENGINE_SOURCES = ('core/*.py', 'sim/engine.py', 'sim/model.py', 'sim/summary.py', 'sim/runs.py',
                  'sim/config.py')


class _ListHandler(logging.Handler):
    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.messages: list[str] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.messages.append(record.getMessage())


class captured_logs:
    """Collect the package's warnings for the duration of a case instead of printing them."""

    def __enter__(self) -> list[str]:
        self.logger = logging.getLogger('wavefoil_twin')
        self.handler = _ListHandler()
        self.propagate = self.logger.propagate
        self.logger.addHandler(self.handler)
        self.logger.propagate = False
        return self.handler.messages

    def __exit__(self, *exc) -> None:
        self.logger.removeHandler(self.handler)
        self.logger.propagate = self.propagate


def probe_summary(cfg: Mapping) -> dict:
    """Summary of a few steps of ``cfg``: the shape of every case's summary (for metrics)."""
    probe = copy.deepcopy(dict(cfg))
    dt = float((probe.get('simulation') or {}).get('dt_s', 0.01))
    set_dotted(probe, 'simulation.duration_s', 5 * dt)
    set_dotted(probe, 'simulation.settle_s', 0.0)
    with captured_logs(), warnings.catch_warnings(), strip_cache_dir(shared_cache_dir()):
        warnings.simplefilter('ignore')
        return simulate(probe)[1]


def task(case: Case, metrics: Sequence[str]) -> dict:
    """What a worker needs to run ``case``: see ``run_case``."""
    return {'case': case.index, 'config_hash': case.config_hash, 'values': case.values,
            'config': case.config, 'metrics': list(metrics)}


def run_cases(tasks: Sequence[Mapping]) -> list[dict]:
    """Run a batch of cases on one worker (one Dask task): ``run_case`` of each, in order.

    A case that fails is a failed row (``run_case`` catches it), so one case never takes its
    batch-mates with it; a worker lost mid-batch loses the batch, which a rerun computes."""
    return [run_case(t) for t in tasks]


def run_case(task: Mapping) -> dict:
    """Run one case (on a worker): a table row with its values, metrics, status and error.

    ``task`` holds ``case``, ``config_hash``, ``values``, ``config`` and ``metrics``. Any
    exception of the run is caught and recorded; the row's metrics are then NaN. The package's
    log warnings and Python warnings are collected into the row's ``warnings`` (process-wide
    capture: meant for one thread per worker, as the local cluster runs).
    """
    row: dict = {'case': task['case'], 'config_hash': task['config_hash'], **task['values'],
                 'status': 'ok', 'error': None}
    metrics = list(task['metrics'])
    t0 = time.perf_counter()
    summary: dict | None = None
    values: dict = {}
    with captured_logs() as messages, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        try:
            with strip_cache_dir(shared_cache_dir()):
                _, summary = simulate(task['config'])
        except Exception as exc:          # noqa: BLE001 -- recorded, the sweep goes on
            row.update(status='failed', error=f'{type(exc).__name__}: {exc}')
        if summary is not None and not summary['complete']:
            row.update(status='failed', error=f'non-finite run: {summary["error"]}')
        if row['status'] == 'ok':
            values = _metric_values(summary, task['config'], metrics, messages)
            bad = [n for n, v in values.items() if is_number(v) and not math.isfinite(v)]
            if bad:
                row.update(status='failed', error=f'non-finite metrics {bad}')
    ok = row['status'] == 'ok'
    for name in metrics:
        row[name] = values.get(name, math.nan) if ok else math.nan
    row['converged'] = bool(summary['converged']) if ok else None
    row['sim_time_s'] = float(summary['sim_time_s']) if summary is not None else math.nan
    row['wall_time_s'] = time.perf_counter() - t0
    row['code_hash'] = code_hash()
    notes = messages + sorted({f'{w.category.__name__}: {w.message}' for w in caught})
    row['warnings'] = '; '.join(notes) if notes else None
    return row


def _metric_values(summary: Mapping, cfg: Mapping, metrics: Sequence[str],
                   messages: list[str]) -> dict:
    """Each metric of a finished run; one that cannot be computed is NaN, with a note."""
    values = {}
    for name in metrics:
        try:
            values[name] = lookup(summary, cfg, name)
        except (KeyError, TypeError, ArithmeticError) as exc:
            messages.append(f'metric {name}: {type(exc).__name__}: {exc}')
            values[name] = math.nan
    return values


def invalid_row(case: Case, metrics: Sequence[str]) -> dict:
    """The row of a case whose config was refused (it is not run)."""
    row = {'case': case.index, 'config_hash': case.config_hash, **case.values,
           'status': 'failed', 'error': case.invalid}
    row.update({m: math.nan for m in metrics})
    row.update(converged=None, sim_time_s=math.nan, wall_time_s=0.0, code_hash=code_hash(),
               warnings=None)
    return row


def worker_check() -> str:
    """Run on a worker before a sweep on an external cluster: can it import the engine?"""
    from wavefoil_twin.sim import runs
    return runs.__file__


@functools.lru_cache(maxsize=1)
def code_hash() -> str:
    """sha256 (16 hex digits) of the engine's source files: which physics computed a row.

    A rerun skips cases by config hash only; rows whose code hash differs from the current
    one were computed by other physics, and the sweep says so.
    """
    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for pattern in ENGINE_SOURCES:
        for path in sorted(root.glob(pattern)):
            digest.update(path.relative_to(root).as_posix().encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]
