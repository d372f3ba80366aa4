"""Spring-loaded flapping foil subsystem (thesis eq. 3.27, 3.31-3.51, 3.58-3.60).

One model serves the forward and the aft foil. The foil pivots (pitch theta, relative to the
hull, restrained by a torsion spring k_theta) about a point at fraction a of the half-chord
(a = -1: leading edge) hanging at (x_f, -d_f) from the hull's centre of rotation. In propulsion
mode it is rigid in heave; in recovery mode it heaves relative to the hull (h_e) against a spring
k_z and the PTO damping (eq. 3.59, the PTO in the damping term as eq. 3.69).

Signs (one right-handed frame, x forward, z up, rotations positive about +y): hull pitch eta5 and
foil pitch theta are positive bow/nose DOWN, beta = theta + eta5 is the foil's absolute angle.
The thesis mixes a bow-up foil heave (eq. 3.27) and moment (eq. 3.51) with bow-down strip theory;
here every lever is the cross product r x F in the one frame. Flow: u_f = x'_P - u_w is the foil's
speed through the water, v_f = w_w - z'_f the upward flow relative to it (eq. 3.31-3.32).

Forces: Theodorsen's non-circulatory lift and moment (eq. 3.37-3.38), circulatory lift from the
3/4-chord downwash with |C(k)| and the finite-span factor AR/(AR+2) (eq. 3.42-3.45) acting at the
quarter chord and normal to the chord line (resolved with beta as in eq. 3.48-3.49, so a foil held
near zero pitch turns its lift into heave force, not thrust; thesis 6.4.1), profile drag from the
NACA 0012 table at the quarter-chord angle of attack plus Prandtl's induced drag along the
quarter-chord relative flow (eq. 3.32-3.36), and the foil's own inertia (eq. 3.39-3.41).

The free surface (not in the thesis, which neglects it in 3.3.2 citing Hough & Moran 1969: small
for depth Froude numbers below 1). The wave stepper gives the elevation zeta above the pivot;
the immersion h = zeta - z_qc is the depth of the quarter chord below the local surface, taken
once per step from the step-start state (held, as the orbital flow), and reported with the
wetted fraction below in any case. With ``free_surface`` (off by default: the thesis' model,
whose restrained recovery case in zeta0 = 0.3 m waves lifts the forward foil out of the water)
three effects act on the forces, each 1 exactly (the thesis' model, bit for bit) for a foil
deeper than half a chord at F_h <= 1:

- proximity: the high-Froude limit of a lumped vortex at the quarter chord and its image in the
  surface (phi = 0 there, image of the same sign), C_L/C_L_inf = (1 + 16 (h/c)^2)/(2 + 16 (h/c)^2)
  (1/2 at the surface, 1 deep; the 2-D result Faltinsen 2005, "Hydrodynamics of High-Speed
  Marine Vehicles", ch. 6 gives for Fn_h -> infinity, his eq. 6.144 as other foil simulators cite
  it). No published numbers for the finite-Froude dependence were at hand, so the factor is
  weighted by w = max(0, 1 - g h/U^2) = max(0, 1 - 1/F_h^2), F_h = U/sqrt(g h): 0 for F_h <= 1,
  the thesis' cited "minimal" effect, -> 1 as F_h grows (the linearised surface condition
  g phi_z + U^2 phi_xx = 0 tends to phi = 0 as 1/F_h^2). This blending is this model's choice,
  not a published fit. At FLEUR's tank scale (h 0.25 m, U ~0.5 m/s: F_h ~0.3) w = 0.
- ventilation: a foil within half a chord of the surface whose strut pierces it ventilates at
  angles of attack beyond the section's stall; fully ventilated it keeps Tulin's (1953)
  linearised supercavitating flat-plate lift C_L = (pi/2) alpha, a quarter of the wetted
  2 pi alpha. The lift factor blends from the proximity value to 1/4 with weight
  S((c/2 - h)/(c/4)) S((|alpha| - alpha_stall)/2 deg) (S: the C1 smoothstep; 0 from half a chord
  down, 1 within a quarter chord; alpha_stall = 13 deg, where the NACA 0012 table's drag jumps
  fivefold). No hysteresis; drag keeps the wetted section's table value.
- emergence: the wetted fraction phi = S(h/t + 1/2), t the section thickness (0.12 c, NACA 0012),
  ramps from 0 (h <= -t/2, dry) to 1 (h >= t/2) and multiplies every fluid force: circulatory
  lift, drag and the added mass (in the non-circulatory forces, the foil's inertia and the
  ``inertia_z_kg`` the hull puts in its mass matrix). The buoyancy lost with it leaves the weight
  m g (1 - phi) acting down at the centre of gravity, carried by the strut (or the lock).
"""
from __future__ import annotations

