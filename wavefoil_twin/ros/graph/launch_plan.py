"""What launch/twin_launch.py starts, worked out without the ROS `launch` package.

`ros2 launch wavefoil_twin twin_launch.py` declares ARGUMENTS and hands their values to
plan_launch(), which checks them (TwinConfigError naming the argument, before any node starts)
and returns the nodes with their parameters: one per stepper of the config's model (as the
graph's processes layout starts them), navigation when the run has it, the recorder and the
sim clock, whose exit ends the launch. Every default works: the config is the package's
FLEUR model (found in its share directory, or in the source tree), the run's length and step
are the config's, and the bag goes to a new time-stamped directory, so a second launch does not
meet the first one's bag.
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from wavefoil_twin.errors import TwinConfigError, shown

PACKAGE = 'wavefoil_twin'
DEFAULT_CONFIG = 'fleur.yaml'
CLOCK_NODE = 'sim_clock'


@dataclass(frozen=True)
class LaunchArgument:
    """One `ros2 launch` argument: name:=value."""

    name: str
    default: str
    description: str


ARGUMENTS = (
    LaunchArgument('config_file', '', "run configuration YAML (a path or a shipped name); "
                   "empty: the package's config/fleur.yaml"),
    LaunchArgument('duration_s', '', "sim time to run [s]; empty: the config's "
                   'simulation.duration_s'),
    LaunchArgument('dt_s', '', "macro step [s]; empty: the config's simulation.dt_s"),
    LaunchArgument('mode', 'lockstep', 'sim clock: lockstep (as fast as the nodes go) or '
                   'realtime (paced to the wall clock)'),
    LaunchArgument('bag_dir', '', 'recorder output directory (must not exist or be empty); '
                   'empty: a new bags/<config>-<UTC time>-<pid>/ under the current directory'),
    LaunchArgument('namespace', '', 'ROS namespace of every node and topic but /clock '
                   '(e.g. boat1); empty: /'),
    LaunchArgument('use_sim_time', 'true', 'the nodes step on the sim clock (/clock); '
                   'true is the only value they run with (mode:=realtime paces the sim clock '
                   'to the wall clock)'),
)


@dataclass(frozen=True)
class NodeLaunch:
    """One node of the launch: its console script, name and parameters."""

    executable: str
    name: str
    parameters: dict[str, Any] = field(default_factory=dict)
    ends_run: bool = False              # the launch shuts down when this node exits


@dataclass(frozen=True)
class LaunchPlan:
    """The checked arguments and the nodes they start."""

    config_file: str
    duration_s: float
    dt_s: float
    mode: str
    bag_dir: str
    namespace: str                      # '' or an absolute namespace ('/boat1')
    nodes: tuple[NodeLaunch, ...]


def share_config(name: str = DEFAULT_CONFIG) -> Path:
    """A shipped config: the installed package's share/wavefoil_twin/config (ament index),
    else the source tree's config/ (run from a checkout)."""
    try:
        from ament_index_python.packages import (
            PackageNotFoundError,
            get_package_share_directory,
        )
        try:
            candidate = Path(get_package_share_directory(PACKAGE)) / 'config' / name
            if candidate.is_file():
                return candidate
        except (PackageNotFoundError, OSError):    # not installed / no ament environment
            pass
    except ImportError:
        pass
    from wavefoil_twin.sim.config import config_dirs
    for base in config_dirs():
        if (base / name).is_file():
            return base / name
    raise TwinConfigError(f'config_file: the default {name!r} is in neither the {PACKAGE} '
                          'share directory nor the source tree (give config_file:=PATH)')


def default_bag_dir(config_file: str | Path, now: float | None = None,
                    pid: int | None = None) -> Path:
    """A new directory for each launch: bags/<config stem>-<UTC date-time>-<pid>[-k], k = 2,
    3, ... if that one exists already (absolute, so every node reads it alike)."""
    from wavefoil_twin.files import label_dir, unused_dir
    stamp = time.strftime('%Y%m%dT%H%M%SZ', time.gmtime(time.time() if now is None else now))
    pid = os.getpid() if pid is None else pid
    return unused_dir(label_dir('bags', f'{Path(config_file).stem}-{stamp}-{pid}').absolute())


def check_bag_dir(path: Path) -> Path:
    """A bag_dir:= given: a writable place that is new or an empty directory."""
    from wavefoil_twin.files import check_output_dir
    bag = check_output_dir(path, 'bag_dir:=').absolute()
    if bag.is_dir() and any(bag.iterdir()):
        raise TwinConfigError(f'bag_dir:={shown(str(path))} already holds files (give a new '
                              'directory, or leave bag_dir empty for a new time-stamped one)')
    return bag


