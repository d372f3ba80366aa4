"""Build the subsystem steppers of a vessel from a resolved config (one place for both the
engine and the node graph, so both run the very same physics)."""
from __future__ import annotations

import functools
import hashlib
import io
import json
import logging
import math
from contextlib import contextmanager
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Iterator, Mapping, Sequence

import numpy as np

from wavefoil_twin.core.added_resistance import mean_speed_table
from wavefoil_twin.core.control import ControlParams, ControlStepper
from wavefoil_twin.core.environment import (
    GRAVITY_M_S2,
    KINEMATIC_VISCOSITY_M2_S,
    WATER_DENSITY_KG_M3,
)
from wavefoil_twin.core.foil import FoilParams, FoilStepper
from wavefoil_twin.core.frames import (
    current_velocity_m_s,
    wave_axis,
    wrap_deg,
    yaw_from_compass_deg,
)
from wavefoil_twin.core.geodesy import GeoOrigin, origin_of
from wavefoil_twin.core.helm import HelmParams, HelmStepper, PlanLeg, wrap_angle
from wavefoil_twin.core.hull import FoilLever, HullParams, HullStepper
from wavefoil_twin.core.hull_geometry import HullStations, coefficient_stations, wigley_stations
from wavefoil_twin.core.lifting_surface import LiftingSurface, RudderParams
from wavefoil_twin.core.maneuvering import Maneuvering, ManeuveringParams
from wavefoil_twin.core.pto import PtoParams, PtoStepper, damping_range_n_s_m
from wavefoil_twin.core.resistance import ResistanceParams
from wavefoil_twin.core.spreading import Spreading
from wavefoil_twin.core.stepper import Stepper
from wavefoil_twin.core.strip_theory import StripTheory
from wavefoil_twin.core.wave_resistance import WaveResistanceTable, wave_resistance_table
from wavefoil_twin.core.waves import SeaState, WaveStepper
from wavefoil_twin.core.windage import WindageParams
from wavefoil_twin.errors import TwinConfigError, shown
from wavefoil_twin.files import write_bytes_atomic
from wavefoil_twin.sim.config import (
    DEFAULT_DT_S,
    DEFAULT_DURATION_S,
    REQUIRED_HULL_KEYS,
    SCHEMA,
    SEA_TYPES,
    check_keys,
    check_required,
    check_run_settings,
    foil_entries,
    section,
)

HULL_FORMS = tuple(REQUIRED_HULL_KEYS)
LOG = logging.getLogger(__name__)


def _pick(cls, values: Mapping, prefix: str, **extra):
    """Construct dataclass ``cls`` from the keys of ``values`` that it has."""
    names = {f.name for f in fields(cls)}
    kwargs = {k: v for k, v in values.items() if k in names}
    kwargs.update(extra)
    try:
        return cls(**kwargs)
    except TypeError as exc:
        raise TwinConfigError(f'{prefix}: {exc}') from None


def build_stations(hull: Mapping) -> HullStations:
    """Hull stations from the ``hull`` section (coefficients, wigley or explicit stations)."""
    form = hull.get('form', 'coefficients')
    scale = hull.get('scale', 1.0)
    if not scale > 0.0:
        raise TwinConfigError(f'hull.scale must be > 0, got {scale!r}')
    n = hull.get('n_stations', 31)
    if form == 'coefficients':
        st = coefficient_stations(
            length_m=hull['length_m'], beam_m=hull['beam_m'], draft_m=hull['draft_m'],
            block_coefficient=hull['block_coefficient'],
            waterplane_coefficient=hull['waterplane_coefficient'],
            midship_coefficient=hull['midship_coefficient'],
            lcb_from_midship_m=hull.get('lcb_from_midship_m', 0.0),
            lcg_from_midship_m=hull.get('lcg_from_midship_m', 0.0), n_stations=n)
    elif form == 'wigley':
        st = wigley_stations(length_m=hull['length_m'], beam_m=hull['beam_m'],
                             draft_m=hull['draft_m'], n_stations=n,
                             lcg_from_midship_m=hull.get('lcg_from_midship_m', 0.0))
    elif form == 'stations':
        s = hull.get('stations') or {}
        st = HullStations(x_m=s.get('x_m', []), beam_m=s.get('beam_m', []),
                          draft_m=s.get('draft_m', []),
                          area_coefficient=s.get('area_coefficient', []))
    else:
        raise TwinConfigError(f'hull.form must be one of {HULL_FORMS}, got {shown(form)}')
    return st.scaled(scale) if scale != 1.0 else st


