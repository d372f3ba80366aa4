"""Compiled per-step hold of the hull stepper (core/hull.py): what the hull's step holds over
one macro step (hull_kernel.hold_step), in one call.

At the step's speed and encounter frequency: the strip-theory coefficients (eq. 3.4-3.13, one
row of ``StripTheory``'s tabulated sums interpolated in log omega), the wave excitation
phasors of every sea component (eq. 3.17-3.18, 3.53, ``Excitation``), Joosen's added
resistance with the foils' lift damping (eq. 3.55), the calm-water resistance coefficient
(eq. 3.54-3.57, ``core/resistance.py``), and from the foils' inputs the mass matrix's inverse,
the foil force sums and the free foils' struts (``core/hull.py``'s module docstring).
``StripTheory.radiation`` and ``Excitation.phasors`` call the same functions, so the
interpreted and compiled users of the coefficients share one implementation.

Numba compiles without fastmath and calls the same libm log, log10, sin, cos and pow, so each
expression gives the doubles the interpreted code gave for it: complex products as CPython
(and numpy, here) multiply, numpy's complex quotient written out, an irregular sea's
log-frequency position by np.interp as the array code had it, |C(k)| with foil_kernel's
correctly rounded hypot (CPython's), and squares by libm's pow as CPython's ``x ** 2``.
Cached on disk (core/jit_kernel.py).

Packed arguments, built once per hull (``HullStepper._hold_tables``): ``consts``
(``N_CONSTS`` floats, indices below), ``rows`` the strip theory's sums per grid frequency
(n_omega, 8), ``theodorsen`` the C(k) table (foil_kernel.lift_deficiency_abs), ``wave`` the
wave resistance table (n_tau, 6: tau, c, and the interval's cubic c3..c0), ``levers`` the
foils (n_foils, 4: x, depth, chord, span), and per excitation ``diff`` (n_comp, n_omega, 4)
the complex diffraction sums, ``comp`` (n_comp, 7) complex (k_x, omega, amplitude, FK3, FK5,
FK1, transom e) and ``edge`` (3, n_omega) the transom section's a3, b3 and the grid's log
omega.
"""
from __future__ import annotations

import math

from wavefoil_twin.core.foil_kernel import lift_deficiency_abs
from wavefoil_twin.core.jit_kernel import kernel

# consts: the grid (first log, log step, first and last frequency, size), the transom's xi,
# the hull's masses, rho, g, the sea's sign, the peak's (k_x, s omega), the resistance's
# particulars, the wave table's range, and 2.0: a square as CPython's x ** 2 computes it is
# libm's pow(x, 2.0), which differs from x * x in the last bit for about 1 x in 1000, and
# LLVM turns a pow with a constant exponent of 2 into x * x, so the exponent is read at run
# time
(LG0, DLG, LO, HI, N_GRID, XI_A, MASS, INERTIA, RHO, G, SIGN, PEAK_KX, PEAK_SOM, FOIL_TERMS,
 R_HALF_RHO_S, R_FORM, R_LENGTH, R_NU, R_CHORD, R_APP_SHAPE, R_HALF_RHO, R_AREA, W_N, W_GL,
 W_UMIN, C33, C35, C55, TWO) = range(29)
N_CONSTS = 29
_RE_MIN = 1.0e4                 # core/resistance.py


@kernel
def row_position(consts, omega):
    """(index i, weight f, clamped?) of omega [rad/s] on the log-uniform grid: the row pair
    i, i + 1 and the weight of the second; an omega outside the grid is clamped to it."""
    lo, hi = consts[LO], consts[HI]
    clamped = not lo <= omega <= hi
    if clamped:
        omega = min(max(omega, lo), hi)
    x = (math.log(omega) - consts[LG0]) / consts[DLG]
    n2 = int(consts[N_GRID]) - 2
    i = min(int(x), n2) if x >= 0.0 else 0        # NaN (a diverging run): the first row
    return i, x - i, clamped


