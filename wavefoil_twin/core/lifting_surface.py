"""Vertical lifting surfaces in the horizontal plane: the foil struts (the keels) and the rudder.

Frame and signs (those of ``core/maneuvering.py``): body axes at the LCG, x forward, y to port,
z up. A surface at x_m moves through the water at (u, w) with w = v + x r; its drift angle is
beta_s = atan2(w, u). A rudder at angle delta has its trailing edge turned to PORT for
delta > 0, so its angle of attack is alpha = beta_s + delta and its lift pushes it to
starboard: a rudder aft of the LCG then turns the bow to port (r > 0), the usual simulation
convention (positive rudder, positive yaw rate). Struts are fixed (delta = 0).

Forces (quasi-steady). Lift L = q A C_L(alpha) normal to the surface's velocity and drag
D = q A C_D(alpha) along it, q = rho V^2 / 2, V^2 = u^2 + w^2, so in body axes

    X = rho A V (C_L w - C_D u) / 2,    Y = -rho A V (C_L u + C_D w) / 2,    N = x Y.

- Lift slope: Prandtl's lifting line, C_L = 2 pi alpha AR/(AR + 2) (thesis eq. 3.45, the
  flapping foils' finite-span factor in core/foil.py), at the EFFECTIVE aspect ratio
  AR_eff = f span/chord. The root of a strut or rudder sits against the hull bottom, or (a
  strut beyond the hull's ends) against the free surface, which at the low depth Froude
  numbers of these vessels (U/sqrt(g h) < 0.5) acts as a rigid wall: either is a reflection
  plane, and "a rudder which almost joins the stern ... theoretically has twice the
  geometrical aspect ratio" (Journee & Pinkster 2002, Introduction in Ship Hydromechanics,
  TU Delft, ch. 4), so f = ``aspect_ratio_factor`` = 2 by default (1: a surface in open
  water, no image).
- Stall: at ``stall_angle_deg``; by default the angle at which the NACA 0012 section of the
  foil model stalls (core/foil.py STALL_ANGLE_RAD, 13 deg, Sheldahl & Klimas 1981) is reached
  by the section's effective angle of attack alpha AR/(AR + 2) (lifting-line downwash), i.e.
  alpha_s = alpha_s,2D (AR_eff + 2)/AR_eff (19.5 deg at AR_eff = 4; at most 45 deg).
  Low-aspect-ratio rudders are known to stall later than their sections for this reason.
- Post-stall: Viterna & Corrigan (1982, "Fixed pitch rotor performance of large horizontal
  axis wind turbines", NASA CP-2230) from the stall point up to 90 deg,
  C_L = A1 sin 2a + A2 cos^2 a / sin a, C_D = B1 sin^2 a + B2 cos a with
  C_D,max = B1 = 1.11 + 0.018 AR_eff, A1 = B1/2 and A2, B2 chosen so that both coefficients
  are continuous at the stall; beyond 90 deg (flow from astern) the curve is mirrored,
  C_L(a) = -C_L(180 deg - a), C_D(a) = C_D(180 deg - a).
- Drag below the stall is the induced drag C_L^2/(pi AR_eff) only: the zero-lift profile
  drag of the struts is in the resistance model (Hoerner's strut drag, thesis eq. 3.56-3.57),
  so a straight course costs nothing here (and the rudder's zero-lift drag is not modelled).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from wavefoil_twin.core import plane_kernel
from wavefoil_twin.core.foil import STALL_ANGLE_RAD as SECTION_STALL_ANGLE_RAD
from wavefoil_twin.errors import TwinConfigError

DEFAULT_ASPECT_RATIO_FACTOR = 2.0
# Steering gear: SOLAS II-1/29.3.2 asks a ship's main steering gear for 35 deg on one side to
# 30 deg on the other in 28 s (2.3 deg/s); a small craft's electric actuator is faster. The
# default is an assumption (no AutoNaut actuator data is published that we found).
DEFAULT_MAX_RATE_DEG_S = 10.0


def finite_span_lift_slope(aspect_ratio: float) -> float:
    """dC_L/dalpha [1/rad] = 2 pi AR/(AR + 2) (lifting line; thesis eq. 3.45)."""
    return 2.0 * math.pi * aspect_ratio / (aspect_ratio + 2.0)


def _finite(key: str, value, positive: bool = False) -> None:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or (positive and not value > 0.0):
        raise TwinConfigError(f'{key} must be {"> 0" if positive else "finite"}, got {value!r}')


@dataclass(frozen=True, kw_only=True)
class LiftingSurface:
    """A vertical lifting surface (a rudder or a foil strut), SI units.

    Parameters
    ----------
    x_m : float
        Position of its quarter chord from the LCG [m], forward positive.
    chord_m : float
        Chord c [m], > 0.
    span_m : float
        Immersed span s [m] below the hull bottom (or the free surface), > 0.
    depth_m : float or None
        Depth below the waterline of the span's centre [m], where the surface samples the flow
        (waves); None: not given (the builder sets it from the hull's draft).
    stall_angle_deg : float or None
        Angle of attack of the stall [deg] in (0, 90); None: the section's stall raised by
        the lifting-line downwash (module docstring).
    aspect_ratio_factor : float
        f in AR_eff = f s/c: 2 with a reflection plane at the root (default), 1 without.
    name : str
        What error messages call it ('rudder', 'strut.fwd', ...).
    """

    x_m: float
    chord_m: float
    span_m: float
    depth_m: float | None = None
    stall_angle_deg: float | None = None
    aspect_ratio_factor: float = DEFAULT_ASPECT_RATIO_FACTOR
    name: str = 'surface'

    def __post_init__(self) -> None:
        _finite(f'{self.name}.x_m', self.x_m)
        for key in ('chord_m', 'span_m'):
            _finite(f'{self.name}.{key}', getattr(self, key), positive=True)
        if self.depth_m is not None:
            _finite(f'{self.name}.depth_m', self.depth_m)
        if self.stall_angle_deg is not None:
            _finite(f'{self.name}.stall_angle_deg', self.stall_angle_deg)
            if not 0.0 < self.stall_angle_deg < 90.0:
                raise TwinConfigError(f'{self.name}.stall_angle_deg must be in (0, 90), got '
                                      f'{self.stall_angle_deg!r}')
        _finite(f'{self.name}.aspect_ratio_factor', self.aspect_ratio_factor)
        if not 1.0 <= self.aspect_ratio_factor <= 2.0:
            raise TwinConfigError(f'{self.name}.aspect_ratio_factor must be in [1, 2], got '
                                  f'{self.aspect_ratio_factor!r}')

    @property
    def area_m2(self) -> float:
        return self.chord_m * self.span_m

    @property
    def aspect_ratio(self) -> float:
        """Geometric aspect ratio s/c [-]."""
        return self.span_m / self.chord_m

    @property
    def effective_aspect_ratio(self) -> float:
        """AR_eff = f s/c [-] (the image in the hull or the surface; module docstring)."""
        return self.aspect_ratio_factor * self.aspect_ratio

    @property
    def lift_slope_per_rad(self) -> float:
        return finite_span_lift_slope(self.effective_aspect_ratio)

    @property
    def stall_angle_rad(self) -> float:
        if self.stall_angle_deg is not None:
            return math.radians(self.stall_angle_deg)
        ar = self.effective_aspect_ratio
        return min(SECTION_STALL_ANGLE_RAD * (ar + 2.0) / ar, math.radians(45.0))


@dataclass(frozen=True, kw_only=True)
class RudderParams:
    """The rudder: a lifting surface, its limits and the commanded angle of the config.

    Parameters
    ----------
    surface : LiftingSurface
        Its geometry (``x_m`` is the quarter chord; the stock sits there).
    max_angle_deg : float
        Angle limit [deg] on either side, in (0, 90); 35 deg is the usual ship limit.
    max_rate_deg_s : float
        Rate limit [deg/s], > 0 (``DEFAULT_MAX_RATE_DEG_S``: an assumption, see there).
    angle_deg : float
        The commanded angle [deg] of the config (positive: trailing edge to port, a turn to
        port), within +-max_angle_deg.
    """

    surface: LiftingSurface
    max_angle_deg: float = 35.0
    max_rate_deg_s: float = DEFAULT_MAX_RATE_DEG_S
    angle_deg: float = 0.0

    def __post_init__(self) -> None:
        for key in ('max_angle_deg', 'max_rate_deg_s', 'angle_deg'):
            _finite(f'rudder.{key}', getattr(self, key))
        if not 0.0 < self.max_angle_deg < 90.0:
            raise TwinConfigError(f'rudder.max_angle_deg must be in (0, 90), got '
                                  f'{self.max_angle_deg!r}')
        if not self.max_rate_deg_s > 0.0:
            raise TwinConfigError(f'rudder.max_rate_deg_s must be > 0, got '
                                  f'{self.max_rate_deg_s!r}')
        if abs(self.angle_deg) > self.max_angle_deg:
            raise TwinConfigError(f'rudder.angle_deg must be in [-{self.max_angle_deg:g}, '
                                  f'{self.max_angle_deg:g}] (rudder.max_angle_deg), got '
                                  f'{self.angle_deg!r}')

    @property
    def max_angle_rad(self) -> float:
        return math.radians(self.max_angle_deg)

    @property
    def max_rate_rad_s(self) -> float:
        return math.radians(self.max_rate_deg_s)


def rudder_angle_after(delta_rad: float, command_rad: float, dt_s: float,
                       rudder: RudderParams) -> float:
    """The rudder angle [rad] after ``dt_s`` [s] moving from ``delta_rad`` toward the command.

    The command is clipped to +-max_angle and the angle moves toward it at most
    max_rate dt_s; a non-finite command (NaN: no command) holds the angle.
    """
    return plane_kernel.rudder_angle(float(delta_rad), float(command_rad), float(dt_s),
                                     rudder.max_angle_rad, rudder.max_rate_rad_s)


class SurfaceConstants(NamedTuple):
    """What ``surface_loads`` needs of one surface, computed once (SI units)."""

    x: float              # quarter-chord position from the LCG [m]
    half_rho_area: float  # rho A / 2 [kg/m]
    slope: float          # lift slope [1/rad]
    stall: float          # stall angle [rad]
    induced: float        # 1/(pi AR_eff): C_D,i = induced C_L^2
    a1: float             # Viterna-Corrigan coefficients (module docstring)
    a2: float
    b1: float
    b2: float


def surface_constants(surface: LiftingSurface, rho_kg_m3: float) -> SurfaceConstants:
    """The constants of one surface in water of density ``rho_kg_m3`` [kg/m^3]."""
    ar = surface.effective_aspect_ratio
    slope, stall = surface.lift_slope_per_rad, surface.stall_angle_rad
    induced = 1.0 / (math.pi * ar)
    cl_s = slope * stall
    cd_s = induced * cl_s * cl_s
    cd_max = 1.11 + 0.018 * min(ar, 50.0)
    s, c = math.sin(stall), math.cos(stall)
    return SurfaceConstants(
        x=float(surface.x_m), half_rho_area=0.5 * rho_kg_m3 * surface.area_m2, slope=slope,
        stall=stall, induced=induced, a1=0.5 * cd_max, a2=(cl_s - cd_max * s * c) * s / (c * c),
        b1=cd_max, b2=(cd_s - cd_max * s * s) / c)


def force_coefficients(alpha_rad: float, k: SurfaceConstants) -> tuple[float, float]:
    """(C_L, C_D) at angle of attack ``alpha_rad`` in [-pi, pi] (module docstring; compiled:
    core/plane_kernel.py, which the hull's step calls)."""
    return plane_kernel.force_coefficients(float(alpha_rad), tuple(k))


def surface_loads(u: float, w: float, delta_rad: float,
                  k: SurfaceConstants) -> tuple[float, float]:
    """(X [N], Y [N]) on a surface moving at (u, w) [m/s] turned by ``delta_rad`` [rad]
    (compiled: core/plane_kernel.py)."""
    return plane_kernel.surface_loads(float(u), float(w), float(delta_rad), tuple(k))