def pitch_radius_of_gyration_m(hull: Mapping, foil_x: list[float]) -> float:
    """k5 [m]: a number, or a table over the mean |x| of the foils (thesis Table 4.1)."""
    k5 = hull.get('pitch_radius_of_gyration_m', 0.25 * hull.get('length_m', 1.0))
    if isinstance(k5, Mapping):
        xs, vs = k5.get('foil_x_m'), k5.get('value_m')
        if not xs or not vs or len(xs) != len(vs):
            raise TwinConfigError('hull.pitch_radius_of_gyration_m needs equal-length foil_x_m '
                                  f'and value_m lists, got {shown(k5)}')
        x = float(np.mean(np.abs(foil_x))) if foil_x else xs[0]
        return float(np.interp(x, xs, vs))
    if not (isinstance(k5, (int, float)) and k5 > 0.0):
        raise TwinConfigError(f'hull.pitch_radius_of_gyration_m must be > 0, got {shown(k5)}')
    return float(k5)


# Froude scaling (thesis 5.4, Table 5.2) of the vessel particulars under ``hull.scale`` = lambda:
# the exponent n of lambda^n per key (lengths 1, masses 3, times 1/2, so a torsion spring
# [N m/rad] 4, a damping [N s/m] 5/2). Operating conditions (waves, speeds, commands, dt) are
# not scaled: a scaled config gives them in full-scale units.
FOIL_SCALING = {'x_m': 1, 'depth_m': 1, 'chord_m': 1, 'span_m': 1, 'cg_from_pivot_m': 1,
                'mass_kg': 3, 'pitch_inertia_kg_m2': 5, 'spring_constant_nm_per_rad': 4,
                'pitch_damping_nm_s_per_rad': 4.5, 'heave_spring_n_per_m': 2}
# PMTLG with the resistances kept: c = 3 e_c^2 / (2 eta (R_i + R_L)) scales as e_c^2, so
# e_c ~ lambda^(5/4) gives c ~ lambda^(5/2); L/R ~ lambda^(1/2); pole pitch ~ lambda.
PTO_SCALING = {'emf_constant_v_s_per_m': 1.25, 'pole_width_m': 1, 'inductance_h': 0.5,
               'friction_damping_n_s_m': 2.5}
# speed-hold gains: damping per speed error (lambda^2), per distance (lambda^1.5), damping rate
# (lambda^2); the mode transition and the speed filter are times (lambda^1/2)
CONTROL_SCALING = {'speed_kp_n_s2_m2': 2, 'speed_ki_n_s_m3': 1.5,
                   'damping_rate_n_s_m_per_s': 2, 'transition_s': 0.5, 'speed_filter_s': 0.5}


def froude_scaled(params, exponents: Mapping[str, float], scale: float):
    """A copy of dataclass ``params`` with each field in ``exponents`` times scale^n."""
    if scale == 1.0:
        return params
    return replace(params, **{k: getattr(params, k) * scale ** n for k, n in exponents.items()})


def initial_yaw_rad(cfg: Mapping) -> float:
    """ENU yaw [rad] of the config's ``hull.initial_heading_deg`` (compass; default 90, east,
    so the thesis' x axis is east)."""
    return yaw_from_compass_deg(section(cfg, 'hull').get('initial_heading_deg', 90.0))


def sea_axis(waves: Mapping, yaw0_rad: float) -> tuple[str, float]:
    """The sign ('head' | 'following') and the ENU phase axis [rad] of the ``waves`` block.

    ``heading`` (head | following) and ``relative_heading_deg`` (mu: 180 head, 0 following, 90
    waves travelling to port) are relative to the vessel's initial yaw; ``direction_from_deg``
    is the compass direction the waves come from; ``core.frames.wave_axis`` turns the angle
    into the sign and axis.
    """
    given = [k for k in ('heading', 'relative_heading_deg', 'direction_from_deg') if k in waves]
    if len(given) > 1:
        raise TwinConfigError(f'waves: give one of heading, relative_heading_deg and '
                              f'direction_from_deg, got {", ".join(given)}')
    if 'relative_heading_deg' in waves:
        mu = waves['relative_heading_deg']
    elif 'direction_from_deg' in waves:
        travel_deg = math.degrees(yaw_from_compass_deg(waves['direction_from_deg'] + 180.0))
        mu = wrap_deg(travel_deg - math.degrees(yaw0_rad))
    else:
        return waves.get('heading', 'head'), yaw0_rad
    return wave_axis(mu, yaw0_rad)


