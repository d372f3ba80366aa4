"""Hull dynamics subsystem: surge, heave and pitch of the vessel (thesis eq. 3.2-3.3, 3.52-3.57)
and its motion in the horizontal plane: position, yaw, sway and yaw rate.

Heave and pitch follow strip theory with coefficients held at the step's encounter frequency;
surge is driven by the foils' thrust and the Froude-Krylov surge force against the total
resistance. Sway and yaw follow the manoeuvring model (core/maneuvering.py: hull derivatives,
the foil struts and the rudder) with the first-order wave forces of oblique seas
(core/strip_theory.py) and their mean lateral drift (core/wave_drift.py); without a
manoeuvring model the vessel keeps its heading and does not sway (the thesis' one line).
Positions and velocities are through the water, in its ENU frame (core/frames.py); the position
over ground adds the current's set.

Heading. The wave excitation is built for one heading and rebuilt when the yaw has moved more
than ``EXCITATION_YAW_STEP_RAD`` from it: a turning vessel sees the phasors of the heading it
had up to one degree ago (a change of the wave forces below 2 % of their size), and a straight
course builds them once.

Foil forces. The foils' forces and moments arrive from the previous step (Jacobi); over the
step they are extrapolated linearly from their last two values (a first-order hold), because a
zero-order hold lags them by half a step, which at the thesis' dt = 0.01 s shows in the pitch
amplitude in recovery mode and in the speed on a stiff spring. The extrapolation restarts
whenever a foil's heave locks or frees, because force_z then changes meaning.

Struts. A foil free in heave pushes on the hull through its strut, k h_e + c h_e' (heave
spring, PTO and friction): the foil sends k and c, and the hull solves that force with its own
motion inside the step (the foil's side extrapolated from its heave rate and acceleration), so
the stiff link is implicit for the hull (DESIGN "coupling stability"). That is what keeps the
restrained recovery case stable up to the largest allowed step, dt = 0.05 s
(tests/test_engine.py). The heave lock's engaging spring-damper (core/foil.py) is stiffer and
crosses the boundary the same way, so runs with mode changes need dt <= 0.02 s.

Locked foils. A locked foil's inertia (its mass plus its heave added mass) enters the mass
matrix at the foil's lever arm rather than crossing the hull/foil boundary as a lagged force:
the foils pass it as ``foil.<id>.inertia_z_kg``.

The time-step error left is first order: the foils hold the hull's acceleration over their
step, because extrapolating it too makes the exchange unstable at speed.
"""
from __future__ import annotations

import math
import operator
from collections.abc import Mapping
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from wavefoil_twin.core import hold_kernel, hull_kernel, plane_kernel, sea_kernel
from wavefoil_twin.core.environment import GRAVITY_M_S2, WATER_DENSITY_KG_M3
from wavefoil_twin.core.frames import exact_cos_sin
from wavefoil_twin.core.lifting_surface import rudder_angle_after
from wavefoil_twin.core.resistance import ResistanceParams, calm_water_resistance_n
from wavefoil_twin.core.signals import CONTROL, HULL, names_of
from wavefoil_twin.core.strip_theory import Excitation, StripTheory
from wavefoil_twin.core.theodorsen import TheodorsenTable
from wavefoil_twin.core.wave_drift import mean_drift, reflection_squared
from wavefoil_twin.core.waves import SeaState, crossfade_weight
from wavefoil_twin.core.windage import WindageParams
from wavefoil_twin.errors import TwinConfigError

SURGE_MODES = ('free', 'locked', 'towed')
EXCITATION_YAW_STEP_RAD = math.radians(1.0)
_NO_STRUTS = np.empty((0, 9))
_NO_VALUES = np.empty(0)
# mean added resistance in following seas: none (thesis 3.2.4, after Journee 1976) or the
# radiated-energy method (core/added_resistance.py)
FOLLOWING_ADDED_RESISTANCE = ('none', 'gerritsma_beukelman')


@dataclass(frozen=True, kw_only=True)
class FoilLever:
    """Where a foil acts on the hull and what the added-resistance formula needs of it."""

    foil_id: str
    x_m: float                       # pivot position from the LCG, forward positive
    depth_m: float                   # pivot depth below the waterline
    chord_m: float
    span_m: float


