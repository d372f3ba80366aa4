"""The track a mission sailed: per-leg navigation metrics, a GeoJSON track and a track plot.

Per leg (``summary.json``'s ``legs[i].navigation``), from the recorded time series over ground
(HULL.east_m / north_m, the local ENU frame from the start point):

- ``end_reason``: ``arrived`` (goto / route: the last waypoint reached), ``kept``
  (station_keep: station kept for its duration), ``time limit`` (a navigating leg that ran to
  its time limit), ``duration`` (a timed leg) or ``stopped`` (the run ended inside the leg);
  the words of the helm's ``leg_log``.
- ``arrival_time_s``: from the leg start to its arrival (station_keep: to first entering the
  radius); None when it never arrived.
- ``distance_sailed_m``: the length of the track over ground.
- ``cross_track_rms_m``: RMS of the helm's cross-track error HELM.cross_track_m (goto, route).
- ``waypoints``: each waypoint's closest approach and when it was first within the
  acceptance radius (the helm's, unless the leg gives ``waypoint_radius_m``).
- ``station``: from first entering the radius to the leg end, the mean and maximum distance
  from the point, the time kept and the energy recovered over it.

The GeoJSON (RFC 7946) is a FeatureCollection in WGS-84 longitude, latitude order: the track
as one LineString, every waypoint and station point as a Point with its leg's properties.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Mapping, Sequence

import numpy as np

from wavefoil_twin.core.frames import yaw_from_compass_deg
from wavefoil_twin.core.geodesy import GeoOrigin, geodetic_from_enu
from wavefoil_twin.core.helm import ARRIVED, DURATION, KEPT, TIME_LIMIT
from wavefoil_twin.core.signals import HELM, HULL, pto_signals
from wavefoil_twin.files import atomic_path, write_json
from wavefoil_twin.missions.legs import waves_from_yaw_rad
from wavefoil_twin.sim import metrics
from wavefoil_twin.sim.engine import TimeSeries

if TYPE_CHECKING:
    from wavefoil_twin.missions.runner import MissionResult
    from wavefoil_twin.missions.spec import Leg

END_REASONS = (ARRIVED, KEPT, TIME_LIMIT, DURATION, 'stopped')
MAX_TRACK_POINTS = 5000            # GeoJSON / plot vertices (decimated evenly)
COORDINATE_DECIMALS = 8            # degrees: ~1 mm
DEFAULT_ACCEPTANCE_RADIUS_M = 1.0  # when neither the leg nor the helm says (a run without one)


def acceptance_radius_m(steppers: Sequence) -> float:
    """The helm's waypoint acceptance radius [m] (its params'), else the default."""
    for s in steppers:
        if s.name == 'helm':
            value = getattr(getattr(s, 'p', None), 'acceptance_radius_m', None)
            if value is not None:
                return float(value)
    return DEFAULT_ACCEPTANCE_RADIUS_M


def _path_length(east: np.ndarray, north: np.ndarray) -> float:
    return float(np.hypot(np.diff(east), np.diff(north)).sum()) if east.size > 1 else 0.0


def _first_within(t: np.ndarray, d: np.ndarray, radius: float) -> float | None:
    idx = np.flatnonzero(d <= radius)
    return float(t[idx[0]]) if idx.size else None


def _energy_j(ts: TimeSeries, sel: np.ndarray) -> float:
    total = 0.0
    for f in metrics.foil_ids(ts):
        key = pto_signals(f).energy_j
        if key in ts and sel.any():
            e = ts[key][sel]
            total += float(e[-1] - e[0])
    return total


def end_reason(leg: 'Leg', complete: bool, ran_steps: int, planned_steps: int) -> str:
    """Why a leg ended (see the module docstring)."""
    if not complete:
        return 'stopped'
    if leg.kind == 'timed':
        return DURATION
    if ran_steps >= planned_steps:
        return TIME_LIMIT
    return KEPT if leg.kind == 'station_keep' else ARRIVED


def _waypoints(leg: 'Leg', ts: TimeSeries, t0: float, radius: float) -> list[dict]:
    east, north, t = ts[HULL.east_m], ts[HULL.north_m], ts.t_s
    out, after = [], t0
    for e, n in leg.navigation.waypoints_m:
        d = np.hypot(east - e, north - n)
        later = t >= after                 # a route's waypoints are reached in order
        reached = _first_within(t[later], d[later], radius) if later.any() else None
        out.append({'east_m': e, 'north_m': n, 'closest_m': float(d.min()),
                    't_reached_s': reached, 'reached': reached is not None})
        after = reached if reached is not None else after
    return out


def _station(leg: 'Leg', ts: TimeSeries, t0: float) -> dict:
    nav = leg.navigation
    (e, n), = nav.waypoints_m
    d = np.hypot(ts[HULL.east_m] - e, ts[HULL.north_m] - n)
    entered = _first_within(ts.t_s, d, nav.station_radius_m)
    sel = ts.t_s >= entered if entered is not None else np.zeros(d.size, bool)
    kept = float(ts.t_s[-1] - entered) if entered is not None else 0.0
    mean = float(d[sel].mean()) if sel.any() else None
    peak = float(d[sel].max()) if sel.any() else None
    return {'east_m': e, 'north_m': n, 'radius_m': nav.station_radius_m,
            'method': nav.station_method, 'duration_s': nav.station_duration_s,
            't_entered_s': entered, 'kept_s': kept, 'mean_distance_m': mean,
            'max_distance_m': peak,
            'within_radius': peak is not None and peak <= nav.station_radius_m,
            'energy_kept_j': _energy_j(ts, sel)}


def navigation_metrics(leg: 'Leg', ts: TimeSeries, *, complete: bool, dt_s: float,
                       acceptance_radius_m: float = DEFAULT_ACCEPTANCE_RADIUS_M) -> dict:
    """The leg's navigation metrics (module docstring) from its series ``ts`` (both ends
    included); ``acceptance_radius_m``: the helm's, for legs that give none."""
    t0, t1 = float(ts.t_s[0]), float(ts.t_s[-1])
    ran = int(round((t1 - t0) / dt_s))
    planned = max(1, int(round(leg.duration_s / dt_s)))
    reason = end_reason(leg, complete, ran, planned)
    out: dict = {'kind': leg.kind, 'end_reason': reason, 'arrival_time_s': None,
                 'distance_sailed_m': None, 'cross_track_rms_m': None}
    if HULL.east_m not in ts:
        return out
    out['distance_sailed_m'] = _path_length(ts[HULL.east_m], ts[HULL.north_m])
    if leg.kind in ('goto', 'route'):
        radius = leg.navigation.acceptance_radius_m or acceptance_radius_m
        out['waypoint_radius_m'] = radius
        out['waypoints'] = _waypoints(leg, ts, t0, radius)
        if HELM.cross_track_m in ts:
            xt = ts[HELM.cross_track_m][1:]
            xt = xt[np.isfinite(xt)]
            out['cross_track_rms_m'] = float(np.sqrt(np.mean(xt ** 2))) if xt.size else None
        reached = out['waypoints'][-1]['t_reached_s']
        if reason == TIME_LIMIT and reached is not None and reached >= t1 - 1.5 * dt_s:
            out['end_reason'] = reason = ARRIVED       # arrived on the limit's very step
        if reason == ARRIVED:
            out['arrival_time_s'] = t1 - t0
    elif leg.kind == 'station_keep':
        out['station'] = _station(leg, ts, t0)
        entered = out['station']['t_entered_s']
        out['arrival_time_s'] = None if entered is None else entered - t0
        if reason == TIME_LIMIT and out['station']['kept_s'] >= \
                leg.navigation.station_duration_s - 0.5 * dt_s:
            out['end_reason'] = KEPT                   # kept its duration on the limit's step
    return out


