"""Signal names of every stepper, spelled once: the vocabulary of the engine, the nodes, the topic
contract and the reports.

A signal is a float keyed by ``'<stepper>.<quantity_unit>'`` (core/stepper.py). Each producer has
a frozen dataclass here whose fields are its quantities; an instance holds the full names, so
``HULL.surge_speed_m_s == 'hull.surge_speed_m_s'`` and a misspelt quantity is an AttributeError
where it is written, not a KeyError at run time. The steppers read each other's outputs (Jacobi
coupling: hull <-> foils <-> waves), so the names live in this leaf module rather than in the
stepper modules, which would import one another.

Steppers with one instance per foil (``foil.<id>``, ``pto.<id>``, ``wave.orbital.<id>``) get
their names from ``foil_signals(id)`` and the like; ``'{id}'`` as the id gives the templates the
topic contract (ros/topics.py) expands.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, fields
from typing import TypeVar

T = TypeVar('T')


def _named(cls: type[T], prefix: str) -> T:
    """An instance of the name record ``cls`` whose every field holds '<prefix>.<field name>'."""
    return cls(**{f.name: f'{prefix}.{f.name}' for f in fields(cls)})


def names_of(record) -> tuple[str, ...]:
    """The full signal names a name record holds, in field order."""
    return tuple(getattr(record, f.name) for f in fields(record))


def quantities(cls) -> tuple[str, ...]:
    """The quantity names (signal names without the stepper prefix) of a name record class."""
    return tuple(f.name for f in fields(cls))


@dataclass(frozen=True)
class HullSignals:
    """Outputs of the hull stepper ('hull'), core/hull.py."""

    x_m: str
    surge_speed_m_s: str
    surge_accel_m_s2: str
    heave_m: str
    heave_rate_m_s: str
    heave_accel_m_s2: str
    pitch_rad: str
    pitch_rate_rad_s: str
    pitch_accel_rad_s2: str
    encounter_frequency_rad_s: str
    resistance_n: str
    added_resistance_n: str
    wave_surge_force_n: str
    # the horizontal plane: y and yaw in the water's ENU frame (x above is east), sway to port
    y_m: str
    yaw_rad: str
    sway_speed_m_s: str
    sway_accel_m_s2: str
    yaw_rate_rad_s: str
    yaw_accel_rad_s2: str
    rudder_angle_rad: str
    # over ground: the position through the water plus the current's set
    east_m: str
    north_m: str
    velocity_east_m_s: str
    velocity_north_m_s: str


@dataclass(frozen=True)
class WaveSignals:
    """Outputs of the wave stepper ('wave') at the hull, core/waves.py."""

    elevation_m: str
    encounter_phase_rad: str
    encounter_frequency_rad_s: str
    ramp: str


@dataclass(frozen=True)
class OrbitalSignals:
    """Outputs of the wave stepper at one foil ('wave.orbital.<id>'), core/waves.py."""

    u_m_s: str
    w_m_s: str
    u_accel_m_s2: str
    w_accel_m_s2: str
    elevation_m: str


@dataclass(frozen=True)
class FoilSignals:
    """Outputs of one foil stepper ('foil.<id>'), core/foil.py."""

    force_x_n: str
    force_z_n: str
    moment_y_nm: str
    inertia_z_kg: str
    x_m: str
    y_m: str
    z_m: str
    heave_rate_m_s: str
    pitch_rad: str
    pitch_rate_rad_s: str
    pitch_accel_rad_s2: str
    spring_moment_nm: str
    relative_heave_m: str
    relative_heave_rate_m_s: str
    relative_heave_accel_m_s2: str
    lift_n: str
    drag_n: str
    angle_of_attack_rad: str
    pto_force_n: str
    strut_stiffness_n_m: str
    strut_damping_n_s_m: str
    immersion_m: str
    immersion_chords: str
    wetted_fraction: str
    surface_lift_factor: str


@dataclass(frozen=True)
class PtoSignals:
    """Outputs of one PTO stepper ('pto.<id>'), core/pto.py."""

    damping_n_s_m: str
    generator_damping_n_s_m: str
    load_resistance_ohm: str
    force_n: str
    power_w: str
    current_u_a: str
    current_v_a: str
    current_w_a: str
    voltage_u_v: str
    voltage_v_v: str
    voltage_w_v: str
    emf_u_v: str
    emf_v_v: str
    emf_w_v: str
    energy_j: str
    mechanical_work_j: str
    copper_loss_j: str
    conversion_loss_j: str
    friction_loss_j: str
    magnetic_energy_j: str
    damping_clipped: str


@dataclass(frozen=True)
class ControlSignals:
    """Outputs of the controller ('control'), core/control.py.

    ``mode`` is the mode's index in core.control.MODES (a float, as every signal; read it with
    core.control.mode_name). ``pto_damping_n_s_m`` and ``speed_setpoint_m_s`` are NaN when no
    such command is in force.
    """

    mode: str
    heave_lock: str
    pto_damping_n_s_m: str
    speed_setpoint_m_s: str
    rudder_angle_rad: str           # the commanded angle; the hull reports the one applied


@dataclass(frozen=True)
class HelmSignals:
    """Outputs of the helm ('helm'), core/helm.py: heading autopilot, guidance, station keeping.

    ``leg_index`` is the index of the plan leg (mission leg) in force from the NEXT macro step:
    the steppers that follow a mission switch to a leg when it changes, so a leg that ends on
    arrival ends in every backend at the same step. ``speed_setpoint_m_s`` is NaN when the helm
    asks no speed hold of the controller (station keeping by ``hold`` asks one).
    """

    rudder_angle_rad: str           # the rudder angle the helm asks, + turns to port
    heading_setpoint_rad: str       # ENU yaw the heading loop steers to (NaN: none)
    speed_setpoint_m_s: str         # speed hold asked of the controller (NaN: none)
    cross_track_m: str              # signed distance from the leg's track line, + to port
    distance_to_target_m: str       # to the active waypoint or station point (NaN: none)
    leg_index: str                  # plan leg in force from the next step (0, 1, ...)
    outside_command: str            # 1 while an outside command steers, else 0
    fallbacks: str                  # times the watchdog returned to the plan (a count)
    station_method: str             # station keeping in use: 0 none, 1 circle, 2 hold


HULL = _named(HullSignals, 'hull')
WAVE = _named(WaveSignals, 'wave')
CONTROL = _named(ControlSignals, 'control')
HELM = _named(HelmSignals, 'helm')


@functools.cache
def foil_signals(foil_id: str) -> FoilSignals:
    """Signal names of foil stepper 'foil.<foil_id>'."""
    return _named(FoilSignals, f'foil.{foil_id}')


@functools.cache
def pto_signals(foil_id: str) -> PtoSignals:
    """Signal names of PTO stepper 'pto.<foil_id>'."""
    return _named(PtoSignals, f'pto.{foil_id}')


@functools.cache
def orbital_signals(foil_id: str) -> OrbitalSignals:
    """Signal names of the orbital flow the wave stepper gives foil ``foil_id``."""
    return _named(OrbitalSignals, f'wave.orbital.{foil_id}')