@dataclass(frozen=True, kw_only=True)
class HullParams:
    """Rigid-body and resistance particulars of the hull, SI units.

    ``mass_kg`` and ``pitch_inertia_kg_m2`` exclude the foils, whose inertia the foils report
    each step; ``surge_mass_kg`` includes them (the foils are rigid in surge).
    """

    mass_kg: float
    pitch_inertia_kg_m2: float
    surge_mass_kg: float
    resistance: ResistanceParams
    foils: tuple[FoilLever, ...] = ()
    rho_kg_m3: float = WATER_DENSITY_KG_M3
    g_m_s2: float = GRAVITY_M_S2
    surge: str = 'free'
    towed_speed_m_s: float = 0.0
    froude_krylov_exponent: float = 1.6
    initial_speed_m_s: float = 0.0
    added_resistance_foil_terms: bool = True
    following_added_resistance: str = 'none'
    initial_yaw_rad: float = 0.0                    # ENU, core/frames.py
    windage: WindageParams | None = None            # above-water profile (core/windage.py)
    wind_m_s: tuple[float, float] = (0.0, 0.0)      # (east, north) velocity of the wind
    current_m_s: tuple[float, float] = (0.0, 0.0)   # (east, north) velocity of the water

    def __post_init__(self) -> None:
        for key in ('mass_kg', 'pitch_inertia_kg_m2', 'surge_mass_kg', 'rho_kg_m3', 'g_m_s2'):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
                raise TwinConfigError(f'hull.{key} must be > 0, got {value!r}')
        if self.surge not in SURGE_MODES:
            raise TwinConfigError(f'hull.surge must be one of {SURGE_MODES}, got {self.surge!r}')
        if self.following_added_resistance not in FOLLOWING_ADDED_RESISTANCE:
            raise TwinConfigError('hull.following_added_resistance must be one of '
                                  f'{FOLLOWING_ADDED_RESISTANCE}, got '
                                  f'{self.following_added_resistance!r}')
        if self.wind_m_s != (0.0, 0.0) and self.windage is None:
            raise TwinConfigError('wind needs the above-water profile: give hull.windage '
                                  '(frontal_area_m2, lateral_area_m2)')
        if not 0.0 <= self.froude_krylov_exponent <= 4.0:
            raise TwinConfigError('hull.froude_krylov_exponent must be in [0, 4], got '
                                  f'{self.froude_krylov_exponent!r}')


class _Strut(NamedTuple):
    """A free foil's strut over one step, solved with the hull's motion (``HullStepper._strut``).

    The strut force on the hull is ``F0 + k dh_e + c dh_e'`` with the change in relative heave
    dh_e = (foil's own motion, extrapolated) - (hull's motion at the pivot, integrated).
    """

    x_m: float                  # pivot position from the centre of rotation, forward +
    depth_m: float              # pivot depth below the waterline
    stiffness_n_m: float        # k: heave spring (and the lock's engaging spring)
    damping_n_s_m: float        # c: PTO, friction (and the lock's engaging damper)
    force_n: float              # F0: the strut force at the step start, up on the hull
    heave_rate_m_s: float       # v_a: the foil's absolute heave rate at the step start
    heave_accel_m_s2: float     # a_a: the foil's absolute heave acceleration
    pivot_z_m: float            # z_P0: the hull point's height at the step start
    pivot_rate_m_s: float       # z_P0': its vertical rate


@dataclass(slots=True)
class _Held:
    """What one macro step with the horizontal plane in play holds (core/plane_kernel.py)."""

    # the step's constants packed as hull_kernel's ``held`` (coefficients, foil forces and
    # their slope, R_AW, resistance coefficient, heading), and the free foils' struts (the
    # strut force solved with the hull), a _Strut's fields per row
    packed: tuple[float, ...]
    strut_array: np.ndarray
    raw: float                         # R_AW [N]
    # (P3, P5, P1, P2, P6) per component, complex arrays (P3-P1 views of the buffer the next
    # hold overwrites); P2, P6 None: no sway force
    phasors: tuple
    fade: tuple | None = None          # crossfade: (t0, duration, old sea, old phasors)
    # the inverse sway-yaw mass matrix (None: heading held, no sway) and the rudder angle over
    # the step [rad]
    plane: tuple[float, float, float, float] | None = None
    delta: float = 0.0
    drift: tuple[float, float] = (0.0, 0.0)     # mean sway force [N], yaw moment [N m]
    # the waves' lateral orbital velocity at each lifting surface and its rate [m/s, m/s^2],
    # extrapolated over the step; None: no lateral flow (head and following seas)
    wave_flow: tuple[tuple[float, float], ...] | np.ndarray | None = None
    forced: bool = False        # rudder, drift, lateral flow or wind on the horizontal plane


def _pivot_heave(x: float, d: float, h: float, hd: float, qd: float, sq: float,
                 cq: float) -> tuple[float, float]:
    """Height [m] and vertical rate [m/s] of a foil pivot at (x, -d) from the centre of rotation,
    hull heave h and pitch q (bow down) given by sin/cos; as core/foil.py (eq. 3.27)."""
    return h - x * sq - d * cq, hd + (d * sq - x * cq) * qd


def _lever_x(x: float, d: float, sq: float, cq: float) -> float:
    """Horizontal lever [m] of a vertical force at the pivot: moment = -lever_x F (bow down +)."""
    return x * cq - d * sq