import math
import operator
import struct
from collections.abc import Mapping
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from wavefoil_twin.core import foil_kernel
from wavefoil_twin.core.environment import WATER_DENSITY_KG_M3
from wavefoil_twin.core.foil_kernel import (
    LOCK_SNAP_M,
    LOCK_WAIT_S,
    STALL_ANGLE_RAD,
    THICKNESS_RATIO,
    VENTILATION_RAMP_RAD,
    depth_froude_weight,
    image_vortex_lift_ratio,
    proximity_lift_ratio,
    ventilation_depth_weight,
    wetted_fraction,
)
from wavefoil_twin.core.stepper import load_kernel
from wavefoil_twin.core.theodorsen import TheodorsenTable
from wavefoil_twin.errors import TwinConfigError

# A spring whose pitch mode sits above this holds the foil rigid in pitch (FoilStepper).
RIGID_PITCH_OMEGA_RAD_S = 12.0
# the surface's functions and constants are the kernel's (one copy for Python and compiled
# code), named here with the model they belong to; the heave lock's are too
__all__ = ['LOCK_SNAP_M', 'LOCK_WAIT_S', 'RIGID_PITCH_OMEGA_RAD_S', 'STALL_ANGLE_RAD',
           'THICKNESS_RATIO', 'VENTILATION_RAMP_RAD', 'FoilLoads', 'FoilParams', 'FoilStepper',
           'depth_froude_weight', 'image_vortex_lift_ratio', 'proximity_lift_ratio',
           'surface_lift_factor', 'ventilation_depth_weight', 'wetted_fraction']


def surface_lift_factor(proximity: float, ventilation_depth: float, alpha_rad: float) -> float:
    """Circulatory-lift factor near the surface: the proximity factor blended toward Tulin's
    ventilated 1/4 by the ventilation weight (depth weight x angle-of-attack weight)."""
    return foil_kernel.surface_lift_factor(proximity, ventilation_depth, alpha_rad,
                                           STALL_ANGLE_RAD, VENTILATION_RAMP_RAD)


