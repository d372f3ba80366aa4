"""The metrics a sweep row keeps: dotted paths into the run summary, and derived metrics.

``*`` matches every entry of a level (every foil); ``'*'`` alone keeps every scalar of the
summary. Derived metrics (``DERIVED_METRICS``) are computed on the worker from the resolved
config and the summary.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Mapping, Sequence

from wavefoil_twin.core.environment import GRAVITY_M_S2
from wavefoil_twin.sweeps import SweepFileError

BOOK_COLUMNS = ('case', 'config_hash', 'status', 'error')
NOT_METRICS = (*BOOK_COLUMNS, 'name', 'complete', 'warnings')   # summary keys that are no metric


def waterline_length_m(cfg: Mapping) -> float:
    """Waterline length L [m] of the (possibly scaled) hull of a resolved config."""
    hull = cfg.get('hull') or {}
    scale = float(hull.get('scale', 1.0))
    if hull.get('form', 'coefficients') == 'stations':
        x = (hull.get('stations') or {}).get('x_m') or [0.0]
        return scale * float(max(x) - min(x))
    return scale * float(hull.get('length_m', math.nan))


def _gravity(cfg: Mapping) -> float:
    return float((cfg.get('environment') or {}).get('g_m_s2', GRAVITY_M_S2))


def _wavelength_over_length(cfg: Mapping, summary: Mapping) -> float:
    """lambda / L of the deep-water regular wave, lambda = g / (2 pi f^2) (NaN if irregular)."""
    waves = cfg.get('waves') or {}
    if waves.get('type', 'regular') != 'regular':
        return math.nan
    f_hz = float(waves.get('frequency_hz', 0.65))
    return _gravity(cfg) / (2.0 * math.pi * f_hz ** 2) / waterline_length_m(cfg)


def _relative_speed_drift(cfg: Mapping, summary: Mapping) -> float:
    """speed_drift_m_s / mean_speed_m_s: the drift of the mean speed between the settled
    window's halves as a fraction of the mean (NaN at zero mean speed)."""
    mean = summary['mean_speed_m_s']
    return summary['speed_drift_m_s'] / mean if mean else math.nan


def _validity_outside(cfg: Mapping, summary: Mapping) -> str | None:
    """The run's validity lines (``sim.validity``: each check it failed, with its figure)
    joined by '; ', '' inside every range, None for a model without a hull."""
    v = summary.get('validity')
    return None if v is None else '; '.join(v['outside'])


def _total(group: str, metric: str) -> Callable[[Mapping, Mapping], float]:
    def total(cfg: Mapping, summary: Mapping) -> float:
        return float(sum(entry[metric] for entry in summary[group].values()))
    total.__doc__ = f'Sum of {group}.<id>.{metric} over every foil.'
    return total


DERIVED_METRICS: dict[str, Callable[[Mapping, Mapping], float]] = {
    'wavelength_over_length': _wavelength_over_length,
    'relative_speed_drift': _relative_speed_drift,
    'validity_outside': _validity_outside,
    'total_mean_power_w': _total('pto', 'mean_power_w'),
    'total_mean_thrust_n': _total('foils', 'mean_thrust_n'),
}


def lookup(summary: Mapping, cfg: Mapping, name: str) -> Any:
    """The value of metric ``name`` (a dotted summary path or a derived metric)."""
    if name in DERIVED_METRICS:
        return DERIVED_METRICS[name](cfg, summary)
    node: Any = summary
    for part in name.split('.'):
        node = node[part]
    return node


def _leaves(node: Mapping, prefix: str = '') -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in node.items():
        if isinstance(v, Mapping):
            out.update(_leaves(v, f'{prefix}{k}.'))
        elif not isinstance(v, (list, tuple)):
            out[f'{prefix}{k}'] = v
    return out


def resolve_metrics(patterns: Sequence[str], summary: Mapping, where: str) -> list[str]:
    """Metric column names from dotted paths, '*' wildcards and derived metric names.

    Checked against a summary of the base config; an unknown path names the allowed keys.
    """
    # '*' keeps numbers and flags: the summary's words (validity sources, notes) are no metric
    leaves = [k for k, v in _leaves(summary).items()
              if k not in NOT_METRICS and not isinstance(v, str)]
    names: list[str] = []
    for pattern in patterns:
        if pattern in NOT_METRICS:
            raise SweepFileError(f'{where}: {pattern!r} is not a metric (every row has its '
                                 f'own {list(BOOK_COLUMNS)} columns)')
        if pattern == '*':
            found = leaves + list(DERIVED_METRICS)
        elif pattern in DERIVED_METRICS:
            found = [pattern]
        else:
            found = _match(pattern, summary, where)
        names += [n for n in found if n not in names]
    return names


def _match(pattern: str, summary: Mapping, where: str) -> list[str]:
    nodes: list[tuple[str, Any]] = [('', summary)]
    for part in pattern.split('.'):
        nxt = []
        for prefix, node in nodes:
            if not isinstance(node, Mapping):
                raise SweepFileError(f'{where}: metric {pattern!r}: {prefix.rstrip(".")!r} is '
                                     'a value, not a group')
            if part == '*':
                nxt += [(f'{prefix}{k}.', v) for k, v in node.items()]
            elif part in node:
                nxt.append((f'{prefix}{part}.', node[part]))
            else:
                level = f'under {prefix.rstrip(".")!r}' if prefix else 'at the top level'
                extra = f' (or a derived metric: {sorted(DERIVED_METRICS)})' if not prefix else ''
                raise SweepFileError(f'{where}: unknown metric {pattern[:120]!r}: '
                                     f'{part[:60]!r} is not in the summary {level}; allowed: '
                                     f'{sorted(node)}{extra}')
        nodes = nxt
    out = []
    for prefix, node in nodes:
        if isinstance(node, Mapping):
            raise SweepFileError(f'{where}: metric {pattern!r} is a group; pick one of '
                                 f'{sorted(node)}')
        if isinstance(node, (list, tuple)):
            raise SweepFileError(f'{where}: metric {pattern!r} is a list, not a scalar')
        out.append(prefix.rstrip('.'))
    return out