class HullStepper:
    """Surge, heave and pitch of the hull and its horizontal-plane motion; states x, U, eta3,
    eta3', eta5, eta5', y, v, psi, r (x, y through the water, ENU; v sway to port, psi yaw).

    ``maneuvering``: a core.maneuvering.Maneuvering for the sway-yaw loads and added masses,
    or None (heading held, no sway).

    The RK4 substeps run in the compiled kernel core/hull_kernel.py while the horizontal plane
    is at rest (``_plane_at_rest``), else in core/plane_kernel.py (the manoeuvring loads,
    the lateral wave forces and flow, the wind, a crossfading sea), which shares the first's
    strut and heave-pitch functions. The per-step hold (``_hold``: strip-theory
    coefficients, phasors, resistance, added resistance, the foils' sums and struts) is the
    compiled kernel core/hold_kernel.py, its tables packed once here (``_hold_tables``).
    """

    name = 'hull'
    output_signals = names_of(HULL)

    def __init__(self, params: HullParams, strip: StripTheory, sea: SeaState, *,
                 substeps: int = 1, following_resistance=None, maneuvering=None,
                 head_resistance=None):
        self.p, self.strip, self.sea = params, strip, sea
        self.maneuvering = maneuvering
        # sea -> R_AW(U) [N] for following seas (core/added_resistance.py), or None
        self._following_resistance = following_resistance
        # the same for head seas, or None: Joosen's eq. 3.55 on the state (_added_resistance)
        self._head_resistance = head_resistance
        self._following_raw = self._following_table(sea)
        self.c = strip.stations.restoring_coefficients(params.rho_kg_m3, params.g_m_s2)
        self.substeps = substeps
        self.foil_ids = tuple(f.foil_id for f in params.foils)
        self.input_signals = tuple(f'foil.{f}.{q}' for f in self.foil_ids for q in
                                   ('force_x_n', 'force_z_n', 'moment_y_nm', 'inertia_z_kg',
                                    'strut_stiffness_n_m', 'strut_damping_n_s_m',
                                    'heave_rate_m_s', 'relative_heave_accel_m_s2'))
        # every foil's eight inputs in the order above, in one C call per step
        self._pick_foils = operator.itemgetter(*self.input_signals) if self.foil_ids else None
        self._rudder = getattr(getattr(maneuvering, 'params', None), 'rudder', None)
        if self._rudder is not None:
            self.input_signals += (CONTROL.rudder_angle_rad,)
        self._plane = self._plane_matrix()
        self._surge_free = params.surge == 'free'
        self._surge = (float(params.surge_mass_kg), float(self._surge_free))   # hull_kernel
        self._accel = (0.0, 0.0)            # heave and pitch accelerations at the step start
        self._hold_tables()
        u0 = params.towed_speed_m_s if params.surge == 'towed' else (
            0.0 if params.surge == 'locked' else params.initial_speed_m_s)
        # floats: the compiled step takes the state as a float64 tuple (a YAML 0 is an int)
        self.y = [0.0, float(u0), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, float(params.initial_yaw_rad), 0.0]
        self.delta = 0.0                    # rudder angle [rad], + turns to port
        self._set = (0.0, 0.0, 0.0)         # current's set: (t0, east, north) at t0 [s, m, m]
        self.current = params.current_m_s
        # the wind (ENU velocity of the air [m/s]) on the above-water profile, or None
        self._windage = params.windage if params.wind_m_s != (0.0, 0.0) else None
        self._wind_m_s = params.wind_m_s
        self._plane_tables()
        self._reflection: tuple = (None, None)     # (sea, R^2 per component and station)
        self._build_excitation(sea)
        # (valid, t, fz, my, fx, locked mask) of the previous step's foil inputs
        self._previous = np.zeros(6)
        self._fade: tuple | None = None     # (old sea, old excitation, t0, duration)
        self._t_hold = 0.0                  # start time of the step being held
        self._load_kernels()

    def _plane_matrix(self) -> tuple[float, float, float, float] | None:
        """Inverse of the sway-yaw mass matrix [[m + a22, a26], [a26, Izz + a66]]."""
        if self.maneuvering is None:
            return None
        man = self.maneuvering
        if not man.yaw_inertia_kg_m2 > 0.0:
            raise TwinConfigError(f'hull yaw inertia must be > 0 kg m^2, got '
                                  f'{man.yaw_inertia_kg_m2!r}')
        a22, a26, a66 = man.added_mass
        m11, m12 = man.mass_kg + a22, a26
        m22 = man.yaw_inertia_kg_m2 + a66
        det = m11 * m22 - m12 * m12
        return (m22 / det, -m12 / det, -m12 / det, m11 / det)

    def _plane_tables(self) -> None:
        """core/plane_kernel.py's vessel constants (``man``, the surfaces and the cross-flow
        drag's tables) for the manoeuvring loads, the sway-yaw mass matrix and the windage."""
        k, man = plane_kernel, self.maneuvering
        consts = np.zeros(k.N_MAN)
        if man is not None:
            consts, self._surf, *self._cross_tables = man.kernel_tables()
            consts[k.PLANE] = 1.0
            consts[k.A2:k.D2 + 1] = self._plane
        else:
            self._surf = np.empty((0, 9))
            self._cross_tables = [np.zeros(2), np.zeros((1, 2)), np.zeros((2, 4))]
        w = self._windage
        if w is not None:
            q = 0.5 * w.rho_air_kg_m3
            consts[k.WIND] = 1.0
            consts[k.WIND_QX] = q * w.drag_coefficient_x * w.frontal_area_m2
            consts[k.WIND_QY] = q * w.drag_coefficient_y * w.lateral_area_m2
            consts[k.WIND_CENTRE] = w.lateral_centre_x_m
        self._man = consts
        self._no_flow = np.zeros((len(self._surf), 2))
        self._surfaces = np.array(man.surfaces if man is not None else (),
                                  dtype=float).reshape(-1, 2)

    def _load_kernels(self) -> None:
        """Load (on the first run compile) the step's kernels with the argument types of this
        hull's steps, at build time rather than in a node's first step callback: the at-rest
        step, and the plane's with a manoeuvring model or wind. Nothing of the state moves
        (a scratch force-slope state; the hold's buffers are rewritten every step)."""
        args = self._hold_args({name: 0.0 for name in self.input_signals})
        previous = np.zeros_like(self._previous)
        sea = self.sea
        hull_kernel.rest_step(*args[:10], previous, *args[11:], sea.kernel_sea,
                              sea.kernel_components, 1.0, 0, 0.0)
        if self._plane is None and self._windage is None:
            return
        plane_kernel.advance((1.0,) * hull_kernel.N_HELD, (sea.kernel_sea,
                             sea.kernel_components, self._phasor_out) * 2, self._strut_buf[:0],
                             self._man, self._surf, *self._cross_tables,
                             np.zeros(plane_kernel.N_STEP), self._no_flow, (0.0,) * 10, 0.0,
                             1.0, 0, 0.0)

    def _plane_step(self, held: _Held) -> tuple[np.ndarray, np.ndarray]:
        """core/plane_kernel.py's ``step`` and ``flow`` of the step ``held``."""
        k = plane_kernel
        step = np.zeros(k.N_STEP)
        step[k.DELTA], (step[k.DRIFT_Y], step[k.DRIFT_N]) = held.delta, held.drift
        step[k.FORCED], step[k.HAS_FLOW] = held.forced, held.wave_flow is not None
        (step[k.WIND_E], step[k.WIND_N]), (step[k.CURRENT_E], step[k.CURRENT_N]) = \
            self._wind_m_s, self.current
        flow = self._no_flow if held.wave_flow is None else np.asarray(held.wave_flow, float)
        return step, flow

    def _build_excitation(self, sea: SeaState, yaw_rad: float | None = None) -> None:
        """The excitation of ``sea`` on heading ``yaw_rad`` (default: the present yaw)."""
        yaw = self.y[8] if yaw_rad is None else yaw_rad
        self.excitation = Excitation(self.strip, sea, yaw_rad=yaw,
                                     froude_krylov_exponent=self.p.froude_krylov_exponent)
        self._peak = int(np.argmax(sea.amplitudes_m))
        # the peak frequency on the sea's mean direction names the encounter frequency, and
        # cos(mu) of that direction's travel to the heading whether the waves come from ahead
        # (thesis 3.2.4's head seas: cos(mu) < 0)
        cb, _ = exact_cos_sin(sea.mean_axis_rad - yaw)
        self._peak_rate = (float(sea.wavenumbers_rad_m[self._peak]) * float(cb),
                           sea.sign * float(sea.omegas_rad_s[self._peak]))
        self._cos_mu = sea.sign * float(cb)
        self._hold_consts = self._kernel_consts(self.excitation)
        self._kernel_tables = (self._hold_consts, self.strip.kernel_rows, self._theodorsen,
                               self._levers, self._wave)
        # P3, P5, P1 (the hold kernel's, ``_phasor_rows``) and P2, P6, which do not depend on
        # the speed: once per excitation
        self._phasor_out = np.empty((5, sea.amplitudes_m.size), complex)
        self._phasor_rows = self._phasor_out[:3]
        self._lateral_phasors = self.excitation.lateral_phasors()
        self._phasor_out[3:] = self._lateral_phasors
        # mean lateral drift (core/wave_drift.py): the direction of travel of each component
        # relative to the heading, mu = a - yaw (+ pi for s = -1)
        travel = sea.axes_rad - yaw + (0.0 if sea.sign > 0 else math.pi)
        if self._reflection[0] is not sea:
            self._reflection = (sea, reflection_squared(self.strip.stations,
                                                        sea.wavenumbers_rad_m))
        self._drift = mean_drift(self.strip.stations, sea.wavenumbers_rad_m, sea.amplitudes_m,
                                 travel, rho_kg_m3=self.p.rho_kg_m3, g_m_s2=self.p.g_m_s2,
                                 reflection_sq=self._reflection[1])

    def set_sea_state(self, sea: SeaState, t_s: float, transition_s: float = 0.0) -> None:
        """Change the sea without restarting: rebuild the excitation and crossfade the forces.

        The wave forces fade from the old sea to the new one (half cosine, as
        ``WaveStepper.set_sea_state``).

        Parameters
        ----------
        sea : SeaState
            The new sea; every component inside the strip-theory coefficient table.
        t_s : float
            Start of the change [s].
        transition_s : float
            Crossfade duration [s], >= 0 (0 switches at once).

        Raises
        ------
        TwinConfigError
            A component outside the table, or a bad ``transition_s``; nothing is changed.
        """
        for om in sea.omegas_rad_s:
            self.strip.check_frequency(float(om), 'mission sea state')
        if not transition_s >= 0.0:
            raise TwinConfigError(f'sea transition_s must be >= 0, got {transition_s!r}')
        old = (self.sea, self.excitation)
        self._build_excitation(sea)
        self._fade = (*old, float(t_s), float(transition_s)) if transition_s > 0.0 else None
        self.sea = sea
        self._following_raw = self._following_table(sea)

    def set_current(self, current_m_s: tuple[float, float], t_s: float) -> None:
        """Change the current to (east, north) [m/s] from ``t_s`` [s] on; the set so far is
        kept, so the position over ground stays continuous."""
        self._set = (t_s, *self._ground_offset(t_s))
        self.current = (float(current_m_s[0]), float(current_m_s[1]))

    def _ground_offset(self, t_s: float) -> tuple[float, float]:
        """The current's set [m] (east, north) from t = 0 to ``t_s``."""
        t0, e0, n0 = self._set
        return e0 + self.current[0] * (t_s - t0), n0 + self.current[1] * (t_s - t0)

    def calm_water_resistance_n(self, speed_m_s: float) -> float:
        """Calm-water resistance at speed U [m/s]: R_SW + R_W + R_APP [N], signed to oppose
        the motion (``core.resistance.calm_water_resistance_n``)."""
        return calm_water_resistance_n(speed_m_s, self.p.resistance)

    # -- helpers ----------------------------------------------------------------------------
    def _following_table(self, sea: SeaState):
        table = self._following_resistance if sea.sign > 0 else self._head_resistance
        return None if table is None else table(sea)

    def _omega_e(self, speed_m_s: float) -> float:
        kx, som = self._peak_rate
        return abs(kx * speed_m_s - som)

    def _hold_tables(self) -> None:
        """The hold kernel's tables (core/hold_kernel.py): the foils' levers, Theodorsen's
        C(k), the wave resistance table, and a scratch row per foil for the struts."""
        p = self.p
        self._levers = np.array([[f.x_m, f.depth_m, f.chord_m, f.span_m] for f in p.foils],
                                dtype=float).reshape(-1, 4)
        theodorsen = TheodorsenTable()
        self._theodorsen = np.array([theodorsen._lk, theodorsen._f, theodorsen._g])
        table = p.resistance.wave_table
        self._wave = np.zeros((max(len(table.tau) if table else 0, 1), 6))
        self._wave_consts = (0, 1.0, math.inf)
        if table is not None and table.tau:
            self._wave[:, 0], self._wave[:, 1] = table.tau, table.coefficients_kg_m
            self._wave[:len(table._cubics), 2:] = table._cubics
            self._wave_consts = (len(table.tau), table.gl, table.u_min)
        self._strut_buf = np.empty((len(p.foils), 9))

    def _kernel_consts(self, excitation: Excitation) -> np.ndarray:
        """hold_kernel's ``consts`` for ``excitation`` (its grid and sea sign) and this hull."""
        p, r, k = self.p, self.p.resistance, hold_kernel
        consts = excitation.kernel_consts.copy()
        tc = r.strut_thickness_m / r.strut_chord_m
        c33, c35, c55 = self.c
        for i, v in ((k.MASS, p.mass_kg), (k.INERTIA, p.pitch_inertia_kg_m2),
                     (k.RHO, p.rho_kg_m3), (k.G, p.g_m_s2), (k.PEAK_KX, self._peak_rate[0]),
                     (k.PEAK_SOM, self._peak_rate[1]),
                     (k.FOIL_TERMS, float(p.added_resistance_foil_terms)),
                     (k.R_HALF_RHO_S, 0.5 * r.rho_kg_m3 * r.wetted_surface_m2),
                     (k.R_FORM, 1.0 + r.form_factor), (k.R_LENGTH, r.length_m),
                     (k.R_NU, r.kinematic_viscosity_m2_s), (k.R_CHORD, r.strut_chord_m),
                     (k.R_APP_SHAPE, 1.0 + 2.0 * tc + 60.0 * tc ** 4),
                     (k.R_HALF_RHO, 0.5 * r.rho_kg_m3),
                     (k.R_AREA, r.strut_count * r.strut_chord_m * r.strut_submerged_span_m),
                     (k.C33, c33), (k.C35, c35), (k.C55, c55)):
            consts[i] = v
        consts[k.W_N], consts[k.W_GL], consts[k.W_UMIN] = self._wave_consts
        return consts

    def _hold_args(self, inputs) -> tuple:
        """``hull_kernel.packed_hold``'s arguments at the step start (core/hold_kernel.py's
        tables and this excitation's, the state, the foils' inputs, the added resistance's
        mode: Joosen's factor, or the sea's tabulated value in following seas)."""
        exc = self.excitation
        table, joosen = self._added_resistance_mode()
        raw_table = float(self._table_added_resistance(self.y[1])) if table else 0.0
        return (self._kernel_tables, (exc.kernel_diff, exc.kernel_comp, exc.kernel_edge),
                tuple(self.y), self._accel, self._foil_values(inputs), joosen, table,
                raw_table, self._phasor_rows, self._strut_buf, self._previous, self._t_hold,
                self._surge)

    def _hold_packed(self, inputs) -> tuple[tuple[float, ...], int]:
        """The step's constants as core/hull_kernel.py takes them (its ``held``: core/
        hold_kernel.hold's coefficients, the foil force sums and their slope, the added and
        the calm-water resistance, the heading), and the number of free struts, whose rows
        the hold kernel wrote into ``_strut_buf``; the phasors it wrote into ``_phasor_rows``."""
        held, n, clamped = hull_kernel.packed_hold(*self._hold_args(inputs))
        self.strip.clamped_count += clamped
        return held, n

    def _hold(self, inputs) -> _Held:
        """What the step holds for the kernels (``_Held``): ``_hold_packed`` and the
        horizontal plane's and the crossfade's terms."""
        U = self.y[1]
        exc = self.excitation
        packed, n = self._hold_packed(inputs)
        p2 = p6 = None
        if exc.lateral:
            p2, p6 = self._lateral_phasors
        out = self._phasor_rows
        held = _Held(packed, self._strut_buf[:n], packed[hull_kernel.RAW],
                     (out[0], out[1], out[2], p2, p6), plane=self._plane, delta=self.delta)
        if self._plane is not None:
            if self._drift[0] != 0.0 or self._drift[1] != 0.0:
                held.drift = self._held_drift()
            # waves along (or against) the heading the excitation was built on: no lateral flow
            if self.excitation.lateral or self._fade is not None or \
                    self.y[8] != self.excitation.yaw_rad:
                held.wave_flow = self._surface_flow()
            # what forces the horizontal plane besides its own motion and the first-order
            # sway force (checked in every RK4 stage)
            held.forced = (held.delta != 0.0 or held.drift[0] != 0.0
                           or held.wave_flow is not None or self._windage is not None)
        if self._fade is not None:
            old_sea, old_excitation, t0, duration = self._fade
            if self._t_hold >= t0 + duration:
                self._fade = None
            else:
                held.fade = (t0, duration, old_sea, self._phasors(old_excitation, U))
        return held

    def _added_resistance_mode(self) -> tuple[bool, float]:
        """(whether the sea's tabulated added resistance applies, the factor of Joosen's):
        the table in following seas when there is one, else eq. 3.55 in head seas."""
        table = self._following_raw is not None and self._cos_mu * self.sea.sign > 0.0
        # eq. 3.55 is Gerritsma-Beukelman's radiated energy times k / omega_e for head seas; in
        # oblique seas the wave number along the course is k cos(mu) (Salvesen 1978), so the
        # resistance takes -cos(mu): 1 in head seas, 0 abeam
        return table, (-self._cos_mu if not table and self._cos_mu < 0.0 else 0.0)

    def _table_added_resistance(self, U: float) -> float:
        """The sea's tabulated mean force [N] at the mean speed (on the heading it was built
        for), along the course: |cos(mu)| of the sea's travel to the heading."""
        return (self._following_raw.at(U, self._t_hold) * self.sea.ramp(self._t_hold) ** 2
                * abs(self._cos_mu))

    def _foil_values(self, inputs) -> np.ndarray:
        """Every foil's eight inputs (``input_signals`` order) as the hold kernel takes them."""
        return np.array(self._pick_foils(inputs), dtype=float) if self._pick_foils else \
            _NO_VALUES

    def _surface_flow(self) -> tuple[tuple[float, float], ...] | np.ndarray | None:
        """The lateral orbital velocity (+ port) and its rate at the struts and the rudder,
        at the step start: the keels and the rudder see the flow at their own positions
        (outside a crossfade: core/plane_kernel.py and core/sea_kernel.py, into an (n, 2)
        array)."""
        if self.sea.along(self.y[8]) and self._fade is None:
            return None
        x, U, _, _, _, _, y, v, psi, _ = self.y
        if self._fade is None:
            sea, flow = self.sea, np.empty((len(self._surfaces), 2))
            if sea.is_regular:
                plane_kernel.regular_surface_flow(sea.kernel_regular, self._surfaces, x, y,
                                                  psi, U, v, self._t_hold, flow)
            else:
                sea_kernel.surface_flow(sea.kernel_irregular, sea.kernel_components,
                                        sea.kernel_spectrum, sea.ramp(self._t_hold),
                                        self._surfaces, x, y, psi, U, v, self._t_hold, flow)
            return flow
        c, s = math.cos(psi), math.sin(psi)
        vx, vy, across = U * c - v * s, U * s + v * c, psi + 0.5 * math.pi
        t = self._t_hold
        old, _, t0, duration = self._fade
        w = crossfade_weight(t, t0, duration)
        seas = ((self.sea, w), (old, 1.0 - w))
        flow = []
        for xs, depth in self.maneuvering.surfaces:
            px, py = x + xs * c, y + xs * s
            v0 = dv = 0.0
            for sea, w in seas:
                u_lat, _, du_lat, _, _ = sea.kinematics(px, -depth, t, vx, py, vy, across)
                v0, dv = v0 + w * u_lat, dv + w * du_lat
            flow.append((v0, dv))
        return tuple(flow)

    def _held_drift(self) -> tuple[float, float]:
        """The mean drift force and moment at the step start: steady-state means, they grow
        with the square of the starting ramp (as the added resistance)."""
        fy, nz = self._drift
        r2 = self.sea.ramp(self._t_hold) ** 2
        return fy * r2, nz * r2

    @staticmethod
    def _phasors(excitation: Excitation, U) -> tuple:
        """(P3, P5, P1, P2, P6) of ``excitation`` at speed U; P2, P6 None in head or following
        seas (no sway force)."""
        p2 = p6 = None
        if excitation.lateral:
            p2, p6 = excitation.lateral_phasors()
        return (*excitation.phasors(U), p2, p6)

    def _turn_excitation(self) -> None:
        """Rebuild the excitation once the yaw has left its heading by a step (module doc)."""
        yaw = self.y[8]
        if abs(yaw - self.excitation.yaw_rad) <= EXCITATION_YAW_STEP_RAD:
            return
        self._build_excitation(self.sea, yaw)
        if self._fade is not None:
            old_sea, _, t0, duration = self._fade
            old = Excitation(self.strip, old_sea, yaw_rad=yaw,
                             froude_krylov_exponent=self.p.froude_krylov_exponent)
            self._fade = (old_sea, old, t0, duration)

    @staticmethod
    def _kernel_sea(sea: SeaState, phasors) -> tuple:
        """One sea as core/plane_kernel.py takes it: (sea, components, phasors as rows), from
        the phasors (P3, P5, P1, P2, P6); P2, P6 None: no sway force (three rows)."""
        rows = phasors[:3] if phasors[3] is None else phasors
        return (sea.kernel_sea, sea.kernel_components, np.array(rows, dtype=complex))

    @staticmethod
    def _sea_forces(sea: SeaState, phasors, x: float, y: float,
                    t: float) -> tuple[float, float, float, float, float]:
        """Heave force, pitch moment, surge force, sway force and yaw moment [N, N m, N, N,
        N m] of one sea's phasors with the LCG at (x, y) (core/plane_kernel.py)."""
        packed = HullStepper._kernel_sea(sea, phasors)
        return plane_kernel.sea_forces(*packed, x, y, t, np.empty((5, packed[1].shape[1])),
                                       np.empty(5))

    # -- stepper ----------------------------------------------------------------------------
    def _outputs(self, t_s: float, accel, forces) -> dict[str, float]:
        x, U, h, hd, q, qd, y, v, psi, r = self.y
        res, raw, f1 = forces
        cp, sp = math.cos(psi), math.sin(psi)
        set_e, set_n = self._ground_offset(t_s)
        ce, cn = self.current
        return {
            HULL.x_m: x, HULL.surge_speed_m_s: U, HULL.surge_accel_m_s2: accel[0],
            HULL.heave_m: h, HULL.heave_rate_m_s: hd, HULL.heave_accel_m_s2: accel[1],
            HULL.pitch_rad: q, HULL.pitch_rate_rad_s: qd, HULL.pitch_accel_rad_s2: accel[2],
            HULL.encounter_frequency_rad_s: self._omega_e(U),
            HULL.resistance_n: res, HULL.added_resistance_n: raw, HULL.wave_surge_force_n: f1,
            HULL.y_m: y, HULL.yaw_rad: psi, HULL.sway_speed_m_s: v,
            HULL.sway_accel_m_s2: accel[3], HULL.yaw_rate_rad_s: r,
            HULL.yaw_accel_rad_s2: accel[4], HULL.rudder_angle_rad: self.delta,
            HULL.east_m: x + set_e, HULL.north_m: y + set_n,
            HULL.velocity_east_m_s: U * cp - v * sp + ce,
            HULL.velocity_north_m_s: U * sp + v * cp + cn,
        }

    def initial_outputs(self) -> dict[str, float]:
        return self._outputs(0.0, (0.0,) * 5, (0.0, 0.0, 0.0))

    def _steer(self, dt_s: float, inputs: Mapping[str, float]) -> None:
        """Move the rudder toward its command at its rate limit (held over the step)."""
        command = inputs[CONTROL.rudder_angle_rad]
        if command == command:          # NaN: no command, the rudder stays where it is
            self.delta = rudder_angle_after(self.delta, command, dt_s, self._rudder)

    def step(self, t_s: float, dt_s: float, inputs: Mapping[str, float]) -> dict[str, float]:
        """Advance from ``t_s`` to ``t_s + dt_s`` [s] with the foils' step n-1 outputs held."""
        self._t_hold = t_s
        if self._rudder is not None:
            self._steer(dt_s, inputs)
        if self._plane is not None and self.y[8] != self.excitation.yaw_rad:
            self._turn_excitation()
        h = dt_s / self.substeps
        y = self.y
        t1 = t_s + dt_s
        sea = self.sea
        if self._rests():
            # one kernel call, without ``_Held``
            y, d, f1, raw, res, clamped = hull_kernel.rest_step(
                *self._hold_args(inputs), sea.kernel_sea, sea.kernel_components, h,
                self.substeps, t1)
            self.strip.clamped_count += clamped
            self.y = list(y)
            self._accel = (d[3], d[5])
            return self._outputs(t1, (d[1], d[3], d[5], d[7], d[9]), (res, raw, f1))
        held = self._hold(inputs)
        if self._plane_at_rest(held):
            y, d, f1 = hull_kernel.advance(
                held.packed, sea.kernel_sea, sea.kernel_components, self._phasor_rows,
                held.strut_array, tuple(y), t_s, h, self.substeps, t1)
            y = list(y)
        else:
            y, d, f1 = self._advance_plane(held, t_s, h, t1)
        self.y = y
        self._accel = (d[3], d[5])
        U = y[1]
        res = hold_kernel.calm_water_resistance(self._hold_consts, self._wave, U) + held.raw
        return self._outputs(t1, (d[1], d[3], d[5], d[7], d[9]), (res, held.raw, f1))

    def _advance_plane(self, held: _Held, t_s: float, h: float, t1: float) -> tuple:
        """The step in core/plane_kernel.py: (y, dy/dt at t1, surge force at t1)."""
        # the hold kernel's P3, P5, P1 and the lateral P2, P6 in one buffer
        phasors = self._phasor_out if held.phasors[3] is not None else self._phasor_rows
        seas = (self.sea.kernel_sea, self.sea.kernel_components, phasors)
        step, flow = self._plane_step(held)
        if held.fade is not None:
            t0, duration, old_sea, old_phasors = held.fade
            seas += self._kernel_sea(old_sea, old_phasors)
            step[plane_kernel.FADE:] = (1.0, t0, duration)
        else:
            seas += seas
        y, d, f1 = plane_kernel.advance(
            held.packed, seas, held.strut_array, self._man, self._surf, *self._cross_tables,
            step, flow, tuple(self.y), t_s, h, self.substeps, t1)
        return list(y), d, f1

    def _rests(self) -> bool:
        """``_plane_at_rest`` decided before the hold: no crossfade or wind, and no
        manoeuvring model or one with nothing forcing it (rudder, mean drift, lateral wave
        force or flow) and no sway or yaw rate."""
        if self._fade is not None or self._windage is not None:
            return False
        if self._plane is None:
            return True
        y, exc = self.y, self.excitation
        if self.delta != 0.0 or y[7] != 0.0 or y[9] != 0.0 or exc.lateral:
            return False
        if self._drift[0] != 0.0 and self._held_drift()[0] != 0.0:
            return False
        # waves along (or against) the heading: no lateral flow at the surfaces
        return y[8] == exc.yaw_rad or self.sea.along(y[8])

    def _plane_at_rest(self, held: _Held) -> bool:
        """Whether the horizontal plane stays at rest over the step and the sea holds, so that
        the compiled kernel (core/hull_kernel.py) integrates the step: no manoeuvring model or
        nothing forcing it (rudder, drift, lateral wave force or flow), no sway or yaw rate, no
        wind, no crossfade."""
        if held.fade is not None or self._windage is not None:
            return False
        return held.plane is None or (not held.forced and held.phasors[3] is None
                                      and self.y[7] == 0.0 and self.y[9] == 0.0)