@dataclass(frozen=True, kw_only=True)
class FoilParams:
    """Foil particulars (thesis Table 4.1 for FLEUR), SI units."""

    x_m: float                               # pivot position from the LCG, forward positive
    depth_m: float = 0.25                    # pivot depth below the waterline d_f
    chord_m: float = 0.23
    span_m: float = 1.0
    mass_kg: float = 5.2                     # neutrally buoyant: weight and buoyancy cancel
    pivot_position: float = -1.0             # a: -1 leading edge, 0 mid-chord, 1 trailing edge
    cg_from_pivot_m: float = 0.097           # 0.42 c aft of the leading edge (solid section)
    pitch_inertia_kg_m2: float = 0.075       # about the pivot, structure only
    spring_constant_nm_per_rad: float = 10.0
    pitch_damping_nm_s_per_rad: float = 0.0
    heave_spring_n_per_m: float = 1000.0     # k_z of the relative-heave restoring spring
    lift_deficiency: str = 'theodorsen'      # 'theodorsen': |C(k)| (thesis), 'steady': C = 1
    lift_direction: str = 'chord'            # 'chord': normal to the chord (eq. 3.48-3.49),
    #                                          'flow': normal to the quarter-chord flow
    finite_span: bool = True
    free_surface: bool = False               # the surface's effects on the forces (module doc)
    rho_kg_m3: float = WATER_DENSITY_KG_M3

    def __post_init__(self) -> None:
        for key in ('depth_m', 'chord_m', 'span_m', 'mass_kg', 'pitch_inertia_kg_m2',
                    'rho_kg_m3'):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
                raise TwinConfigError(f'foil.{key} must be > 0, got {value!r}')
        for key in ('spring_constant_nm_per_rad', 'pitch_damping_nm_s_per_rad',
                    'heave_spring_n_per_m', 'cg_from_pivot_m'):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
                raise TwinConfigError(f'foil.{key} must be >= 0, got {value!r}')
        if not -1.0 <= self.pivot_position <= 1.0:
            raise TwinConfigError(
                f'foil.pivot_position must be in [-1, 1], got {self.pivot_position!r}')
        if self.lift_deficiency not in ('theodorsen', 'steady'):
            raise TwinConfigError("foil.lift_deficiency must be 'theodorsen' or 'steady', got "
                                  f'{self.lift_deficiency!r}')
        if self.lift_direction not in ('chord', 'flow'):
            raise TwinConfigError("foil.lift_direction must be 'chord' or 'flow', got "
                                  f'{self.lift_direction!r}')
        if not isinstance(self.free_surface, bool):
            raise TwinConfigError(f'foil.free_surface must be true or false, got '
                                  f'{self.free_surface!r}')
        if not math.isfinite(self.x_m):
            raise TwinConfigError(f'foil.x_m must be finite, got {self.x_m!r}')

    @property
    def added_mass_kg(self) -> float:
        """Flat-plate heave added mass m_a = pi rho (c/2)^2 s (eq. 3.37)."""
        return math.pi * self.rho_kg_m3 * (0.5 * self.chord_m) ** 2 * self.span_m

    @property
    def aspect_ratio(self) -> float:
        return self.span_m / self.chord_m


_HULL_INPUTS = ('surge_speed_m_s', 'surge_accel_m_s2', 'heave_m', 'heave_rate_m_s',
                'heave_accel_m_s2', 'pitch_rad', 'pitch_rate_rad_s', 'pitch_accel_rad_s2',
                'x_m', 'encounter_frequency_rad_s', 'y_m', 'yaw_rad', 'sway_speed_m_s')
_OUTPUTS = ('force_x_n', 'force_z_n', 'moment_y_nm', 'inertia_z_kg', 'x_m', 'y_m', 'z_m',
            'heave_rate_m_s', 'pitch_rad', 'pitch_rate_rad_s', 'pitch_accel_rad_s2',
            'spring_moment_nm', 'relative_heave_m', 'relative_heave_rate_m_s',
            'relative_heave_accel_m_s2', 'lift_n', 'drag_n', 'angle_of_attack_rad',
            'pto_force_n', 'strut_stiffness_n_m', 'strut_damping_n_s_m', 'immersion_m',
            'immersion_chords', 'wetted_fraction', 'surface_lift_factor')


class _Constants(NamedTuple):
    """Constants of one foil's equations of motion, SI units, computed once from FoilParams."""

    b: float              # half chord [m]
    a: float              # pivot position, fraction of the half chord (-1: leading edge)
    ma: float             # heave added mass m_a [kg] (eq. 3.37)
    m: float              # foil mass [kg]
    xcg: float            # centre of gravity aft of the pivot along the chord [m]
    J: float              # pitch inertia about the pivot, added inertia included [kg m^2]
    lift_k: float         # pi rho c s AR/(AR+2) [kg/m]: L = |C| lift_k u w_3/4 (eq. 3.45)
    qarm: float           # pivot -> quarter chord along the chord, aft positive [m]
    w34_arm: float        # pivot -> three-quarter chord along the chord [m]
    half_rho_cs: float    # rho c s / 2 [kg/m] (eq. 3.35)
    pi_ar: float          # pi AR of Prandtl's induced drag (eq. 3.36)
    xf: float             # pivot x from the hull's centre of rotation [m]
    df: float             # pivot depth below the waterline [m]
    k_theta: float        # torsion spring [N m/rad]
    c_theta: float        # pitch damping [N m s/rad]
    k_z: float            # relative-heave spring [N/m]