@kernel
def radiation(consts, rows, omega_e, U):
    """Global coefficients (a33, a35, a53, a55, b33, b35, b53, b55, k33, k35, k53, k55) at
    omega_e [rad/s] and speed U [m/s] (eq. 3.4-3.13; ``strip_theory.Radiation``), and whether
    omega_e was clamped to the table."""
    i, f, clamped = row_position(consts, omega_e)
    g = 1.0 - f
    A0 = rows[i, 0] * g + rows[i + 1, 0] * f
    A1 = rows[i, 1] * g + rows[i + 1, 1] * f
    A2 = rows[i, 2] * g + rows[i + 1, 2] * f
    B0 = rows[i, 3] * g + rows[i + 1, 3] * f
    B1 = rows[i, 4] * g + rows[i + 1, 4] * f
    B2 = rows[i, 5] * g + rows[i + 1, 5] * f
    aA = rows[i, 6] * g + rows[i + 1, 6] * f
    bA = rows[i, 7] * g + rows[i + 1, 7] * f
    we = min(max(omega_e, consts[LO]), consts[HI])
    xi_a = consts[XI_A]
    we2 = we * we
    xi_a2 = xi_a ** consts[TWO]
    return ((A0, -A1, -A1, A2,                                              # eq. 3.5-3.9
             B0 + U * aA,                                                   # eq. 3.10
             -B1 + U * A0 - U * xi_a * aA - U * U / we2 * bA,               # eq. 3.11
             -B1 - U * A0 - U * xi_a * aA,                                  # eq. 3.12
             B2 + U * U / we2 * B0 + U * xi_a2 * aA + U * U / we2 * xi_a * bA,  # eq. 3.13
             U * bA,                                                        # eq. 3.5
             U * B0 - U * xi_a * bA + U * U * aA,                           # eq. 3.7
             -U * B0 - U * xi_a * bA,                                       # eq. 3.8
             -U * U * A0 + U * xi_a2 * bA - U * U * xi_a * aA),             # eq. 3.9
            clamped)


@kernel
def _numpy_quotient(a, b):
    """a / b for a real a and a complex b with numpy's complex128 algorithm (Smith's, times the
    reciprocal of the scaled denominator; strip_theory._numpy_quotient)."""
    br, bi = b.real, b.imag
    if abs(br) >= abs(bi):
        rat = bi / br
        scl = 1.0 / (br + bi * rat)
        return complex((a + 0.0 * rat) * scl, (0.0 - a * rat) * scl)
    rat = br / bi
    scl = 1.0 / (bi + br * rat)
    return complex((a * rat + 0.0) * scl, (0.0 * rat - a) * scl)


