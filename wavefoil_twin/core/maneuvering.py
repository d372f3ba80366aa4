"""Horizontal-plane (sway and yaw) manoeuvring loads of the hull, its foil struts and rudder.

Frame: body axes at the LCG, x forward, y to PORT, z up (REP-103); u surge, v sway (to port
positive), r yaw rate (counter-clockwise seen from above positive), Y sway force, N yaw moment
about +z. Rudder angle delta > 0: trailing edge to port, which turns a vessel with its rudder
aft of the LCG to port (delta > 0 gives r > 0; ``core/lifting_surface.py``). Drift angle
beta = atan2(v, u), so the course through the water is heading + beta (both counter-clockwise);
in a steady port turn the bow points into the turn and beta < 0.

Equations of motion the hull integrates (the LCG is the origin, so no x_G terms)::

    (m + a22) v' + a26 r'        = Y - m u r
    a26 v'      + (Izz + a66) r' = N
    (surge gets + m v r)

with (X, Y, N) = ``Maneuvering.loads(u, v, r, delta)``, u the speed through the water. The
added masses sit in the mass matrix; ``loads`` holds every other hydrodynamic force:

- Hull, linear: the Clarke, Gedling & Hine (1983) regressions ("The application of manoeuvring
  criteria in hull design using linear theory", Trans. RINA 125, 45-68; reproduced in Fossen
  2021, Handbook of Marine Craft Hydrodynamics and Motion Control, 2nd ed.) of Y'_v, Y'_r,
  N'_v, N'_r on T/L, B/T, B/L and C_B. They fit measured (rotating-arm and PMM) TOTAL
  hydrodynamic derivatives: the ideal-fluid Munk moment (a22 - a11) u v is inside N_v, and the
  added mass's u r terms inside Y_r, N_r, so neither is added again; the rigid-body -m u r is
  not in them and stays in the equation above. Their origin is midships (x = L/2 from the
  ends of the stations); they are moved to the LCG here. Dimensional values use the speed
  U = sqrt(u^2 + v^2): Y = U (Y_v v + Y_r r) with Y_v = Y'_v rho L^2 / 2, and so on.
- Hull, non-linear: cross-flow drag (Hooft 1994, "The cross-flow drag on a manoeuvring ship",
  Ocean Eng. 21(3)), Y = -rho C_D / 2 int T(x) |v + x r| (v + x r) dx and N its moment, with
  the stations' drafts T(x). It has no linear part, so the linear derivatives stay Clarke's.
- The foil struts (one per foil, at the foil's x, spanning from the hull bottom, or the
  surface beyond the hull's ends, down to the foil) and the rudder as lifting surfaces
  (``core/lifting_surface.py``): lift from the local inflow (u, v + x r), stall, induced drag
  (their X). The foils' horizontal wings make no sway force and are left out, as is the
  yaw moment of their drag across the span in a turn (second order in r).

The sway added mass comes from the same stations: each section's Lewis form (``sections.py``)
moving sideways in the zero-frequency (double-body) limit, where the free surface is a rigid
wall and the section and its mirror image form one closed body. For the map
x + i y = M (zeta + a1/zeta + a3/zeta^3) the double body's added mass is
rho pi M^2 ((1 - a1)^2 + 3 a3^2): the added mass of a 2-D body is rho (2 pi mu - S) with mu
the far-field dipole of its potential per unit speed, here M^2 (1 - a1) (the mapped circle's
Kirchhoff potential), and S = pi M^2 (1 - a1^2 - 3 a3^2) its area. Half of it is the section's:
a22(x) = rho pi M^2 ((1 - a1)^2 + 3 a3^2)/2 per unit length; rho pi R^2/2 for a half circle,
rho pi T^2/2 for a flat plate of draft T (and for any half ellipse of draft T). Then
a22 = int a22(x) dx, a26 = a62 = int x a22(x) dx, a66 = int x^2 a22(x) dx (the force of the
sectional added mass is -a22(x) (v' + x r') at each x).

``linear_turn`` solves the steady state of these equations linearised about a straight
course at speed u: [Y_v, Y_r - m u; N_v, N_r] [v; r] = -[Y_delta; N_delta] delta.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wavefoil_twin.core import plane_kernel
from wavefoil_twin.core.hull_geometry import HullStations
from wavefoil_twin.core.lifting_surface import (
    LiftingSurface,
    RudderParams,
    SurfaceConstants,
    surface_constants,
)
from wavefoil_twin.core.sections import lewis_coefficients, lewis_valid_area_coefficient_range
from wavefoil_twin.errors import TwinConfigError

LINEAR_DERIVATIVES = ('clarke1983', 'none')
# Hoerner's (1965, Fluid-Dynamic Drag, ch. 3) 2-D cross-flow drag of ship-like sections falls
# from 2 (a flat plate, B/2T -> 0) to about 0.6 for B/2T >= 2; at the B/2T ~ 1.6 of FLEUR and
# the 5 m vessel it is about 0.7 (his curve as digitised by Leite et al. 1998, Appl. Ocean
# Res. 20, and used by Fossen 2021 for cross-flow drag).
DEFAULT_CROSS_FLOW_DRAG_COEFFICIENT = 0.7


@dataclass(frozen=True, kw_only=True)
class ManeuveringParams:
    """What the horizontal-plane model needs besides the hull stations.

    Parameters
    ----------
    rudder : RudderParams or None
        None: no rudder.
    struts : tuple of LiftingSurface
        The foil struts (keels), each at its foil's x.
    cross_flow_drag_coefficient : float
        C_D of the cross-flow drag [-], in [0, 3] (``DEFAULT_CROSS_FLOW_DRAG_COEFFICIENT``).
    linear_derivatives : str
        'clarke1983' (module docstring) or 'none' (no linear hull terms: struts, rudder and
        cross-flow drag only).
    """

    rudder: RudderParams | None = None
    struts: tuple[LiftingSurface, ...] = ()
    cross_flow_drag_coefficient: float = DEFAULT_CROSS_FLOW_DRAG_COEFFICIENT
    linear_derivatives: str = 'clarke1983'

    def __post_init__(self) -> None:
        cd = self.cross_flow_drag_coefficient
        if not (isinstance(cd, (int, float)) and math.isfinite(cd) and 0.0 <= cd <= 3.0):
            raise TwinConfigError('maneuvering.cross_flow_drag_coefficient must be in [0, 3], '
                                  f'got {cd!r}')
        if self.linear_derivatives not in LINEAR_DERIVATIVES:
            raise TwinConfigError(f'maneuvering.linear_derivatives must be one of '
                                  f'{LINEAR_DERIVATIVES}, got {self.linear_derivatives!r}')
        object.__setattr__(self, 'struts', tuple(self.struts))


def clarke_derivatives(length_m: float, beam_m: float, draft_m: float,
                       block_coefficient: float) -> dict[str, float]:
    """Clarke, Gedling & Hine (1983) prime derivatives about midships.

    Y'_v = -pi (T/L)^2 (1 + 0.40 C_B B/T),   Y'_r = -pi (T/L)^2 (-1/2 + 2.2 B/L - 0.080 B/T),
    N'_v = -pi (T/L)^2 (1/2 + 2.4 T/L),      N'_r = -pi (T/L)^2 (1/4 + 0.039 B/T - 0.56 B/L),
    made non-dimensional with rho L^2 U/2 (Y_v), rho L^3 U/2 (Y_r, N_v), rho L^4 U/2 (N_r).
    They are the same in this frame (y port, z up) as in Clarke's (y starboard, z down): a
    half turn about x flips v, r, Y and N together.

    Returns
    -------
    dict
        'Y_v', 'Y_r', 'N_v', 'N_r' [-].
    """
    t_l, b_t, b_l = draft_m / length_m, beam_m / draft_m, beam_m / length_m
    s = math.pi * t_l * t_l
    return {'Y_v': -s * (1.0 + 0.40 * block_coefficient * b_t),
            'Y_r': -s * (-0.5 + 2.2 * b_l - 0.080 * b_t),
            'N_v': -s * (0.5 + 2.4 * t_l),
            'N_r': -s * (0.25 + 0.039 * b_t - 0.56 * b_l)}


def moved_derivatives(d: dict[str, float], x_m: float) -> dict[str, float]:
    """Linear derivatives about a point at x_m [m] moved to the origin (same units as ``d``).

    With v_P = v + x_m r at the old point and N = N_P + x_m Y about the new one.
    """
    yv, yr, nv, nr = d['Y_v'], d['Y_r'], d['N_v'], d['N_r']
    return {'Y_v': yv, 'Y_r': yr + x_m * yv, 'N_v': nv + x_m * yv,
            'N_r': nr + x_m * (yr + nv) + x_m * x_m * yv}


def sway_added_mass_per_length(beam_m: float, draft_m: float, area_coefficient: float,
                               rho_kg_m3: float) -> float:
    """Zero-frequency sway added mass a22 [kg/m] of one section (module docstring).

    Zero draft gives 0; zero beam a flat plate, rho pi T^2/2. Area coefficients outside the
    Lewis-valid range are clipped to it, as the heave table does (``sections.py``).
    """
    if draft_m <= 0.0:
        return 0.0
    if beam_m <= 0.0:
        return 0.5 * rho_kg_m3 * math.pi * draft_m * draft_m
    lo, hi = lewis_valid_area_coefficient_range(beam_m / draft_m)
    sigma = min(max(float(area_coefficient), lo), hi)
    m, a1, a3 = lewis_coefficients(beam_m, draft_m, sigma)
    return 0.5 * rho_kg_m3 * math.pi * m * m * ((1.0 - a1) ** 2 + 3.0 * a3 * a3)


class CrossFlowDrag:
    """-rho C_D/2 int T |v + x r| (v + x r) dx and its moment, in O(1) per call.

    Where w = v + x r keeps its sign along the hull, the integral is the quadratic
    v^2 M0 + 2 v r M1 + r^2 M2 in the draft moments M_k = int T x^k dx; where it changes sign
    (at x0 = -v/r) the two parts come from the moments up to x0. The moments are exact for
    drafts linear between the stations (cumulative sums per segment at build time, the one
    segment holding x0 at call time).
    """

    def __init__(self, stations: HullStations, coefficient: float, rho_kg_m3: float):
        x, t = stations.x_m, stations.draft_m
        self.k = 0.5 * rho_kg_m3 * coefficient
        self.xs = x.tolist()
        slope = np.diff(t) / np.diff(x)
        # T = c + s x on each segment
        self.segments = list(zip((t[:-1] - slope * x[:-1]).tolist(), slope.tolist()))
        self.cumulative = [[0.0] * 4]
        for i, (c, s) in enumerate(self.segments):
            part = self._segment(c, s, self.xs[i], self.xs[i + 1])
            self.cumulative.append([a + b for a, b in zip(self.cumulative[-1], part)])
        # as core/plane_kernel.py takes them: stations, segments (c, s), moments per station
        self.tables = (np.array(self.xs), np.array(self.segments).reshape(-1, 2),
                       np.array(self.cumulative).reshape(-1, 4))

    @staticmethod
    def _segment(c: float, s: float, a: float, b: float) -> list[float]:
        """int_a^b (c + s x) x^k dx for k = 0..3."""
        pa, pb, out = a, b, []
        for k in range(4):            # pa = a^(k+1), pb = b^(k+1)
            qa, qb = pa * a, pb * b
            out.append(c * (pb - pa) / (k + 1) + s * (qb - qa) / (k + 2))
            pa, pb = qa, qb
        return out

    def loads(self, v: float, r: float) -> tuple[float, float]:
        """(Y [N], N [N m]) at sway v [m/s] and yaw rate r [rad/s] (compiled:
        core/plane_kernel.cross_flow_loads)."""
        if self.k == 0.0:
            return 0.0, 0.0
        return plane_kernel.cross_flow_loads(self.k, *self.tables, float(v), float(r))


DERIVATIVE_KEYS = ('Y_v', 'Y_r', 'N_v', 'N_r', 'Y_delta', 'N_delta')
# the SI unit of each derivative and the power of L (and of U) in its prime scale rho L^n U^k/2
SI_UNITS = {'Y_v': 'kg_s', 'Y_r': 'kg_m_s', 'N_v': 'kg_m_s', 'N_r': 'kg_m2_s',
            'Y_delta': 'n_per_rad', 'N_delta': 'nm_per_rad'}
PRIME_SCALE = {'Y_v': (2, 1), 'Y_r': (3, 1), 'N_v': (3, 1), 'N_r': (4, 1), 'Y_delta': (2, 2),
               'N_delta': (3, 2)}


def _surface_derivatives(k: SurfaceConstants, u: float, rudder: bool) -> dict[str, float]:
    """Linear derivatives [SI] of one surface at speed u > 0 (lift slope; no stall)."""
    yv = -k.half_rho_area * k.slope * u
    d = {'Y_v': yv, 'Y_r': k.x * yv, 'N_v': k.x * yv, 'N_r': k.x * k.x * yv,
         'Y_delta': 0.0, 'N_delta': 0.0}
    if rudder:
        d['Y_delta'] = yv * u
        d['N_delta'] = k.x * yv * u
    return d


def _sum(*parts: dict[str, float]) -> dict[str, float]:
    return {key: sum(p[key] for p in parts) for key in DERIVATIVE_KEYS}


class Maneuvering:
    """Sway/yaw loads and coefficients of one vessel (module docstring), SI units.

    Parameters
    ----------
    params : ManeuveringParams
        Rudder, struts, cross-flow drag, linear hull derivatives.
    stations : HullStations
        The hull; L, B, T are the stations' length, largest beam and draft, C_B theirs.
    mass_kg : float
        m of the equations of motion [kg] (the foils included: they sway with the hull).
    yaw_inertia_kg_m2 : float
        Izz about the LCG [kg m^2].
    rho_kg_m3 : float
        Water density [kg/m^3].
    """

    def __init__(self, params: ManeuveringParams, stations: HullStations, *, mass_kg: float,
                 yaw_inertia_kg_m2: float, rho_kg_m3: float):
        for key, value in (('mass_kg', mass_kg), ('yaw_inertia_kg_m2', yaw_inertia_kg_m2),
                           ('rho_kg_m3', rho_kg_m3)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
                raise TwinConfigError(f'maneuvering: {key} must be > 0, got {value!r}')
        self.params, self.stations = params, stations
        self.mass_kg, self.yaw_inertia_kg_m2 = float(mass_kg), float(yaw_inertia_kg_m2)
        self.rho_kg_m3 = float(rho_kg_m3)
        self.length_m = stations.length_m
        self.midship_x_m = 0.5 * float(stations.x_m[0] + stations.x_m[-1])
        self.added_mass = self._added_mass()
        self.hull_per_speed = self._hull_per_speed()
        h = self.hull_per_speed
        self._kyv, self._kyr, self._knv, self._knr = h['Y_v'], h['Y_r'], h['N_v'], h['N_r']
        cd = params.cross_flow_drag_coefficient
        self._cross = CrossFlowDrag(stations, cd, rho_kg_m3) if cd > 0.0 else None
        self._struts = tuple(surface_constants(s, rho_kg_m3) for s in params.struts)
        self._rudder = (surface_constants(params.rudder.surface, rho_kg_m3)
                        if params.rudder is not None else None)
        self._tables = self.kernel_tables()

    def _added_mass(self) -> tuple[float, float, float]:
        st = self.stations
        a = np.array([sway_added_mass_per_length(b, d, s, self.rho_kg_m3) for b, d, s in
                      zip(st.beam_m, st.draft_m, st.area_coefficient)])
        self.sectional_added_mass_kg_m = a
        w, x = st.weights_m, st.x_m
        return float(w @ a), float(w @ (x * a)), float(w @ (x * x * a))

    def _hull_per_speed(self) -> dict[str, float]:
        """Clarke's derivatives about the LCG per unit speed U: Y_v / U [kg/m], ..."""
        if self.params.linear_derivatives == 'none':
            return {'Y_v': 0.0, 'Y_r': 0.0, 'N_v': 0.0, 'N_r': 0.0}
        st = self.stations
        L = self.length_m
        prime = clarke_derivatives(L, st.max_beam_m, st.max_draft_m,
                                   st.form_coefficients()['block'])
        q = 0.5 * self.rho_kg_m3
        si = {'Y_v': prime['Y_v'] * q * L ** 2, 'Y_r': prime['Y_r'] * q * L ** 3,
              'N_v': prime['N_v'] * q * L ** 3, 'N_r': prime['N_r'] * q * L ** 4}
        return moved_derivatives(si, self.midship_x_m)

    def kernel_tables(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                     np.ndarray]:
        """``loads``' constants as core/plane_kernel.py takes them.

        Returns
        -------
        tuple
            ``man`` (plane_kernel.N_MAN: the mass, Y_v/U, Y_r/U, N_v/U, N_r/U, rho C_D/2 (0:
            no cross-flow drag), the number of struts, 1 with a rudder; the mass matrix and
            the wind left 0 for the hull); the surfaces' constants (struts then rudder,
            n x 9); the cross-flow drag's stations (n,), segments' drafts c + s x (n - 1, 2)
            and draft moments up to each station (n, 4), or placeholders without it.
        """
        k, cross = plane_kernel, self._cross
        surfaces = self._struts + ((self._rudder,) if self._rudder is not None else ())
        rows = np.array([tuple(c) for c in surfaces], dtype=float).reshape(-1, 9)
        tables = cross.tables if cross is not None else (
            np.zeros(2), np.zeros((1, 2)), np.zeros((2, 4)))
        man = np.zeros(k.N_MAN)
        man[k.MASS], man[k.KYV:k.KNR + 1] = self.mass_kg, (self._kyv, self._kyr, self._knv,
                                                            self._knr)
        man[k.CROSS_K] = cross.k if cross is not None else 0.0
        man[k.N_STRUTS], man[k.RUDDER] = len(self._struts), self._rudder is not None
        return (man, rows, *tables)

    @property
    def surfaces(self) -> tuple[tuple[float, float], ...]:
        """(x [m] from the LCG, depth [m] of the span centre) of each lifting surface, the
        struts then the rudder: where ``loads``' ``wave_flow`` is sampled."""
        rudder = self.params.rudder
        surfaces = self.params.struts + ((rudder.surface,) if rudder is not None else ())
        return tuple((f.x_m, f.depth_m if f.depth_m is not None else 0.5 * f.span_m)
                     for f in surfaces)

    def loads(self, u: float, v: float, r: float, delta_rad: float,
              wave_flow: tuple[float, ...] | None = None) -> tuple[float, float, float]:
        """(X [N], Y [N], N [N m]) hydrodynamic manoeuvring loads in body axes.

        Not including the added-mass inertia terms (those sit in the mass matrix): linear
        hull derivatives + cross-flow drag + struts + rudder (X: the surfaces' induced drag
        and lift component). u, v [m/s] through the water, r [rad/s], delta [rad]. A straight
        course (v = r = delta = 0) in still water returns (0.0, 0.0, 0.0) at once.
        ``wave_flow``: the waves' lateral orbital velocity [m/s, + port] at each surface
        (``surfaces`` order); a surface's inflow is then the hull's motion there less it.
        """
        if v == 0.0 and r == 0.0 and delta_rad == 0.0 and wave_flow is None:
            return 0.0, 0.0, 0.0
        man, surf, xs, segs, cum = self._tables
        flow = np.zeros((surf.shape[0], 2))
        if wave_flow is not None:
            flow[:, 0] = wave_flow
        return plane_kernel.maneuvering_loads(man, surf, xs, segs, cum, float(u), float(v),
                                              float(r), float(delta_rad),
                                              wave_flow is not None, flow, 0.0)

    def derivatives(self, u: float) -> dict[str, dict[str, float]]:
        """Linear derivatives [SI] at speed u > 0 [m/s] about a straight course.

        Returns
        -------
        dict
            'hull', 'struts', 'rudder', 'total': each {'Y_v' [kg/s], 'Y_r' [kg m/s],
            'N_v' [kg m/s], 'N_r' [kg m^2/s], 'Y_delta' [N/rad], 'N_delta' [N m/rad]}.
        """
        if not (math.isfinite(u) and u > 0.0):
            raise TwinConfigError(f'maneuvering: the speed must be > 0 m/s, got {u!r}')
        hull = {key: self.hull_per_speed.get(key, 0.0) * u for key in DERIVATIVE_KEYS}
        struts = _sum(*[_surface_derivatives(k, u, False) for k in self._struts],
                      dict.fromkeys(DERIVATIVE_KEYS, 0.0))
        rudder = (_surface_derivatives(self._rudder, u, True) if self._rudder is not None
                  else dict.fromkeys(DERIVATIVE_KEYS, 0.0))
        return {'hull': hull, 'struts': struts, 'rudder': rudder,
                'total': _sum(hull, struts, rudder)}

    def turn_gains(self, u: float) -> tuple[float, float]:
        """(v/delta [m/s per rad], r/delta [1/s]) of the linearised steady turn at u > 0."""
        d = self.derivatives(u)['total']
        a12 = d['Y_r'] - self.mass_kg * u
        det = d['Y_v'] * d['N_r'] - d['N_v'] * a12
        if det == 0.0:
            raise TwinConfigError('maneuvering: the linear equations are singular (neutral '
                                  'straight-line stability); no steady turn')
        b0, b1 = -d['Y_delta'], -d['N_delta']
        return (b0 * d['N_r'] - a12 * b1) / det, (d['Y_v'] * b1 - d['N_v'] * b0) / det

    def linear_turn(self, u: float, delta_rad: float) -> tuple[float, float]:
        """Steady yaw rate r [rad/s] and drift angle beta = atan2(v, u) [rad] of the
        LINEARISED equations (module docstring) at speed u > 0 [m/s], rudder delta [rad]."""
        gv, gr = self.turn_gains(u)
        return gr * delta_rad, math.atan2(gv * delta_rad, u)

    def coefficients(self, u: float) -> dict:
        """The model's coefficients at speed u > 0 [m/s], SI and prime (non-dimensional).

        Prime scales (Clarke 1983; SNAME): forces by rho L^2 U^2/2, moments by rho L^3 U^2/2,
        v by U, r by U/L, so Y'_v = Y_v/(rho L^2 U/2), Y'_r = Y_r/(rho L^3 U/2),
        N'_v = N_v/(rho L^3 U/2), N'_r = N_r/(rho L^4 U/2), Y'_delta = Y_delta/(rho L^2 U^2/2),
        N'_delta = N_delta/(rho L^3 U^2/2); masses by rho L^3/2 (a22, m), rho L^4/2 (a26) and
        rho L^5/2 (a66, Izz). L is the stations' length, U = u. The straight-line stability
        index C = Y_v N_r - N_v (Y_r - m u) is > 0 for a directionally stable vessel.
        """
        d = self.derivatives(u)
        L, q = self.length_m, 0.5 * self.rho_kg_m3

        def prime(key: str, value: float) -> float:
            n, k = PRIME_SCALE[key]
            return value / (q * L ** n * u ** k)

        a22, a26, a66 = self.added_mass
        t = d['total']
        a12 = t['Y_r'] - self.mass_kg * u
        gv, gr = self.turn_gains(u)
        st = self.stations
        return {
            'speed_m_s': u, 'rho_kg_m3': self.rho_kg_m3,
            'hull': {'length_m': L, 'beam_m': st.max_beam_m, 'draft_m': st.max_draft_m,
                     'block_coefficient': st.form_coefficients()['block'],
                     'midship_x_m': self.midship_x_m,
                     'linear_derivatives': self.params.linear_derivatives,
                     'cross_flow_drag_coefficient': self.params.cross_flow_drag_coefficient},
            'mass_kg': self.mass_kg, 'yaw_inertia_kg_m2': self.yaw_inertia_kg_m2,
            'added_mass': {'a22_kg': a22, 'a26_kg_m': a26, 'a66_kg_m2': a66},
            'derivatives': {part: {f'{k}_{SI_UNITS[k]}': v for k, v in values.items()}
                            for part, values in d.items()},
            'prime': {'mass': self.mass_kg / (q * L ** 3),
                      'yaw_inertia': self.yaw_inertia_kg_m2 / (q * L ** 5),
                      'a22': a22 / (q * L ** 3), 'a26': a26 / (q * L ** 4),
                      'a66': a66 / (q * L ** 5),
                      **{part: {k: prime(k, v) for k, v in values.items()}
                         for part, values in d.items()}},
            'rudder': self._rudder_summary(),
            'struts': [{'x_m': s.x_m, 'chord_m': s.chord_m, 'span_m': s.span_m,
                        'effective_aspect_ratio': s.effective_aspect_ratio,
                        'lift_slope_per_rad': s.lift_slope_per_rad}
                       for s in self.params.struts],
            'stability_index_n2_s2': t['Y_v'] * t['N_r'] - t['N_v'] * a12,
            'stability_index_prime': (prime('Y_v', t['Y_v']) * prime('N_r', t['N_r'])
                                      - prime('N_v', t['N_v']) * prime('Y_r', a12)),
            'steady_turn': {'yaw_rate_per_rudder_s': gr, 'sway_per_rudder_m_s': gv,
                            'drift_per_rudder': gv / u},
        }

    def _rudder_summary(self) -> dict | None:
        if self.params.rudder is None:
            return None
        rp = self.params.rudder
        s = rp.surface
        return {'x_m': s.x_m, 'chord_m': s.chord_m, 'span_m': s.span_m, 'area_m2': s.area_m2,
                'effective_aspect_ratio': s.effective_aspect_ratio,
                'lift_slope_per_rad': s.lift_slope_per_rad,
                'stall_angle_deg': math.degrees(s.stall_angle_rad),
                'max_angle_deg': rp.max_angle_deg, 'max_rate_deg_s': rp.max_rate_deg_s,
                'angle_deg': rp.angle_deg}