# -- GeoJSON (RFC 7946) ----------------------------------------------------------------------------
def _lon_lat(origin: GeoOrigin, east: float, north: float) -> list[float]:
    lat, lon, _ = geodetic_from_enu(origin, float(east), float(north))
    return [round(lon, COORDINATE_DECIMALS), round(lat, COORDINATE_DECIMALS)]


def _decimated(n: int) -> np.ndarray:
    """Indices of at most MAX_TRACK_POINTS samples, the last one always included."""
    idx = np.arange(0, n, max(1, math.ceil(n / MAX_TRACK_POINTS)))
    return idx if idx.size and idx[-1] == n - 1 else np.append(idx, n - 1)


def _point_features(result: 'MissionResult', origin: GeoOrigin) -> list[dict]:
    features = []
    for rec in result.legs:
        leg, nav = rec.leg, rec.metrics.get('navigation') or {}
        for k, (e, n) in enumerate(leg.navigation.waypoints_m):
            props = {'kind': 'station' if leg.kind == 'station_keep' else 'waypoint',
                     'leg': leg.index, 'leg_name': leg.name, 'order': k,
                     'east_m': e, 'north_m': n}
            if leg.kind == 'station_keep':
                st = nav.get('station') or {}
                props.update({key: st.get(key) for key in (
                    'radius_m', 'method', 'mean_distance_m', 'max_distance_m', 'within_radius')})
                props.setdefault('radius_m', leg.navigation.station_radius_m)
            else:
                wp = (nav.get('waypoints') or [{}] * (k + 1))[k]
                props.update({'reached': wp.get('reached'), 'closest_m': wp.get('closest_m')})
            features.append({'type': 'Feature', 'properties': props,
                             'geometry': {'type': 'Point', 'coordinates': _lon_lat(origin, e, n)}})
    return features


