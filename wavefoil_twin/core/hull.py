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

from wavefoil_twin.core import hold_kernel, hull_kernel, plane_kernel
from wavefoil_twin.core.environment import GRAVITY_M_S2, WATER_DENSITY_KG_M3
from wavefoil_twin.core.frames import exact_cos_sin
from wavefoil_twin.core.resistance import ResistanceParams, calm_water_resistance_n
from wavefoil_twin.core.signals import CONTROL, HULL, names_of
from wavefoil_twin.core.stepper import load_kernel
from wavefoil_twin.core.strip_theory import Excitation, StripTheory
from wavefoil_twin.core.theodorsen import TheodorsenTable
from wavefoil_twin.core.wave_drift import mean_drift, reflection_squared
from wavefoil_twin.core.waves import SeaState, crossfade_weight
from wavefoil_twin.core.windage import WindageParams
from wavefoil_twin.errors import TwinConfigError

SURGE_MODES = ('free', 'locked', 'towed')
EXCITATION_YAW_STEP_RAD = hull_kernel.EXCITATION_YAW_STEP_RAD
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

    The whole step is the compiled kernel ``core.hull_kernel.whole_step`` (``compiled_step``):
    the rudder, the per-step hold (core/hold_kernel.py: strip-theory coefficients, phasors,
    resistance, added resistance, the foils' sums and struts), the horizontal plane's terms
    and the RK4 substeps, in core/hull_kernel.py while the horizontal plane is at rest, else
    in core/plane_kernel.py (the manoeuvring loads, the lateral wave forces and flow, the
    wind). Python keeps what the kernel cannot do: rebuilding the excitation after a turn
    (``_turn_excitation``, when ``hull_kernel.whole_step_ready`` says so) and the steps of a
    crossfading sea (``_fade_step``), which call the same kernels around their own wave terms.

    The state lives in the arrays of the kernel's ``args`` (``y``, the rudder angle ``delta``,
    the current), so setting them here sets the compiled step's state.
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
        # the same for head seas, or None: Joosen's eq. 3.55 on the state (hold_kernel)
        self._head_resistance = head_resistance
        self._following_raw = self._following_table(sea)
        self.c = strip.stations.restoring_coefficients(params.rho_kg_m3, params.g_m_s2)
        self._substeps = substeps
        self.foil_ids = tuple(f.foil_id for f in params.foils)
        self.input_signals = tuple(f'foil.{f}.{q}' for f in self.foil_ids for q in
                                   ('force_x_n', 'force_z_n', 'moment_y_nm', 'inertia_z_kg',
                                    'strut_stiffness_n_m', 'strut_damping_n_s_m',
                                    'heave_rate_m_s', 'relative_heave_accel_m_s2'))
        self._rudder = getattr(getattr(maneuvering, 'params', None), 'rudder', None)
        if self._rudder is not None:
            self.input_signals += (CONTROL.rudder_angle_rad,)
        # every input in the order above, in one C call per step (one name: itemgetter's
        # scalar, which fills the array as well)
        names = self.input_signals
        self._pick = operator.itemgetter(*names) if names else (lambda inputs: ())
        self._inputs = np.zeros(len(names))
        self._out = np.empty(len(self.output_signals))
        self._plane = self._plane_matrix()
        self._surge_free = params.surge == 'free'
        self._surge = (float(params.surge_mass_kg), float(self._surge_free))   # hull_kernel
        self._hold_tables()
        u0 = params.towed_speed_m_s if params.surge == 'towed' else (
            0.0 if params.surge == 'locked' else params.initial_speed_m_s)
        # the state, whole_step's arrays (hull_kernel.Y ... GROUND): written in place
        self._y = np.array([0.0, u0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, params.initial_yaw_rad, 0.0],
                           dtype=float)
        self._accel = np.zeros(2)           # heave and pitch accelerations at the step start
        # (valid, t, fz, my, fx, locked mask) of the previous step's foil inputs
        self._previous = np.zeros(6)
        self._status = np.zeros(hull_kernel.N_STATUS)      # rudder angle, clamped count
        self._ground = np.zeros(hull_kernel.N_GROUND)      # the current's set and velocity
        self._ground[hull_kernel.CURRENT_E:] = params.current_m_s
        # the wind (ENU velocity of the air [m/s]) on the above-water profile, or None
        self._windage = params.windage if params.wind_m_s != (0.0, 0.0) else None
        self._wind_m_s = params.wind_m_s
        self._plane_tables()
        self._reflection: tuple = (None, None)     # (sea, R^2 per component and station)
        self._fade: tuple | None = None     # (old sea, old excitation, t0, duration)
        self._build_excitation(sea)
        self._pack_args()
        self._load_kernels()

    @property
    def delta(self) -> float:
        """The rudder angle [rad], + turns to port."""
        return float(self._status[hull_kernel.DELTA])

    @delta.setter
    def delta(self, value: float) -> None:
        self._status[hull_kernel.DELTA] = value

    @property
    def current(self) -> tuple[float, float]:
        """The current's (east, north) velocity [m/s]."""
        return (float(self._ground[hull_kernel.CURRENT_E]),
                float(self._ground[hull_kernel.CURRENT_N]))

    @property
    def clamped_count(self) -> int:
        """How many of this hull's steps had their encounter frequency clamped to the strip
        theory's table (the compiled hold's count; ``strip.clamped_count`` counts the strip
        theory's own Python look-ups)."""
        return int(self._status[hull_kernel.CLAMPED])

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

    def _step_constants(self) -> np.ndarray:
        """whole_step's ``k`` (hull_kernel.K_SUBSTEPS ...) for this sea and excitation."""
        hk, exc = hull_kernel, self.excitation
        k = np.zeros(hk.N_K)
        k[hk.K_SUBSTEPS] = self.substeps
        if self._rudder is not None:
            k[hk.K_RUDDER], k[hk.K_RUDDER_INDEX] = 1.0, self.input_signals.index(
                CONTROL.rudder_angle_rad)
            k[hk.K_MAX_ANGLE] = self._rudder.max_angle_rad
            k[hk.K_MAX_RATE] = self._rudder.max_rate_rad_s
        table, k[hk.K_JOOSEN] = self._added_resistance_mode()
        if table:
            k[hk.K_USE_TABLE], k[hk.K_TABLE_TAU] = 1.0, self._following_raw.tau_s
            k[hk.K_TABLE_COS] = abs(self._cos_mu)
        k[hk.K_PEAK_KX], k[hk.K_PEAK_SOM] = self._peak_rate
        k[hk.K_PLANE], k[hk.K_LATERAL] = self._plane is not None, exc.lateral
        k[hk.K_YAW] = exc.yaw_rad
        k[hk.K_DRIFT_Y], k[hk.K_DRIFT_N] = self._drift
        k[hk.K_WIND] = self._windage is not None
        k[hk.K_WIND_E], k[hk.K_WIND_N] = self._wind_m_s
        return k

    def _pack_args(self) -> None:
        """whole_step's ``args`` (core/hull_kernel.py, Y ... SPECTRUM): the state arrays
        themselves, then this sea's and excitation's constants and the scratch buffers."""
        sea, exc, raw = self.sea, self.excitation, self._following_raw
        table = self._added_resistance_mode()[0]
        # the sea's tabulated added resistance (a MeanSpeedAddedResistance of a
        # SpectralAddedResistance): its low-pass state and its (speeds, values) rows
        mean, rows = (raw.state, raw.table.kernel_table) if table else (np.zeros(3),
                                                                       np.zeros((2, 1)))
        self._args = (
            self.y, self._accel, self._previous, self._status, mean, self._ground,
            self._step_constants(), self._kernel_tables,
            (exc.kernel_diff, exc.kernel_comp, exc.kernel_edge), sea.kernel_sea,
            sea.kernel_components, self._phasor_out, self._phasor_rows, self._strut_buf,
            self._surge, rows, self._man, self._surf, tuple(self._cross_tables),
            self._surfaces, np.empty_like(self._no_flow), self._no_flow,
            np.zeros(plane_kernel.N_STEP), sea.kernel_regular, sea.kernel_irregular,
            sea.kernel_spectrum)

    @property
    def y(self) -> np.ndarray:
        """The state (x, U, eta3, eta3', eta5, eta5', y, v, psi, r) [m, m/s, m, m/s, rad,
        rad/s, m, m/s, rad, rad/s], the compiled step's own array: setting it writes in place."""
        return self._y

    @y.setter
    def y(self, value) -> None:
        self._y[:] = value

    @property
    def substeps(self) -> int:
        """RK4 substeps per macro step, fixed when the hull is built (the compiled step's
        constants hold it)."""
        return self._substeps

    def compiled_step(self) -> tuple[str, tuple] | None:
        """``('hull', args)`` for ``hull_kernel.whole_step`` (core/stepper.py), or None while
        the sea crossfades (``set_sea_state`` with a transition; Python's ``_fade_step``, the
        step that ends it included). Before each step ``hull_kernel.whole_step_ready(args)``
        must hold, else ``step`` rebuilds the excitation and the args change."""
        return None if self._fade is not None else ('hull', self._args)

    def _load_kernels(self) -> None:
        """Load the whole step's kernel and its readiness test at build time
        (``stepper.load_kernel``)."""
        hull_kernel.whole_step_ready(self._args)
        load_kernel(hull_kernel.whole_step, self._args, len(self.input_signals),
                    len(self.output_signals))

    def _build_excitation(self, sea: SeaState, yaw_rad: float | None = None) -> None:
        """The excitation of ``sea`` on heading ``yaw_rad`` (default: the present yaw); the
        caller packs the args."""
        yaw = float(self.y[8]) if yaw_rad is None else yaw_rad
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
        self._phasor_out[3:] = self.excitation.lateral_phasors()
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
        ``WaveStepper.set_sea_state``); ``compiled_step`` is None until the fade is over.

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
        self._pack_args()

    def set_current(self, current_m_s: tuple[float, float], t_s: float) -> None:
        """Change the current to (east, north) [m/s] from ``t_s`` [s] on; the set so far is
        kept, so the position over ground stays continuous."""
        g, hk = self._ground, hull_kernel
        t0, (ce, cn) = float(g[hk.SET_T0]), self.current
        g[hk.SET_E] = g[hk.SET_E] + ce * (t_s - t0)
        g[hk.SET_N] = g[hk.SET_N] + cn * (t_s - t0)
        g[hk.SET_T0] = t_s
        g[hk.CURRENT_E:] = float(current_m_s[0]), float(current_m_s[1])

    def calm_water_resistance_n(self, speed_m_s: float) -> float:
        """Calm-water resistance at speed U [m/s]: R_SW + R_W + R_APP [N], signed to oppose
        the motion (``core.resistance.calm_water_resistance_n``)."""
        return calm_water_resistance_n(speed_m_s, self.p.resistance)

    # -- helpers ----------------------------------------------------------------------------
    def _following_table(self, sea: SeaState):
        table = self._following_resistance if sea.sign > 0 else self._head_resistance
        return None if table is None else table(sea)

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

    def _added_resistance_mode(self) -> tuple[bool, float]:
        """(whether the sea's tabulated added resistance applies, the factor of Joosen's):
        the table in following seas when there is one, else eq. 3.55 in head seas."""
        table = self._following_raw is not None and self._cos_mu * self.sea.sign > 0.0
        # eq. 3.55 is Gerritsma-Beukelman's radiated energy times k / omega_e for head seas; in
        # oblique seas the wave number along the course is k cos(mu) (Salvesen 1978), so the
        # resistance takes -cos(mu): 1 in head seas, 0 abeam
        return table, (-self._cos_mu if not table and self._cos_mu < 0.0 else 0.0)

    @staticmethod
    def _phasors(excitation: Excitation, U) -> tuple:
        """(P3, P5, P1, P2, P6) of ``excitation`` at speed U; P2, P6 None in head or following
        seas (no sway force)."""
        p2 = p6 = None
        if excitation.lateral:
            p2, p6 = excitation.lateral_phasors()
        return (*excitation.phasors(U), p2, p6)

    def _turn_excitation(self) -> None:
        """Rebuild the excitation on the present yaw once it has left the excitation's
        heading by a step (module doc; ``hull_kernel.whole_step_ready`` is False)."""
        yaw = float(self.y[8])
        self._build_excitation(self.sea, yaw)
        if self._fade is not None:
            old_sea, _, t0, duration = self._fade
            old = Excitation(self.strip, old_sea, yaw_rad=yaw,
                             froude_krylov_exponent=self.p.froude_krylov_exponent)
            self._fade = (old_sea, old, t0, duration)
        self._pack_args()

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
    def initial_outputs(self) -> dict[str, float]:
        out = np.empty(len(self.output_signals))
        hull_kernel.write_outputs(out, self.y, 0.0, (0.0,) * 5, 0.0, 0.0, 0.0, self.delta,
                                  self._args)
        return dict(zip(self.output_signals, out.tolist()))

    def step(self, t_s: float, dt_s: float, inputs: Mapping[str, float]) -> dict[str, float]:
        """Advance from ``t_s`` to ``t_s + dt_s`` [s] with the foils' step n-1 outputs held."""
        self._inputs[:] = self._pick(inputs)
        if self._fade is not None:
            self._fade_step(t_s, dt_s)
        else:
            # on the excitation's heading (a straight course) without the kernel's call
            if self._plane is not None and self.y[8] != self.excitation.yaw_rad and \
                    not hull_kernel.whole_step_ready(self._args):
                self._turn_excitation()
            hull_kernel.whole_step(t_s, dt_s, self._inputs, self._out, self._args)
        return dict(zip(self.output_signals, self._out.tolist()))

    def _fade_step(self, t_s: float, dt_s: float) -> None:
        """A step while the sea crossfades: whole_step's kernels around the two seas' terms
        (the old sea's phasors and the blended lateral flow), the step that ends the fade
        included (its flow is still the blend's)."""
        hk = hull_kernel
        hk.steer(dt_s, self._inputs, self._args)
        if self._plane is not None and not hk.whole_step_ready(self._args):
            self._turn_excitation()
        args, y = self._args, tuple(self.y.tolist())
        held, n = hk.hold_step(t_s, self._inputs, args)
        old_sea, old_excitation, t0, duration = self._fade
        plane = self._plane is not None
        drift, flow = (0.0, 0.0), None
        if plane:
            drift = hk.held_drift(t_s, args)
            flow = self._fade_flow(t_s)
        fade = None
        if t_s >= t0 + duration:
            self._fade = None
        else:
            fade = (t0, duration, old_sea, self._phasors(old_excitation, y[1]))
        wind = self._windage is not None
        forced = plane and hk.plane_forced(self.delta, drift[0], flow is not None, wind)
        sea, h, t1 = self.sea, dt_s / self.substeps, t_s + dt_s
        struts = self._strut_buf[:n]
        lateral = self.excitation.lateral
        if fade is None and hk.plane_at_rest(plane, forced, lateral, wind, y[7], y[9]):
            y1, d, f1 = hk.advance(held, sea.kernel_sea, sea.kernel_components,
                                   self._phasor_rows, struts, y, t_s, h, self.substeps, t1)
        else:
            phasors = self._phasor_out if lateral else self._phasor_rows
            seas = (sea.kernel_sea, sea.kernel_components, phasors)
            step = np.zeros(plane_kernel.N_STEP)
            hk.fill_plane_step(step, self.delta, drift[0], drift[1], forced, flow is not None,
                               args)
            if fade is not None:
                seas += self._kernel_sea(old_sea, fade[3])
                step[plane_kernel.FADE:] = (1.0, t0, duration)
            else:
                seas += seas
            flow = self._no_flow if flow is None else np.asarray(flow, float)
            y1, d, f1 = plane_kernel.advance(held, seas, struts, self._man, self._surf,
                                             *self._cross_tables, step, flow, y, t_s, h,
                                             self.substeps, t1)
        hk.finish(t1, y1, d, f1, held, args, self._out)

    def _fade_flow(self, t_s: float) -> tuple[tuple[float, float], ...]:
        """The lateral orbital velocity (+ port) and its rate at the struts and the rudder at
        ``t_s``, each sea's at the surfaces' own positions blended by the crossfade's
        weight."""
        x, U, _, _, _, _, y, v, psi, _ = self.y.tolist()
        c, s = math.cos(psi), math.sin(psi)
        vx, vy, across = U * c - v * s, U * s + v * c, psi + 0.5 * math.pi
        old, _, t0, duration = self._fade
        w = crossfade_weight(t_s, t0, duration)
        seas = ((self.sea, w), (old, 1.0 - w))
        flow = []
        for xs, depth in self.maneuvering.surfaces:
            px, py = x + xs * c, y + xs * s
            v0 = dv = 0.0
            for sea, w in seas:
                u_lat, _, du_lat, _, _ = sea.kinematics(px, -depth, t_s, vx, py, vy, across)
                v0, dv = v0 + w * u_lat, dv + w * du_lat
            flow.append((v0, dv))
        return tuple(flow)
