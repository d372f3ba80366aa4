"""Mean lateral wave drift force and yaw moment on the hull in oblique seas.

A wave train meeting the hull's side is partly reflected; the reflected wave's momentum flux
pushes the hull along the waves' travel. For a long body the mean force per unit length normal
to it is (Longuet-Higgins 1977, from the momentum balance; no dissipation)

    f = 1/2 rho g a^2 R^2 sin(mu) |sin(mu)|

with mu the angle between the heading and the waves' direction of travel (sin^2 mu: the
short-wave asymptote's waterline factor, Faltinsen 1990 sec. 5.3) and R the reflection
coefficient of the section. Each station is taken as a thin fixed vertical barrier from the
surface to its draft T, whose deep-water reflection coefficient is exact (Ursell 1947):

    R = pi I1(kT) / sqrt(pi^2 I1(kT)^2 + K1(kT)^2)

R -> 1 in short waves (kT >> 1) and R ~ pi (kT)^2 / 2 in long ones, where a slender hull
reflects almost nothing: the drift of a 5 m vessel in ocean swell is that small. Each sea-state
component contributes its own a_j^2 (the mean force is quadratic: components add); the force
is integrated over the stations and its moment about the LCG gives the yaw moment. The hull's
own motions (which radiate waves too) and the foils' struts are left out.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.special import i1e, k1e

from wavefoil_twin.core.frames import exact_cos_sin
from wavefoil_twin.core.hull_geometry import HullStations


def barrier_reflection(kt) -> np.ndarray:
    """|R| of a thin fixed vertical barrier of draft T in deep water at k T (Ursell 1947).

    The exponentially scaled Bessel functions keep the ratio finite at any k T:
    I1 = i1e e^{kT}, K1 = k1e e^{-kT}, so R = pi i1e / sqrt(pi^2 i1e^2 + k1e^2 e^{-4 kT}).
    """
    x = np.asarray(kt, float)
    i, k = i1e(x), k1e(x) * np.exp(-2.0 * x)
    return math.pi * i / np.sqrt((math.pi * i) ** 2 + k * k)


def reflection_squared(stations: HullStations, wavenumbers_rad_m: np.ndarray) -> np.ndarray:
    """R^2 of every component at every station, (n, n_st): ``barrier_reflection`` at k_j T(x),
    which does not depend on the heading (a turning hull reuses it)."""
    return barrier_reflection(wavenumbers_rad_m[:, None] * stations.draft_m[None, :]) ** 2


def mean_drift(stations: HullStations, wavenumbers_rad_m: np.ndarray, amplitudes_m: np.ndarray,
               travel_rad: np.ndarray, *, rho_kg_m3: float, g_m_s2: float,
               reflection_sq: np.ndarray | None = None) -> tuple[float, float]:
    """Mean sway force [N] (+ to port) and yaw moment [N m] (+ counter-clockwise).

    Parameters
    ----------
    stations : HullStations
        The hull's stations (x from the LCG, draft T(x)).
    wavenumbers_rad_m, amplitudes_m : ndarray
        k_j and a_j of the components, shape (n,).
    travel_rad : ndarray
        Direction of each component's travel relative to the heading, mu_j [rad] (0
        following, pi head, pi/2 travelling to port), shape (n,).
    reflection_sq : ndarray, optional
        ``reflection_squared(stations, wavenumbers_rad_m)``, when the caller keeps it.
    """
    _, s = exact_cos_sin(travel_rad)
    weight = 0.5 * rho_kg_m3 * g_m_s2 * amplitudes_m ** 2 * s * np.abs(s)         # (n,)
    if not np.any(weight):
        return 0.0, 0.0
    r2 = reflection_sq if reflection_sq is not None else reflection_squared(
        stations, wavenumbers_rad_m)
    per_station = weight @ r2                                        # f(x) [N/m], (n_st,)
    w = stations.weights_m
    return float(np.sum(w * per_station)), float(np.sum(w * stations.x_m * per_station))