def track_geojson(result: 'MissionResult') -> dict:
    """The mission's track as a GeoJSON FeatureCollection (RFC 7946, lon/lat WGS-84)."""
    ts, origin = result.timeseries, result.mission.origin
    idx = _decimated(ts.t_s.size)
    line = [_lon_lat(origin, ts[HULL.east_m][i], ts[HULL.north_m][i]) for i in idx]
    if len(line) < 2:                 # a LineString needs two positions
        line = line * 2
    track = {'type': 'Feature',
             'properties': {'kind': 'track', 'mission': result.mission.name,
                            'vessel': result.mission.vessel_cfg.get('name', ''),
                            't_start_s': float(ts.t_s[0]), 't_end_s': float(ts.t_s[-1]),
                            'complete': result.complete,
                            'origin_latitude_deg': origin.latitude_deg,
                            'origin_longitude_deg': origin.longitude_deg},
             'geometry': {'type': 'LineString', 'coordinates': line}}
    return {'type': 'FeatureCollection', 'features': [track, *_point_features(result, origin)]}


def write_geojson(result: 'MissionResult', path: str | Path) -> Path:
    """track.geojson (atomically)."""
    return write_json(path, track_geojson(result))


# -- the track plot --------------------------------------------------------------------------------
ARROW_PT = 14.0                     # half length of a direction arrow [points]


def _arrow(ax, k: int, yaw: float, colour: str, label: str) -> None:
    """Direction arrow number ``k`` along the plot's lower edge (isotropic points, so the
    direction reads true whatever the axes' shape), its label below it."""
    anchor = (0.07 + 0.13 * k, 0.09)
    dx, dy = ARROW_PT * math.cos(yaw), ARROW_PT * math.sin(yaw)
    ax.annotate('', xy=anchor, xycoords='axes fraction', xytext=(-dx, -dy),
                textcoords='offset points',
                arrowprops={'arrowstyle': '-|>', 'color': colour, 'lw': 1.6,
                            'shrinkA': 0, 'shrinkB': 0},
                annotation_clip=False)
    ax.annotate(label, xy=anchor, xycoords='axes fraction', xytext=(dx, -ARROW_PT - 8.0),
                textcoords='offset points', color=colour, fontsize=7, ha='center')


def _draw_leg_marks(ax, rec, colour: str, arrows: list, new_current: bool) -> None:
    """A leg's waypoints or station circle; its waves' and current's directions (where they
    change) appended to ``arrows`` as (yaw of travel, colour, label)."""
    from matplotlib.patches import Circle
    leg = rec.leg
    pts = leg.navigation.waypoints_m
    if leg.kind == 'station_keep':
        (e, n), = pts
        ax.add_patch(Circle((e, n), leg.navigation.station_radius_m, fill=False,
                            color=colour, ls='--', lw=1.2))
        ax.plot([e], [n], marker='+', color=colour, ms=10)
    elif pts:
        ax.plot([p[0] for p in pts], [p[1] for p in pts], ls=':', marker='o', ms=5,
                color=colour, mfc='none')
    if leg.index == 0 or leg.sea_changes:
        arrows.append((waves_from_yaw_rad(leg.sea) + math.pi, colour,
                       f'waves, leg {leg.index + 1}'))
    cur = leg.current_spec
    if cur.get('speed_m_s', 0.0) > 0.0 and new_current:
        arrows.append((yaw_from_compass_deg(cur.get('direction_to_deg', 0.0)), colour,
                       f"current {cur['speed_m_s']:g} m/s, leg {leg.index + 1}"))