def vessel_cache_dir() -> Path:
    """Where the launch keeps the hull's coefficient tables, computed once for every node:
    $XDG_CACHE_HOME/wavefoil_twin/vessel (default ~/.cache/...); keyed by the hull, so runs
    of one hull share them."""
    base = os.environ.get('XDG_CACHE_HOME') or Path.home() / '.cache'
    return Path(base) / PACKAGE / 'vessel'


def _flag(name: str, text: str) -> bool:
    value = text.strip().lower()
    if value not in ('true', 'false'):
        raise TwinConfigError(f'{name}:= must be true or false, got {shown(text)}')
    return value == 'true'


def _number(name: str, text: str, fallback: float) -> float:
    if not text.strip():
        return float(fallback)
    try:
        return float(text)
    except ValueError:
        raise TwinConfigError(f'{name}:= must be a number, got {shown(text)}') from None


def plan_launch(values: Mapping[str, str] | None = None) -> LaunchPlan:
    """The launch's nodes from its argument values (missing ones take ARGUMENTS' defaults);
    TwinConfigError naming the argument, value and what is allowed."""
    from wavefoil_twin.ros.graph.domain import check_namespace
    from wavefoil_twin.ros.nodes.params import CLOCK_MODES
    from wavefoil_twin.sim.config import (
        check_navigation,
        check_run_settings,
        find_config,
        load_config,
    )
    from wavefoil_twin.sim.model import simulation_settings
    given = {a.name: a.default for a in ARGUMENTS} | dict(values or {})
    unknown = sorted(set(given) - {a.name for a in ARGUMENTS})
    if unknown:
        raise TwinConfigError(f'unknown launch arguments {unknown}; have '
                              f'{[a.name for a in ARGUMENTS]}')
    if not _flag('use_sim_time', given['use_sim_time']):
        raise TwinConfigError("use_sim_time:=false: the twin's nodes step on the sim clock "
                              '(/clock from sim_clock) and have no wall-clock mode; give '
                              'mode:=realtime to pace the sim clock to the wall clock')
    mode = given['mode']
    if mode not in CLOCK_MODES:
        raise TwinConfigError(f'mode:= must be one of {CLOCK_MODES}, got {shown(mode)}')
    config = (find_config(given['config_file']) if given['config_file'] else share_config())
    config = config.resolve()
    cfg = load_config(config)
    cfg_duration, cfg_dt, _ = simulation_settings(cfg)
    duration_s = _number('duration_s', given['duration_s'], cfg_duration)
    dt_s = _number('dt_s', given['dt_s'], cfg_dt)
    check_run_settings(dt_s=dt_s, duration_s=duration_s)
    check_navigation(cfg, dt_s)                    # the sensor rates at this dt
    namespace = check_namespace(given['namespace'])
    bag_dir = check_bag_dir(Path(given['bag_dir'])) if given['bag_dir'] else \
        default_bag_dir(config)
    common = {'config_file': str(config), 'dt_s': dt_s, 'mode': mode,
              'vessel_cache': str(vessel_cache_dir())}
    return LaunchPlan(str(config), duration_s, dt_s, mode, str(bag_dir), namespace,
                      launch_nodes(common, duration_s, str(bag_dir)))


def launch_nodes(common: Mapping[str, Any], duration_s: float,
                 bag_dir: str) -> tuple[NodeLaunch, ...]:
    """One node per stepper of the config's model, navigation if the run has it, the recorder
    and the sim clock (last; the launch ends when it exits)."""
    from wavefoil_twin.ros.nodes import navigation
    from wavefoil_twin.ros.nodes.factory import executable
    from wavefoil_twin.ros.nodes.params import load_model
    from wavefoil_twin.ros.topics import node_name
    from wavefoil_twin.sim.model import strip_cache_dir
    with strip_cache_dir(common.get('vessel_cache') or None):
        steppers = load_model(common['config_file'], [])
    on_sim_clock = {**common, 'use_sim_time': True}
    nodes = []
    for s in steppers:
        module, extra = executable(s.name)
        nodes.append(NodeLaunch(module, node_name(s.name), {**on_sim_clock, **extra}))
    if navigation.common_plan(steppers, common) is not None:
        nodes.append(NodeLaunch('navigation', navigation.NAVIGATION_NODE, on_sim_clock))
    nodes.append(NodeLaunch('recorder', 'recorder', {**on_sim_clock, 'bag_dir': bag_dir}))
    nodes.append(NodeLaunch(CLOCK_NODE, CLOCK_NODE, {**common, 'use_sim_time': False,
                                                     'duration_s': duration_s}, ends_run=True))
    return tuple(nodes)