def build_sea(cfg: Mapping) -> SeaState:
    """The sea state of the ``waves`` section: regular (eq. 3.1) or JONSWAP / PM spectrum,
    long- or short-crested (``waves.spreading``), on the axis ``sea_axis`` gives."""
    waves = section(cfg, 'waves')
    kind = waves.get('type', 'regular')
    if kind not in SEA_TYPES:
        raise TwinConfigError(f'waves.type must be one of {SEA_TYPES}, got {shown(kind)}')
    heading, axis = sea_axis(waves, initial_yaw_rad(cfg))
    if kind != 'regular':
        missing = [k for k in ('significant_height_m', 'peak_period_s') if k not in waves]
        if missing:
            raise TwinConfigError(f'waves.type {kind!r} needs waves.{missing[0]} '
                                  f'(required: significant_height_m, peak_period_s)')
        gamma = waves.get('gamma', 3.3 if kind == 'jonswap' else 1.0)
        if kind == 'pierson_moskowitz' and gamma != 1.0:
            raise TwinConfigError(f'waves.gamma must be 1 for pierson_moskowitz, got {gamma!r} '
                                  '(use type jonswap)')
        tp = waves['peak_period_s']
        ramp_periods = waves.get('ramp_periods', 5.0)
        if not ramp_periods >= 0.0:
            raise TwinConfigError(f'waves.ramp_periods must be >= 0, got {ramp_periods!r}')
        return SeaState.jonswap(hs_m=waves['significant_height_m'], tp_s=tp, gamma=gamma,
                                n_components=waves.get('n_components', 200),
                                seed=waves.get('seed', 0), heading=heading,
                                ramp_s=ramp_periods * tp if tp > 0 else 0.0, axis_rad=axis,
                                spreading=build_spreading(waves))
    if 'spreading' in waves:
        raise TwinConfigError('waves.spreading needs an irregular sea (waves.type jonswap or '
                              f'pierson_moskowitz), got waves.type {kind!r}')
    return SeaState.regular(amplitude_m=waves.get('amplitude_m', 0.06),
                            frequency_hz=waves.get('frequency_hz', 0.65), heading=heading,
                            ramp_periods=waves.get('ramp_periods', 5.0),
                            phase_rad=waves.get('phase_rad', 0.0), axis_rad=axis)


def build_spreading(waves: Mapping):
    """The ``waves.spreading`` block as a core.spreading.Spreading, or None (long-crested)."""
    spec = waves.get('spreading')
    if spec is None:
        return None
    return Spreading(function=spec.get('function', 'cos2s'), exponent=spec.get('exponent', 10.0))


def wind_m_s(cfg: Mapping) -> tuple[float, float]:
    """(east, north) velocity [m/s] of the ``wind`` section (meteorological "from")."""
    wind = section(cfg, 'wind')
    speed = wind.get('speed_m_s', 0.0)
    if not speed:
        return 0.0, 0.0
    return current_velocity_m_s(speed, (wind.get('direction_from_deg', 0.0) + 180.0) % 360.0)


def build_windage(hull: Mapping) -> WindageParams | None:
    """The ``hull.windage`` profile (areas and lever at model scale, x hull.scale^2 and ^1)."""
    spec = hull.get('windage')
    if spec is None:
        return None
    scale = hull.get('scale', 1.0)
    return _pick(WindageParams, {
        **spec, 'frontal_area_m2': spec.get('frontal_area_m2', 0.0) * scale ** 2,
        'lateral_area_m2': spec.get('lateral_area_m2', 0.0) * scale ** 2,
        'lateral_centre_x_m': spec.get('lateral_centre_x_m', 0.0) * scale}, 'hull.windage')


def current_m_s(cfg: Mapping) -> tuple[float, float]:
    """(east, north) velocity [m/s] of the ``current`` section (oceanographic "towards")."""
    cur = section(cfg, 'current')
    return current_velocity_m_s(cur.get('speed_m_s', 0.0), cur.get('direction_to_deg', 0.0))


def _same_stations(a: HullStations, b: HullStations) -> bool:
    return all(np.array_equal(getattr(a, k), getattr(b, k))
               for k in ('x_m', 'beam_m', 'draft_m', 'area_coefficient'))


MAX_CACHED_STRIPS = 4                      # hulls held in memory per process
# what a cached table was computed with: a file from another method is never read back
TABLE_METHODS = 'lewis-ursell-tasai; michell with separated-run cut at 20 deg'
_STRIPS: dict[str, StripTheory] = {}
_UNWRITABLE: set[Path] = set()             # table files this process failed to write
_CACHE_DIR: list[Path] = []                  # innermost strip_cache_dir() first