def plot_track(result: 'MissionResult', path: str | Path) -> Path:
    """track.png: the track over ground (east, north) coloured by leg, waypoints, station
    circles, and along the lower edge arrows for the waves' travel and the current's set
    (each leg's where they change)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    ts = result.timeseries
    fig = Figure(figsize=(8, 7), layout='constrained')
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    east, north = ts[HULL.east_m], ts[HULL.north_m]
    arrows: list = []
    previous_current: dict | None = None
    for rec in result.legs:
        colour = f'C{rec.leg.index % 10}'
        sel = (ts.t_s >= rec.t_start_s - 1e-9) & (ts.t_s <= rec.t_end_s + 1e-9)
        reason = (rec.metrics.get('navigation') or {}).get('end_reason', '')
        ax.plot(east[sel], north[sel], color=colour, lw=1.2,
                label=f'{rec.leg.index + 1}: {rec.leg.name} ({rec.leg.kind}, {reason})')
        _draw_leg_marks(ax, rec, colour, arrows, rec.leg.current_spec != previous_current)
        previous_current = rec.leg.current_spec
    for k, (yaw, colour, label) in enumerate(arrows[:7]):
        _arrow(ax, k, yaw, colour, label)
    ax.plot([east[0]], [north[0]], marker='s', color='k', ms=6, label='start')
    ax.set_aspect('equal', adjustable='datalim')
    ax.set_xlabel('east [m]')
    ax.set_ylabel('north [m]')
    ax.grid(True, lw=0.3, alpha=0.6)
    ax.legend(loc='best', fontsize=7, framealpha=0.8)
    title = f"mission {result.mission.name!r}: track over ground"
    ax.set_title(title if result.complete else f'{title} (INCOMPLETE)')
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110)
    return Path(path)


def geojson_problems(doc: Mapping) -> list[str]:
    """What keeps ``doc`` from being an RFC 7946 FeatureCollection of this module's kind
    (empty: none): types, members, positions [lon, lat] in range, LineStrings of >= 2."""
    problems: list[str] = []
    if doc.get('type') != 'FeatureCollection' or not isinstance(doc.get('features'), list):
        return ['not a FeatureCollection with a features list']
    if 'crs' in doc:
        problems.append('RFC 7946 has no crs member (WGS-84 only)')
    for i, feat in enumerate(doc['features']):
        if feat.get('type') != 'Feature' or 'properties' not in feat:
            problems.append(f'features[{i}]: not a Feature with properties')
            continue
        geom = feat.get('geometry') or {}
        kind, coords = geom.get('type'), geom.get('coordinates')
        positions = coords if kind == 'LineString' else [coords] if kind == 'Point' else None
        if positions is None:
            problems.append(f'features[{i}]: geometry {kind!r} is not a Point or LineString')
            continue
        if kind == 'LineString' and len(positions) < 2:
            problems.append(f'features[{i}]: a LineString needs two or more positions')
        for p in positions:
            if not (isinstance(p, list) and len(p) in (2, 3)
                    and all(isinstance(v, (int, float)) and math.isfinite(v) for v in p)
                    and -180.0 <= p[0] <= 180.0 and -90.0 <= p[1] <= 90.0):
                problems.append(f'features[{i}]: position {p!r} is not [lon, lat] in range')
                break
    return problems


def track_files(result: 'MissionResult', out_dir: str | Path, plots: bool) -> dict[str, str]:
    """Write track.geojson (and track.png with ``plots``) for a run over ground."""
    ts = result.timeseries
    if HULL.east_m not in ts or ts.t_s.size < 1:
        return {}
    out = Path(out_dir)
    files = {'track_geojson': str(write_geojson(result, out / 'track.geojson'))}
    if plots and ts.t_s.size > 1:
        files['plot_track'] = str(plot_track(result, out / 'track.png'))
    return files