class _Surface(NamedTuple):
    """The free surface as one foil sees it over one macro step (module docstring), SI units."""

    phi: float            # wetted fraction
    proximity: float      # circulatory-lift factor of the surface's proximity
    vent_depth: float     # ventilation weight from the depth (times the alpha weight)
    weight: float         # weight no longer balanced by buoyancy, m g (1 - phi) [N]


class _Options(NamedTuple):
    """The rest of one foil's configuration as the kernel reads it: floats, flags as 1.0/0.0
    (so every foil's arguments have the same numba types)."""

    chord: float          # chord c [m]
    pitch_inertia: float  # pitch inertia about the pivot, structure only [kg m^2]
    free_surface: float   # 1.0: the surface acts on the forces (module docstring)
    lift_on_chord: float  # 1.0: lift normal to the chord (eq. 3.48-3.49); 0.0: to the flow
    pitch_rigid: float    # 1.0: held rigid in pitch (FoilStepper)
    substeps: float       # minimum RK4 substeps per macro step (a whole number)


class _Hold(NamedTuple):
    """The inputs held over one macro step (step n-1 outputs), SI units.

    Hull motion is extrapolated inside the step from its state and rates, the orbital flow
    from its value and rate of change.
    """

    U0: float             # hull surge speed [m/s]
    Ud: float             # surge acceleration [m/s^2]
    h0: float             # hull heave [m]
    hd0: float            # heave rate [m/s]
    hdd: float            # heave acceleration [m/s^2]
    q0: float             # hull pitch eta5, bow down [rad]
    qd0: float            # pitch rate [rad/s]
    qdd: float            # pitch acceleration [rad/s^2]
    uw0: float            # orbital u at the foil [m/s]
    ww0: float            # orbital w at the foil [m/s]
    uwd: float            # du/dt seen by the foil [m/s^2]
    wwd: float            # dw/dt seen by the foil [m/s^2]
    cabs: float           # |C(k)| at the encounter frequency (1 for 'steady')
    cz: float             # relative-heave damping c_f + c_pto [N s/m]
    lock: float           # 1: heave locked; < 1: strength of the engaging spring-damper
    xb: float             # hull x position [m], ENU through the water
    yb: float             # hull y position [m]
    cy: float             # cos of the hull's yaw (the heading the foil is carried along)
    sy: float             # sin of the hull's yaw
    vb: float             # hull sway speed [m/s], + port


class FoilLoads(NamedTuple):
    """What one foil does to the hull, and its diagnostics, at one instant (SI units)."""

    force_x_n: float               # force on the hull, forward
    force_z_n: float               # force on the hull, up (free in heave: the strut force)
    moment_y_nm: float             # moment on the hull about the centre of rotation, bow down
    heave_rate_m_s: float          # absolute heave rate of the foil z_P' + h_e'
    spring_moment_nm: float        # spring moment on the foil (rigid: what holding it takes)
    lift_n: float                  # circulatory lift (eq. 3.45)
    drag_n: float                  # profile and induced drag (eq. 3.35-3.36)
    angle_of_attack_rad: float     # quarter-chord angle of attack (eq. 3.34)
    pto_force_n: float             # strut force on the foil along +h_e
    inertia_z_kg: float            # heave inertia the hull takes in its mass matrix (locked)
    x_m: float                     # pivot x in the world frame (ENU, through the water)
    y_m: float                     # pivot y in the world frame
    z_m: float                     # pivot height, hull-fixed point (h_e not included)