def strip_key(cfg: Mapping) -> str:
    """What the hull coefficient table depends on, as a hash: the hull and environment
    sections (more than the table needs, so a key never wrongly matches)."""
    text = json.dumps({'hull': cfg.get('hull') or {}, 'environment': cfg.get('environment')
                       or {}, 'tables': TABLE_METHODS}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


# the modules a table is computed by: a change to any of them is a new shared-cache folder
_TABLE_SOURCES = ('core/strip_theory.py', 'core/wave_resistance.py', 'core/hull_geometry.py',
                  'core/sections.py', 'sim/model.py')
CACHE_ENV = 'WAVEFOIL_TWIN_CACHE'


@functools.cache
def _table_code_hash() -> str:
    root = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256(TABLE_METHODS.encode())
    for name in _TABLE_SOURCES:
        path = root / name
        digest.update(path.read_bytes() if path.is_file() else name.encode())
    return digest.hexdigest()[:12]


def shared_cache_dir() -> Path | None:
    """The folder of hull tables kept between runs (graph runs read it, so a later graph
    starts without computing its tables): ``$WAVEFOIL_TWIN_CACHE`` (empty: none), else
    ``$XDG_CACHE_HOME/wavefoil_twin`` or ``~/.cache/wavefoil_twin``; one subfolder per
    version of the table code (``_TABLE_SOURCES``), so a table is never read back by code
    that would compute it differently."""
    import os
    base = os.environ.get(CACHE_ENV)
    if base is None:
        xdg = os.environ.get('XDG_CACHE_HOME') or str(Path.home() / '.cache')
        base = str(Path(xdg) / 'wavefoil_twin')
    if not base:
        return None
    return Path(base) / f'strip_tables-{_table_code_hash()}'


@contextmanager
def strip_cache_dir(path: str | Path | None) -> Iterator[None]:
    """Within the block, ``strip_theory`` also keeps its tables as ``.npz`` files in ``path``
    (None: memory only), so that every process of one run computes a hull's table once."""
    if path is None:
        yield
        return
    _CACHE_DIR.insert(0, Path(path))
    try:
        yield
    finally:
        _CACHE_DIR.remove(Path(path))


def strip_theory(cfg: Mapping, *, cache_dir: str | Path | None = None) -> StripTheory:
    """The StripTheory of a config's hull, computed once per hull and reused.

    Held in memory per process (the last ``MAX_CACHED_STRIPS`` hulls) and, with ``cache_dir``
    (or inside ``strip_cache_dir`` blocks, innermost first), on disk as ``strip_<key>.npz``
    holding the a3, b3 table and the stations it was computed for: read from the first folder
    that has it, written into every folder that did not. A table read back is the same float64
    values, so a run gives bit for bit the results of a fresh table.
    """
    key = strip_key(cfg)
    folders = [Path(cache_dir)] if cache_dir is not None else list(_CACHE_DIR)
    if key in _STRIPS:
        # a table held in memory still goes to the folders that lack it: a graph's nodes read
        # their run's folder, and would each compute the table if this process did not write it
        strip = _STRIPS[key]
        missing = [f for f in (folder / f'strip_{key}.npz' for folder in folders)
                   if f not in _UNWRITABLE and not f.is_file()]
        if missing:
            _write_table(missing, strip, strip.stations, strip.wave_table)
        return strip
    env = section(cfg, 'environment')
    stations = build_stations(section(cfg, 'hull'))
    rho, g = env.get('rho_kg_m3', WATER_DENSITY_KG_M3), env.get('g_m_s2', GRAVITY_M_S2)
    michell = section(cfg, 'hull').get('wave_resistance', 'michell') == 'michell'
    table = wave = None
    missing = []
    for folder in folders:
        file = folder / f'strip_{key}.npz'
        if table is None:
            table, wave = _read_table(file, stations, michell, g)
        if table is None or not file.is_file():
            missing.append(file)
    strip = StripTheory(stations, rho_kg_m3=rho, g_m_s2=g, table=table)
    if michell and wave is None:
        wave = wave_resistance_table(stations, rho_kg_m3=rho, g_m_s2=g)
    strip.wave_table = wave
    if missing:
        _write_table(missing, strip, stations, wave)
    if len(_STRIPS) >= MAX_CACHED_STRIPS:
        _STRIPS.pop(next(iter(_STRIPS)))
    _STRIPS[key] = strip
    return strip


_STATION_ARRAYS = ('x_m', 'beam_m', 'draft_m', 'area_coefficient')


def _write_table(files: Sequence[Path], strip: StripTheory, stations: HullStations,
                 wave: WaveResistanceTable | None) -> None:
    buffer = io.BytesIO()
    extra = ({'wave_tau': np.asarray(wave.tau), 'wave_coefficient':
              np.asarray(wave.coefficients_kg_m)} if wave is not None else {})
    np.savez(buffer, a3=strip.a3, b3=strip.b3, **extra,
             **{f'stations_{k}': getattr(stations, k) for k in _STATION_ARRAYS})
    for file in files:
        try:
            write_bytes_atomic(file, buffer.getvalue())
        except OSError as exc:      # a cache that cannot be written costs time, not the run
            _UNWRITABLE.add(file)   # said once: a table held in memory does not try it again
            LOG.warning('hull table not cached in %s: %s', file, exc)


def _read_table(file: Path, stations: HullStations, michell: bool, g_m_s2: float
                ) -> tuple[tuple[np.ndarray, np.ndarray] | None, WaveResistanceTable | None]:
    """((a3, b3), Michell table or None) from a cache file written for these very stations
    (and holding the Michell table if ``michell``), else (None, None)."""
    try:
        with np.load(file, allow_pickle=False) as data:
            if not all(np.array_equal(data[f'stations_{k}'], getattr(stations, k),
                                      equal_nan=True) for k in _STATION_ARRAYS):
                return None, None
            wave = (WaveResistanceTable(stations.length_m, g_m_s2, data['wave_tau'],
                                        data['wave_coefficient']) if michell else None)
            return (data['a3'], data['b3']), wave
    except (OSError, KeyError, ValueError):
        return None, None


@dataclass
class Vessel:
    """Everything built from a config: the steppers and the objects they share."""

    stations: HullStations
    strip: StripTheory
    sea: SeaState
    foils: dict[str, FoilParams]
    hull: HullParams
    steppers: list[Stepper]
    maneuvering: Maneuvering       # sway-yaw model (the hull uses it with horizontal_plane free)

    @property
    def control(self) -> ControlStepper:
        return next(s for s in self.steppers if isinstance(s, ControlStepper))


def build_vessel(cfg: Mapping, *, strip: StripTheory | None = None,
                 plan: Sequence[PlanLeg] | None = None) -> Vessel:
    """Build hull, waves, foils, PTOs and controller from a resolved config.

    ``strip``: a StripTheory built earlier for the very same hull; by default the one
    ``strip_theory`` keeps for the hull (its coefficient table takes seconds to compute).
    ``plan``: the legs a helm follows (core/helm.py). A helm (stepper 'helm', which the
    controller then follows) is built when a plan is given or the config has a ``helm:``
    section; otherwise there is none and the run is the same as without this option.
    """
    check_keys(cfg, SCHEMA, '')          # a config changed after loading is checked again
    check_required(cfg)
    env = section(cfg, 'environment')
    rho = env.get('rho_kg_m3', WATER_DENSITY_KG_M3)
    g = env.get('g_m_s2', GRAVITY_M_S2)
    hull_cfg = section(cfg, 'hull')
    scale = hull_cfg.get('scale', 1.0)
    stations = build_stations(hull_cfg)
    sea = build_sea(cfg)                 # before the strip-theory table: it takes seconds
    if strip is not None and not (_same_stations(strip.stations, stations) and strip.rho == rho
                                  and strip.g == g):
        raise TwinConfigError('build_vessel: the StripTheory passed in is for another hull')
    strip = strip or strip_theory(cfg)
    for om in sea.omegas_rad_s:
        strip.check_frequency(float(om), 'waves.frequency_hz' if sea.is_regular
                              else 'waves (a component of the spectrum)')
    foils = {}
    model_foil_x = []
    for fid, entry in foil_entries(cfg).items():
        if 'x_m' not in entry:
            raise TwinConfigError(f'foils.{fid}.x_m (pivot position from the LCG) is required')
        foils[fid] = _pick(FoilParams, entry, f'foils.{fid}', rho_kg_m3=rho)
        model_foil_x.append(foils[fid].x_m)
        foils[fid] = froude_scaled(foils[fid], FOIL_SCALING, scale)
    foil_mass = sum(f.mass_kg for f in foils.values())
    mass = hull_cfg.get('mass_kg')
    if mass is None:
        mass = rho * stations.displacement_m3
    mass *= scale ** 3 if 'mass_kg' in hull_cfg else 1.0
    k5 = pitch_radius_of_gyration_m(hull_cfg, model_foil_x) * scale
    # slender hull: the yaw radius of gyration is close to the pitch one (ITTC 7.5-02-07-03.1)
    kzz = hull_cfg.get('yaw_radius_of_gyration_m', k5 / scale) * scale
    inertia = (mass + foil_mass) * k5 ** 2 - sum(f.mass_kg * f.x_m ** 2 for f in foils.values())
    if not inertia > 0.0:
        raise TwinConfigError(f'hull pitch inertia without the foils is {inertia!r} kg m^2: '
                              'the radius of gyration is too small for the foil masses')
    wetted = (hull_cfg.get('wetted_surface_m2') or 0.0) * scale ** 2 \
        or stations.wetted_surface_m2()
    resistance = ResistanceParams(
        length_m=stations.length_m, wetted_surface_m2=wetted,
        form_factor=hull_cfg.get('form_factor', 0.1),
        strut_chord_m=hull_cfg.get('strut_chord_m', 0.06) * scale,
        strut_thickness_m=hull_cfg.get('strut_thickness_m', 0.012) * scale,
        strut_submerged_span_m=hull_cfg.get('strut_submerged_span_m', 0.25) * scale,
        strut_count=len(foils), rho_kg_m3=rho,
        kinematic_viscosity_m2_s=env.get('kinematic_viscosity_m2_s', KINEMATIC_VISCOSITY_M2_S),
        wave_table=_wave_table(hull_cfg, strip, rho, g))
    levers = tuple(FoilLever(foil_id=fid, x_m=f.x_m, depth_m=f.depth_m, chord_m=f.chord_m,
                             span_m=f.span_m) for fid, f in foils.items())
    yaw0 = initial_yaw_rad(cfg)
    hull = _pick(HullParams, hull_cfg, 'hull', mass_kg=mass, pitch_inertia_kg_m2=inertia,
                 surge_mass_kg=mass + foil_mass, resistance=resistance, foils=levers,
                 rho_kg_m3=rho, g_m_s2=g, initial_yaw_rad=yaw0, current_m_s=current_m_s(cfg),
                 windage=build_windage(hull_cfg), wind_m_s=wind_m_s(cfg))
    pto = froude_scaled(_pick(PtoParams, section(cfg, 'pto'), 'pto'), PTO_SCALING, scale)
    lo, hi = damping_range_n_s_m(pto)
    control_cfg = {'min_damping_n_s_m': lo, 'max_damping_n_s_m': hi, **section(cfg, 'control')}
    if scale != 1.0:
        defaults = ControlParams()
        control_cfg.update({k: control_cfg.get(k, getattr(defaults, k)) * scale ** n
                            for k, n in CONTROL_SCALING.items()})
        for key in ('min_damping_n_s_m', 'max_damping_n_s_m'):    # given at model scale
            if key in section(cfg, 'control'):
                control_cfg[key] *= scale ** 2.5
    speeds = _added_resistance_speeds(stations, g)
    following = head = None
    if hull.following_added_resistance == 'gerritsma_beukelman':
        following = mean_speed_table(strip, hull, {}, speeds)
    if hull_cfg.get('head_added_resistance', 'joosen') == 'gerritsma_beukelman':
        # the foils' lift damping radiates too where eq. 3.55 has its foil terms
        head = mean_speed_table(strip, hull, foils if hull.added_resistance_foil_terms else {},
                                speeds)
    maneuvering = build_maneuvering(cfg, stations, mass_kg=hull.surge_mass_kg,
                                    yaw_inertia_kg_m2=(mass + foil_mass) * kzz ** 2,
                                    rho_kg_m3=rho)
    free = hull_cfg.get('horizontal_plane', 'free') == 'free'
    spans = {fid: f.span_m for fid, f in foils.items()}
    steppers: list[Stepper] = [WaveStepper(sea, tuple(foils), initial_yaw_rad=yaw0,
                                           spans_m=spans),
                               HullStepper(hull, strip, sea, following_resistance=following,
                                           head_resistance=head,
                                           maneuvering=maneuvering if free else None)]
    steppers += [FoilStepper(fid, f, initial_yaw_rad=yaw0) for fid, f in foils.items()]
    steppers += [PtoStepper(fid, pto) for fid in foils]
    rudder = maneuvering.params.rudder           # its angle_deg: the helm's first command
    control_cfg['rudder_angle_rad'] = math.radians(rudder.angle_deg) if rudder else 0.0
    helm = plan is not None or 'helm' in cfg
    if helm:
        steppers.append(build_helm(cfg, plan or (), maneuvering=maneuvering))
        control_cfg['follow_helm'] = True
    steppers.append(ControlStepper(_pick(ControlParams, control_cfg, 'control')))
    return Vessel(stations, strip, sea, foils, hull, steppers, maneuvering)


def helm_params(cfg: Mapping, maneuvering: Maneuvering | None = None) -> HelmParams:
    """The HelmParams of a config: its ``helm:`` section (full-scale values, not scaled),
    the rudder's limits (``rudder:``, scaled as the hull's), ``control.command_timeout_s``
    and the direction the config's waves come from."""
    hull_cfg = section(cfg, 'hull')
    if cfg.get('rudder') is None:
        raise TwinConfigError('helm: the vessel has no rudder to steer with (add a rudder: '
                              'section, as config/autonaut5m.yaml has)')
    if hull_cfg.get('horizontal_plane', 'free') != 'free':
        raise TwinConfigError(f'helm: hull.horizontal_plane must be free to steer, got '
                              f'{shown(hull_cfg.get("horizontal_plane"))}')
    if maneuvering is None:
        maneuvering = build_vessel({k: v for k, v in cfg.items() if k != 'helm'}).maneuvering
    rudder = maneuvering.params.rudder
    heading, axis = sea_axis(section(cfg, 'waves'), initial_yaw_rad(cfg))
    waves_from = axis if heading == 'head' else wrap_angle(axis + math.pi)
    return _pick(HelmParams, section(cfg, 'helm'), 'helm', max_rudder_rad=rudder.max_angle_rad,
                 max_rudder_rate_rad_s=rudder.max_rate_rad_s, waves_from_yaw_rad=waves_from,
                 command_timeout_s=section(cfg, 'control').get('command_timeout_s'),
                 origin=geo_origin(cfg))


def geo_origin(cfg: Mapping) -> GeoOrigin:
    """odom's WGS-84 origin, from the config's ``navigation`` section (core.geodesy.origin_of)."""
    return origin_of(section(cfg, 'navigation'))


def build_helm(cfg: Mapping, plan: Sequence[PlanLeg] = (), dt_s: float | None = None, *,
               maneuvering: Maneuvering | None = None) -> HelmStepper:
    """The helm stepper of a config following ``plan`` (core/helm.py) at macro step ``dt_s``
    (default the config's ``simulation.dt_s``); ``maneuvering`` is the vessel's, if built."""
    if dt_s is None:
        dt_s = simulation_settings(cfg)[1]
    return HelmStepper(helm_params(cfg, maneuvering), plan, dt_s=dt_s)


def set_rudder_command(steppers: Sequence[Stepper], angle_rad: float) -> None:
    """Command the rudder angle [rad, + turns to port] as an autopilot's control/rudder_angle
    does: through the helm when one runs (an override of its steering), else through the
    run's controller (the hull's rudder follows at its rate limit from the next step)."""
    helm = next((s for s in steppers if isinstance(s, HelmStepper)), None)
    if helm is not None:
        helm.command(rudder_angle_rad=angle_rad)
        return
    next(s for s in steppers if isinstance(s, ControlStepper)).command(rudder_angle_rad=angle_rad)


def _added_resistance_speeds(stations: HullStations, g: float) -> list[float]:
    """The speeds [m/s] a following sea's added resistance is tabulated at: Fn 0 to 0.4."""
    top = 0.4 * math.sqrt(g * stations.length_m)
    return [top * i / 8 for i in range(9)]


def _wave_table(hull_cfg: Mapping, strip: StripTheory, rho: float,
                g: float) -> WaveResistanceTable | None:
    """The hull's wave-resistance table for ``hull.wave_resistance`` (None: none): the one
    ``strip_theory`` built with the strip, or (a strip built otherwise) a fresh one."""
    if hull_cfg.get('wave_resistance', 'michell') == 'none':
        return None
    table = getattr(strip, 'wave_table', None)
    return table if table is not None else wave_resistance_table(strip.stations, rho_kg_m3=rho,
                                                                 g_m_s2=g)


def build_steppers(cfg: Mapping, plan: Sequence[PlanLeg] | None = None) -> list[Stepper]:
    """The steppers named 'wave', 'hull', 'foil.<id>', 'pto.<id>', 'control' (and 'helm'
    with a ``helm:`` section or a ``plan``, see build_vessel)."""
    return build_vessel(cfg, plan=plan).steppers


def simulation_settings(cfg: Mapping) -> tuple[float, float, float]:
    """(duration_s, dt_s, settle_s) with their defaults."""
    sim = section(cfg, 'simulation')
    duration = sim.get('duration_s', DEFAULT_DURATION_S)
    dt = sim.get('dt_s', DEFAULT_DT_S)
    check_run_settings(dt_s=dt, duration_s=duration)
    settle = sim.get('settle_s', min(30.0, 0.5 * duration))
    if not settle >= 0.0:
        raise TwinConfigError(f'simulation.settle_s must be >= 0, got {settle!r}')
    if settle >= duration:
        # a run shortened with --duration keeps its second half for the averages
        LOG.warning('simulation.settle_s=%g is not below duration_s=%g: averaging over the '
                    'second half of the run', settle, duration)
        settle = 0.5 * duration
    return duration, dt, settle


__all__ = ['build_vessel', 'build_steppers', 'build_helm', 'helm_params', 'build_stations',
           'simulation_settings', 'strip_theory', 'strip_cache_dir', 'math']


def build_maneuvering(cfg: Mapping, stations: HullStations, *, mass_kg: float,
                      yaw_inertia_kg_m2: float, rho_kg_m3: float) -> Maneuvering:
    """The horizontal-plane model, a ``core.maneuvering.Maneuvering``, of a config's
    ``rudder`` and ``maneuvering`` sections and its foils' struts, for the (full-scale)
    ``stations`` and the rigid body's ``mass_kg`` and ``yaw_inertia_kg_m2`` about the LCG.

    One strut per foil at the foil's x, from the hull bottom (the local draft; the free
    surface beyond the hull's ends) down to the foil's pivot depth, of chord
    ``maneuvering.strut_chord_m`` (default ``hull.strut_chord_m``). Lengths of both sections
    are given at model scale and scaled by ``hull.scale`` like the other particulars, the
    rudder's rate by scale^-1/2 (a time^-1); angles are not scaled. No ``rudder`` section: no
    rudder. The rudder's ``depth_m`` (its span's centre) defaults to the local draft + span/2.
    """
    hull = section(cfg, 'hull')
    scale = hull.get('scale', 1.0)
    man = section(cfg, 'maneuvering')
    chord = man.get('strut_chord_m', hull.get('strut_chord_m',
                                              ResistanceParams.strut_chord_m)) * scale

    def draft_at(x: float) -> float:
        return float(np.interp(x, stations.x_m, stations.draft_m, left=0.0, right=0.0))

    struts = []
    for fid, entry in foil_entries(cfg).items():
        foil = froude_scaled(_pick(FoilParams, entry, f'foils.{fid}', rho_kg_m3=rho_kg_m3),
                             FOIL_SCALING, scale)
        top = draft_at(foil.x_m)
        if foil.depth_m <= top:
            raise TwinConfigError(f'foils.{fid}.depth_m={foil.depth_m:g} m is not below the '
                                  f'hull bottom ({top:g} m at x={foil.x_m:g} m): no strut')
        struts.append(LiftingSurface(x_m=foil.x_m, chord_m=chord, span_m=foil.depth_m - top,
                                     depth_m=0.5 * (foil.depth_m + top), name=f'strut.{fid}'))
    rudder = None
    if cfg.get('rudder') is not None:
        r = section(cfg, 'rudder')
        for key in ('x_m', 'chord_m', 'span_m'):
            if key not in r:
                raise TwinConfigError(f'rudder.{key} is required (required: rudder.x_m, '
                                      'rudder.chord_m, rudder.span_m)')
        x, span = r['x_m'] * scale, r['span_m'] * scale
        depth = r['depth_m'] * scale if 'depth_m' in r else draft_at(x) + 0.5 * span
        surface = _pick(LiftingSurface, {k: v for k, v in r.items() if k in (
            'stall_angle_deg', 'aspect_ratio_factor')}, 'rudder', x_m=x,
            chord_m=r['chord_m'] * scale, span_m=span, depth_m=depth, name='rudder')
        limits = {k: r[k] for k in ('max_angle_deg', 'angle_deg') if k in r}
        if 'max_rate_deg_s' in r:
            limits['max_rate_deg_s'] = r['max_rate_deg_s'] * scale ** -0.5
        rudder = RudderParams(surface=surface, **limits)
    params = _pick(ManeuveringParams, {k: v for k, v in man.items() if k != 'strut_chord_m'},
                   'maneuvering', rudder=rudder, struts=tuple(struts))
    return Maneuvering(params, stations, mass_kg=mass_kg, yaw_inertia_kg_m2=yaw_inertia_kg_m2,
                       rho_kg_m3=rho_kg_m3)