@kernel
def bisect_right(a, n, x):
    """The index i with a[i - 1] <= x < a[i] in the sorted a[:n] (bisect.bisect_right)."""
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) // 2
        if x < a[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


@kernel
def _interp_position(xp, x):
    """np.interp(x, xp, arange(n)) for a finite x in numpy's arithmetic: 0 and n - 1 at and
    beyond the ends, the grid point's index at a grid point, else slope (x - xp[j]) + j with
    slope = (j + 1 - j) / (xp[j + 1] - xp[j])."""
    n = xp.size
    if not x > xp[0]:
        return 0.0
    if not x < xp[n - 1]:
        return float(n - 1)
    j = bisect_right(xp, n, x) - 1
    if x == xp[j]:
        return float(j)
    return 1.0 / (xp[j + 1] - xp[j]) * (x - xp[j]) + j


@kernel
def _component_position(consts, edge, omega, irregular):
    """(index i, weight f) of a component's |psi'| = omega [rad/s], inside the grid, on the
    log-frequency grid: in a regular sea as ``row_position`` (the one-component code's
    arithmetic), in an irregular one as np.interp on the grid's logs (the array code's),
    each the doubles of the interpreted code it replaces."""
    if not irregular:
        i, f, _ = row_position(consts, omega)
        return i, f
    x = _interp_position(edge[2], math.log(omega))
    i = min(int(x), int(consts[N_GRID]) - 2) if x >= 0.0 else 0
    return i, x - i


@kernel
def phasors(consts, diff, comp, edge, U, out):
    """(P3 [N], P5 [N m], P1 [N]) of every component at forward speed U [m/s] into the rows of
    ``out`` (3, n_comp) complex (eq. 3.17-3.18, 3.53; ``Excitation.phasors``).

    The diffraction uses the signed phase rate psi' = k_x U - s omega of each component,
    clamped in size to the table, and the table row at |psi'|.
    """
    s, xi_a = consts[SIGN], consts[XI_A]
    for j in range(comp.shape[0]):
        k, om, amp = comp[j, 0].real, comp[j, 1].real, comp[j, 2].real
        fk3, fk5, fk1, eA = comp[j, 3], comp[j, 4], comp[j, 5], comp[j, 6]
        rate = k * U - s * om
        we = min(max(abs(rate), consts[LO]), consts[HI])
        rate = we if rate >= 0.0 else -we
        i, f = _component_position(consts, edge, we, comp.shape[0] > 1)
        g = 1 - f
        c0 = diff[j, i, 0] * g + diff[j, i + 1, 0] * f
        c1 = diff[j, i, 1] * g + diff[j, i + 1, 1] * f
        c2 = diff[j, i, 2] * g + diff[j, i + 1, 2] * f
        c3 = diff[j, i, 3] * g + diff[j, i + 1, 3] * f
        a3A = edge[0, i] * g + edge[0, i + 1] * f
        b3A = edge[1, i] * g + edge[1, i + 1] * f
        # diffraction per unit wave amplitude: a3 Dw/Dt + b3 w with w = -s i omega zeta
        h = s * om * rate * c0 - 1j * s * om * c2                          # int h3
        hx = s * om * rate * c1 - 1j * s * om * c3                         # int xi h3
        hA = eA * (s * om * rate * a3A - 1j * s * om * b3A)
        u_over = _numpy_quotient(U, 1j * rate)
        out[0, j] = amp * (fk3 + h + u_over * hA)                          # eq. 3.17
        out[1, j] = -amp * (fk5 + hx + u_over * h + u_over * xi_a * hA)     # eq. 3.18
        out[2, j] = amp * fk1                                              # eq. 3.53


@kernel
def _friction(reynolds, two):
    """ITTC'57 C_F = 0.075 / (log10 Re - 2)^2 (resistance.ittc57_friction)."""
    return 0.075 / (math.log10(max(reynolds, _RE_MIN)) - 2.0) ** two


@kernel
def _wave_coefficient(consts, wave, U):
    """R_W / U^2 [kg/m] at |U| (wave_resistance.WaveResistanceTable.coefficient_kg_m)."""
    u = abs(U)
    n = int(consts[W_N])
    if n == 0:
        return 0.0
    if u <= consts[W_UMIN]:
        return wave[n - 1, 1] * u / consts[W_UMIN]
    t = consts[W_GL] / (u * u)
    if t <= wave[0, 0]:
        return wave[0, 1]
    i = min(bisect_right(wave[:, 0], n, t) - 1, n - 2)
    d = t - wave[i, 0]
    return ((wave[i, 2] * d + wave[i, 3]) * d + wave[i, 4]) * d + wave[i, 5]


@kernel
def _still_water_appendage(consts, U):
    """(R_SW, R_APP) [N] at speed U [m/s], signed (resistance.still_water_resistance_n,
    appendage_resistance_n)."""
    u = abs(U)
    cf = _friction(u * consts[R_LENGTH] / consts[R_NU], consts[TWO])
    sw = math.copysign(consts[R_HALF_RHO_S] * u * u * consts[R_FORM] * cf, U)
    cf = _friction(u * consts[R_CHORD] / consts[R_NU], consts[TWO])
    cda = 2.0 * cf * consts[R_APP_SHAPE]
    return sw, math.copysign(consts[R_HALF_RHO] * cda * u * u * consts[R_AREA], U)


@kernel
def calm_water_resistance(consts, wave, U):
    """R_SW + R_W + R_APP [N] at speed U [m/s], signed (resistance.calm_water_resistance_n)."""
    sw, app = _still_water_appendage(consts, U)
    return sw + _wave_coefficient(consts, wave, U) * U * abs(U) + app


@kernel
def added_resistance(consts, theodorsen, levers, we, U, b33, b35, b55, h, hd, q, qd):
    """Joosen's R_AW [N] (eq. 3.55) with harmonic amplitudes from the state, |x|^2 = x^2 +
    (x'/we)^2, and, when FOIL_TERMS, each foil's lift damping pi rho |C| U c s AR/(AR+2) at
    its lever arm."""
    if consts[FOIL_TERMS] != 0.0:
        u = abs(U)
        for i in range(levers.shape[0]):
            x, chord, span = levers[i, 0], levers[i, 2], levers[i, 3]
            c = 0.0
            if u > 1e-6:
                cabs = lift_deficiency_abs(theodorsen, we * chord / (2.0 * u))
                ar = span / chord
                c = math.pi * consts[RHO] * cabs * u * chord * span * ar / (ar + 2.0)
            b33 += c
            b35 -= c * x
            b55 += c * x * x
    heave2 = h * h + (hd / we) ** consts[TWO]
    pitch2 = q * q + (qd / we) ** consts[TWO]
    cross = h * q + hd * qd / (we * we)
    return 0.5 * we ** 3.0 / consts[G] * (b33 * heave2 + b55 * pitch2 + 2.0 * b35 * cross)


@kernel
def foil_sums(levers, values, y, accel, struts):
    """The foils' inputs summed for the hull: (m, m x, m x^2 of the locked foils' inertia, the
    force sums fz, my, fx, the locked foils as a bit mask, the number of free struts).

    ``values`` holds per foil its eight inputs (HullStepper.input_signals order); each free
    foil's strut goes into the next row of ``struts`` (hull._Strut order), and its force's
    moment at the pivot into my (HullStepper._strut).
    """
    h, hd, q, qd = y[2], y[3], y[4], y[5]
    hdd, qdd = accel[0], accel[1]
    m_tot, mx, mxx, fz, my, fx = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    mask, n = 0, 0
    for i in range(levers.shape[0]):
        o = 8 * i
        force_x, force_z, moment_y, m = values[o], values[o + 1], values[o + 2], values[o + 3]
        m_tot += m
        mx += m * levers[i, 0]
        mxx += m * levers[i, 0] * levers[i, 0]
        my += moment_y
        fx += force_x
        if m > 0.0:
            mask |= 1 << i
            fz += force_z
            continue
        x, d = levers[i, 0], levers[i, 1]
        sq, cq = math.sin(q), math.cos(q)
        z_p, z_pd = h - x * sq - d * cq, hd + (d * sq - x * cq) * qd
        z_pdd = hdd - x * (cq * qdd - sq * qd * qd) + d * (sq * qdd + cq * qd * qd)
        row = (x, d, values[o + 4], values[o + 5], force_z, values[o + 6],
               z_pdd + values[o + 7], z_p, z_pd)
        for c in range(9):
            struts[n, c] = row[c]
        n += 1
        # the strut's own moment is recomputed with the hull's motion inside the step
        my += force_z * (x * cq - d * sq)
    return m_tot, mx, mxx, fz, my, fx, mask, n


@kernel
def hold(consts, rows, theodorsen, levers, wave, diff, comp, edge, y, accel, values, joosen,
         out_phasors, struts):
    """One step's hold at the state ``y`` (the hull's first six states) and heave and pitch
    accelerations ``accel``.

    ``joosen``: the factor -cos(mu) of Joosen's added resistance (head seas), 0 for none. The
    phasors go into ``out_phasors`` (3, n_comp), the free struts into the rows of ``struts``.

    Returns (minv, stiffness, damping, (fz, my, fx), raw, c_res, mask, n_struts, clamped,
    (a33, b33, b35, b55)): the inverse mass matrix, C + K and B as hull_kernel's ``held``, the foil
    force sums, R_AW [N], the resistance coefficient R_SW + R_W + R_APP = c_res U |U|
    [kg/m], the locked foils' bit mask, the number of struts, whether omega_e left the table.
    """
    U = y[1]
    we = abs(consts[PEAK_KX] * U - consts[PEAK_SOM])
    r, clamped = radiation(consts, rows, we, U)
    m_tot, mx, mxx, fz, my, fx, mask, n = foil_sums(levers, values, y, accel, struts)
    m11 = consts[MASS] + r[0] + m_tot
    m12 = r[1] - mx
    m21 = r[2] - mx
    m22 = consts[INERTIA] + r[3] + mxx
    det = m11 * m22 - m12 * m21
    minv = (m22 / det, -m12 / det, -m21 / det, m11 / det)
    phasors(consts, diff, comp, edge, U, out_phasors)
    raw = 0.0
    if joosen != 0.0:
        raw = added_resistance(consts, theodorsen, levers, we, U, r[4], r[5], r[7], y[2],
                               y[3], y[4], y[5]) * joosen
    # C_F varies as 1/log^2(Re): holding it over one step changes R by far below 1e-6
    uc = U if abs(U) > 1e-3 else 1e-3
    sw, app = _still_water_appendage(consts, uc)
    c_res = (sw + app) / (uc * abs(uc)) + _wave_coefficient(consts, wave, U)
    stiffness = (consts[C33] + r[8], consts[C35] + r[9], consts[C35] + r[10],
                 consts[C55] + r[11])
    damping = (r[4], r[5], r[6], r[7])
    return minv, stiffness, damping, (fz, my, fx), raw, c_res, mask, n, clamped