class FoilStepper:
    """Pitch (and, when unlocked, relative heave) of one foil; states theta, theta', h_e, h_e'.

    The whole step, the heave lock and the free-surface state included, is the compiled
    kernel ``core.foil_kernel.whole_step``; this class holds its arguments and the signals.

    Parameters
    ----------
    foil_id : str
        'fwd' or 'aft': names the signals.
    params : FoilParams
        Foil particulars.
    substeps : int
        Minimum number of RK4 substeps per macro step (raised for the stiff heave and pitch
        springs, see ``step``).
    initial_yaw_rad : float
        The hull's yaw at t = 0 (ENU), which places the foil at its first output.
    """

    def __init__(self, foil_id: str, params: FoilParams, *, substeps: int = 1,
                 initial_yaw_rad: float = 0.0):
        self.foil_id = foil_id
        self._yaw0 = initial_yaw_rad
        self.p = params
        self.name = f'foil.{foil_id}'
        self.input_signals = tuple(f'hull.{q}' for q in _HULL_INPUTS) + tuple(
            f'wave.orbital.{foil_id}.{q}' for q in ('u_m_s', 'w_m_s', 'u_accel_m_s2',
                                                   'w_accel_m_s2', 'elevation_m')) + (
            f'pto.{foil_id}.damping_n_s_m', 'control.heave_lock')
        self.output_signals = tuple(f'{self.name}.{q}' for q in _OUTPUTS)
        self._keys = self.output_signals
        self._pick_inputs = operator.itemgetter(*self.input_signals)    # one C call
        self._inputs = np.zeros(len(self.input_signals))
        # the inputs go into their array with one struct call (cheaper than numpy's from a tuple)
        self._pack_inputs = struct.Struct(f'{len(self.input_signals)}d').pack_into
        self._input_bytes = memoryview(self._inputs).cast('B')
        self._outputs = np.zeros(len(self.output_signals))
        self._template = dict.fromkeys(self._keys, 0.0)    # the outputs' dict, copied per step
        # theta, theta', h_e, h_e', locked (1.0/0.0), the lock's wait [s] (foil_kernel)
        self._state = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0])
        # C(k) for |C| (eq. 3.43-3.44) as foil_kernel.step reads it; none: the steady |C| = 1
        table = TheodorsenTable()
        self._theodorsen = np.array([table._lk, table._f, table._g], dtype=float) if \
            params.lift_deficiency == 'theodorsen' else np.empty((3, 0))
        b = 0.5 * params.chord_m
        a = params.pivot_position
        ma = params.added_mass_kg
        ar = params.aspect_ratio
        consts = _Constants(
            b=b, a=a, ma=ma, m=params.mass_kg, xcg=params.cg_from_pivot_m,
            J=params.pitch_inertia_kg_m2 + ma * b * b * (0.125 + a * a),
            lift_k=math.pi * params.rho_kg_m3 * params.chord_m * params.span_m
            * (ar / (ar + 2.0) if params.finite_span else 1.0),
            qarm=-b * (a + 0.5), w34_arm=b * (0.5 - a),
            half_rho_cs=0.5 * params.rho_kg_m3 * params.chord_m * params.span_m,
            pi_ar=math.pi * ar, xf=params.x_m, df=params.depth_m,
            k_theta=params.spring_constant_nm_per_rad,
            c_theta=params.pitch_damping_nm_s_per_rad, k_z=params.heave_spring_n_per_m)
        self._consts = consts._make(map(float, consts))       # an int parameter: still floats
        # A spring whose pitch mode sits far above the wave band (sqrt(k/J) > 12 rad/s) barely
        # deflects; resolving that mode across the lagged hull/foil boundary would need steps
        # far below 0.01 s, so such a foil is held rigid in pitch (thesis 5.2.3's "pitch ~ 0").
        rigid = math.sqrt(params.spring_constant_nm_per_rad / self._consts.J) > \
            RIGID_PITCH_OMEGA_RAD_S
        self._options = _Options(
            chord=float(params.chord_m), pitch_inertia=float(params.pitch_inertia_kg_m2),
            free_surface=float(params.free_surface),
            lift_on_chord=float(params.lift_direction == 'chord'), pitch_rigid=float(rigid),
            substeps=1.0)
        self.substeps = substeps
        load_kernel(foil_kernel.whole_step, self._args, len(self.input_signals),
                    len(self.output_signals))

    @property
    def substeps(self) -> int:
        """Minimum number of RK4 substeps per macro step."""
        return int(self._options.substeps)

    @substeps.setter
    def substeps(self, value: int) -> None:
        if not (isinstance(value, int) and value >= 1):
            raise TwinConfigError(f'foil.substeps must be an int >= 1, got {value!r}')
        self._options = self._options._replace(substeps=float(value))
        # plain tuples, not NamedTuples: numba types a NamedTuple by its class
        self._args = (self._state, tuple(self._consts), self._theodorsen,
                      tuple(self._options))

    @property
    def pitch_rigid(self) -> bool:
        """Whether the foil is held rigid in pitch (its spring's mode above 12 rad/s)."""
        return self._options.pitch_rigid == 1.0

    @property
    def y(self) -> list[float]:
        """The state theta [rad], theta' [rad/s], h_e [m], h_e' [m/s]."""
        return self._state[:4].tolist()

    @y.setter
    def y(self, value) -> None:
        self._state[:4] = value

    @property
    def locked(self) -> bool:
        """Whether the heave lock holds h_e at exactly 0."""
        return bool(self._state[4] == 1.0)

    @locked.setter
    def locked(self, value: bool) -> None:
        self._state[4] = 1.0 if value else 0.0

    def compiled_step(self) -> tuple[str, tuple]:
        """``('foil', args)`` for ``foil_kernel.whole_step`` (core/stepper.py): every
        configuration of the foil is compiled."""
        return 'foil', self._args

    def initial_outputs(self) -> dict[str, float]:
        """Outputs at t = 0: the foil at rest at its pivot, its heave inertia on the hull."""
        p = self.p
        out = dict.fromkeys(self._keys, 0.0)
        out[f'{self.name}.x_m'] = p.x_m * math.cos(self._yaw0)
        out[f'{self.name}.y_m'] = p.x_m * math.sin(self._yaw0)
        out[f'{self.name}.z_m'] = -p.depth_m
        # calm water at t = 0 (the sea's ramp starts at 0): the quarter chord at the pivot depth
        _, consts, _, options = self._args
        immersion = float(p.depth_m)
        has_surface, surface, k, phi = foil_kernel.surface_state(consts, options, immersion, 0.0)
        b, a, ma, m, xcg, J = k[:6]
        j12 = m * xcg - ma * b * a
        out[f'{self.name}.inertia_z_kg'] = m + ma - (0.0 if self.pitch_rigid else j12 * j12 / J)
        out.update(zip(self._keys[-4:], foil_kernel.surface_outputs(
            immersion, options[0], phi, surface, has_surface, 0.0, STALL_ANGLE_RAD,
            VENTILATION_RAMP_RAD)))
        return out

    def step(self, t_s: float, dt_s: float, inputs: Mapping[str, float]) -> dict[str, float]:
        """Advance from ``t_s`` to ``t_s + dt_s`` [s] with ``inputs`` (step n-1 outputs) held:
        ``foil_kernel.whole_step`` (the heave lock, the free surface, |C(k)| at the encounter
        frequency, the substep count, the RK4 substeps of eq. 3.47 and 3.59 and the loads of
        eq. 3.48-3.51)."""
        self._pack_inputs(self._input_bytes, 0, *self._pick_inputs(inputs))
        foil_kernel.whole_step(t_s, dt_s, self._inputs, self._outputs, self._args)
        signals = self._template.copy()       # a copy of a dict of the same keys: no resizing
        signals.update(zip(self._keys, self._outputs.tolist()))
        return signals
