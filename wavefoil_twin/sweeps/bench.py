"""`wavefoil-twin bench sweep`: cases per minute of the Fig. 5.1 sweep on 1 and 2 workers."""
from __future__ import annotations

import os
import tempfile
from typing import Iterable

from wavefoil_twin.sweeps.runner import run_sweep
from wavefoil_twin.sweeps.spec import load_sweep

GOAL_SWEEP_WALL_S = 10.0          # issue 17: Fig. 5.1 in under 10 s on 2 workers
GOAL_SCALING = 1.7


def bench_sweep(sweep_file: str = 'head_waves', worker_counts: Iterable[int] = (1, 2)) -> dict:
    """Cases per minute of the Fig. 5.1 sweep on 1 and 2 local workers, and the ratio."""
    import pyarrow.parquet as pq
    sweep = load_sweep(sweep_file)
    results = {}
    for n in worker_counts:
        load = os.getloadavg()[0]
        with tempfile.TemporaryDirectory(prefix='wavefoil-bench-sweep-') as tmp:
            stats = run_sweep(sweep, out_dir=tmp, workers=n, progress=False)
            case_s = pq.read_table(stats['results_parquet']).column('wall_time_s').to_pylist()
        stats['mean_case_s'] = sum(case_s) / len(case_s)
        results[n] = stats
        print(f'sweep {sweep.name} ({stats["cases"]} cases) on {n} worker(s): '
              f'{stats["wall_time_s"]:.1f} s wall incl. {stats["cluster_start_s"]:.1f} s '
              f'cluster start; {stats["cases_per_minute"]:.1f} cases/min; '
              f'{stats["mean_case_s"]:.2f} s per case on a worker; {stats["failed"]} failed '
              f'(load average before: {load:.1f})')
    counts = sorted(results)
    if len(counts) >= 2:
        lo, hi = results[counts[0]], results[counts[-1]]
        ratio = hi['cases_per_minute'] / lo['cases_per_minute']
        print(f'scaling {counts[-1]} vs {counts[0]} workers: {ratio:.2f}x (goal >= '
              f'{GOAL_SCALING}x on 2 workers); {counts[-1]}-worker wall '
              f'{hi["wall_time_s"]:.1f} s (goal < {GOAL_SWEEP_WALL_S:.0f} s: ratio '
              f'{hi["wall_time_s"] / GOAL_SWEEP_WALL_S:.2f}); cores: {os.cpu_count()}')
    return results


def short_sweep(n_cases: int, duration_s: float = 0.1):
    """A sweep of ``n_cases`` FLEUR cases of ``duration_s`` each (wave frequency x
    amplitude), for timing what a case costs beside its physics."""
    from wavefoil_twin.sweeps.spec import parse_sweep
    n_freq = max(1, int(n_cases ** 0.5))
    n_amp = -(-n_cases // n_freq)
    return parse_sweep({
        'name': f'short_{n_cases}', 'base': 'fleur',
        'set': {'waves.heading': 'head', 'control.mode': 'propulsion'},
        'run': {'duration_s': duration_s, 'settle_s': 0.0},
        'parameters': {
            'waves.frequency_hz': {'start': 0.5, 'stop': 0.8, 'num': n_freq},
            'waves.amplitude_m': {'start': 0.02, 'stop': 0.12, 'num': n_amp}},
        'metrics': ['mean_speed_m_s']}, source='<bench sweep short cases>')


def scheduling_split(n_cases: int = 10_000, workers: int = 2,
                     batch_sizes: Iterable[int | None] = (1, None)) -> dict:
    """Wall time of ``n_cases`` short cases on ``workers`` local workers, one case per Dask
    task (1) and batched (None: the runner's rule), split into physics (the cases' own wall
    time on the workers, ``wall_time_s`` of each row) and the rest of the workers' time
    (scheduling, transfer, the results table): workers x (wall - cluster start) - physics."""
    import pyarrow.parquet as pq
    sweep = short_sweep(n_cases)
    out = {}
    for batch in batch_sizes:
        with tempfile.TemporaryDirectory(prefix='wavefoil-bench-sweep-') as tmp:
            stats = run_sweep(sweep, out_dir=tmp, workers=workers, progress=False,
                              batch_cases=batch)
            physics = sum(pq.read_table(stats['results_parquet']).column(
                'wall_time_s').to_pylist())
        busy = stats['workers'] * (stats['wall_time_s'] - stats['cluster_start_s'])
        other = max(busy - physics, 0.0)
        name = 'one case per task' if batch == 1 else (
            'batched' if batch is None else f'{batch} cases per task')
        out[name] = {'wall_s': stats['wall_time_s'], 'physics_s': physics,
                     'scheduling_s': other, 'failed': stats['failed'],
                     'cluster_start_s': stats['cluster_start_s']}
        print(f'{stats["cases"]} cases of {sweep.fixed["simulation.duration_s"]:g} s on '
              f'{stats["workers"]} workers, {name}: {stats["wall_time_s"]:.1f} s wall '
              f'(cluster start {stats["cluster_start_s"]:.1f} s); worker time {busy:.1f} s = '
              f'physics {physics:.1f} s + scheduling and the rest {other:.1f} s '
              f'(ratio scheduling/physics {other / physics:.2f}); {stats["failed"]} failed')
    names = list(out)
    if len(names) >= 2:
        a, b = out[names[0]], out[names[-1]]
        print(f'{names[-1]} vs {names[0]}: wall {a["wall_s"] / b["wall_s"]:.2f}x faster, '
              f'scheduling {a["scheduling_s"] / max(b["scheduling_s"], 1e-9):.1f}x less')
    return out
