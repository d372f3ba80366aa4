"""Permanent-magnet tubular linear generator (PMTLG) power take-off (thesis section 3.3.1).

Each foil ('fwd', 'aft') heaves relative to the hull by ``h_e`` (relative heave, positive up,
solved by the foil stepper, eq. 3.59). The generator between them is modelled as three
independent R-L phase circuits driven by a position-commutated EMF:

- EMF per phase (eq. 3.65): ``e_p = e_c * dh_e/dt * cos(2 pi h_e / w_p - delta_p)`` with
  ``delta_p = 0, 2 pi/3, 4 pi/3`` for phases U, V, W; ``w_p`` is one electrical cycle.
- Phase circuit (eq. 3.66): ``L_i di_p/dt = e_p - (R_i + R_L) i_p``; terminal voltage
  ``V_p = R_L i_p``; load power ``P = sum V_p^2 / R_L`` (eq. 3.67).
- Generator force on the foil, current form: ``F = -sum(k_p i_p) / eta_g`` with
  ``k_p = e_c cos(2 pi h_e / w_p - delta_p)``, so that the mechanical power taken from the foil,
  ``-F dh_e/dt = sum(e_p i_p) / eta_g``, equals the electrical power (load + winding + magnetic
  storage) divided by the generator efficiency. Eq. 3.68, ``F = P / (dh_e/dt eta_g)``, leaves the
  winding loss out of the force and divides by a velocity that crosses zero twice a cycle; the
  current form is equivalent to it for ``R_i = 0, L_i = 0`` and well defined everywhere.

Sign convention: ``force_n`` is the force the generator exerts on the foil along +h_e; it opposes
``dh_e/dt`` (the hull feels the reaction, which the foil stepper applies).

Resistive limit. Because ``sum_p cos^2(theta - delta_p) = 3/2`` exactly for three balanced
phases, with ``L_i = 0`` the generator is a pure linear damper, independent of ``h_e``::

    c_pto = 3 e_c^2 / (2 eta_g (R_i + R_L))      [N s/m]

This is eq. 3.69's damping term, ``(e_c cos(2 pi h_e / w_p - delta_e))^2 / (eta_g R_L)``, summed
over the three phases (which removes its dependence on ``h_e``) and with ``R_i`` added. The foil
stepper integrates its heave ODE with ``c_f + c_pto`` in the damping term, treated implicitly
(DESIGN: stiff terms cross subsystem boundaries as coefficients, not lagged forces), so this
stepper publishes ``damping_n_s_m = c_f + c_pto`` every step. ``force_n`` is the generator's
own force (diagnostics, recorder); the foil must not apply it on top of the damping
coefficient. The two differ only by the inductive lag: to first order in
``tau = L_i / (R_i + R_L)``,
``F = -c_pto (dh_e/dt - tau d2h_e/dt2)``, an apparent mass of ``-c_pto tau`` (about -0.14 kg with
the defaults), negligible against the foil's mass.

Damping control. The power electronics realise a commanded damping ``c_cmd`` as the load
resistance ``R_L = 3 e_c^2 / (2 eta_g c_cmd) - R_i`` limited to ``[R_L_min, R_L_max]``. The
achievable range is ``c_min = 3 e_c^2 / (2 eta_g (R_i + R_L_max))`` to
``c_max = 3 e_c^2 / (2 eta_g (R_i + R_L_min))`` (c_max is bounded by the winding resistance even
at a short circuit). A command outside the range (including zero, negative or infinite) is
clipped to the nearest limit and the step is counted in ``damping_clipped``. A command of NaN
means "no command": the configured ``load_resistance_ohm`` is used (recovery mode; tank load
0.47 ohm, section 4.6.1).

Energy ledger (all cumulative from t = 0, integrated with the same RK4 substeps as the
currents): mechanical work done on the generator ``W_mech = int -F dh_e/dt dt``, load energy
``E_load = int sum R_L i^2 dt``, winding loss ``E_cu = int sum R_i i^2 dt``, conversion loss
``E_conv = (1/eta_g - 1) int sum e_p i_p dt``, magnetic energy ``E_mag = 1/2 L_i sum i^2``, and
separately the friction loss ``E_fric = int c_f (dh_e/dt)^2 dt`` (the foil applies ``c_f``; the
PTO books it). Continuous-time identity: ``W_mech = E_load + E_cu + E_conv + E_mag``.

Integration. Inputs (relative heave, rate and acceleration at t(n-1)) are held over the macro
step and the kinematics are extrapolated inside it, ``h(tau) = h + v tau + a tau^2 / 2``,
``v(tau) = v + a tau``, so a step depends only on its inputs. The three currents and the ledger
advance with fixed-step RK4. ``substeps`` is the minimum count; it is raised so that
``dt_sub (R_i + R_L) / L_i <= 2`` (RK4 is stable to 2.785 and the R-L transient still shrinks by
3x per substep) and so that the electrical angle advances at most 0.5 rad per substep (capped
at 1000 substeps per macro step for that accuracy criterion only). The count depends only on the
inputs and the parameters, so engine and node graph stay bit-identical. ``inductance_h = 0`` is
allowed and means the resistive limit: the currents are algebraic, ``i_p = e_p / (R_i + R_L)``,
and only the ledger is integrated.
"""
from __future__ import annotations

import math
import operator
from collections.abc import Mapping
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from wavefoil_twin.core import pto_kernel
from wavefoil_twin.core.signals import CONTROL
from wavefoil_twin.core.stepper import check_finite, load_kernel
from wavefoil_twin.errors import TwinConfigError

FOIL_IDS = ('fwd', 'aft')
PHASES = ('u', 'v', 'w')
PHASE_OFFSETS_RAD = (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)

_OUTPUT_QUANTITIES = (
    'damping_n_s_m', 'generator_damping_n_s_m', 'load_resistance_ohm', 'force_n', 'power_w',
    'current_u_a', 'current_v_a', 'current_w_a', 'voltage_u_v', 'voltage_v_v', 'voltage_w_v',
    'emf_u_v', 'emf_v_v', 'emf_w_v', 'energy_j', 'mechanical_work_j', 'copper_loss_j',
    'conversion_loss_j', 'friction_loss_j', 'magnetic_energy_j', 'damping_clipped',
)



@dataclass(frozen=True, kw_only=True)
class PtoParams:
    """PMTLG and power-electronics parameters, SI units (one set per foil).

    The thesis gives only the load (0.47 ohm per phase) and the friction damping (100 N s/m); the
    tank devices were Servotube STA1108 tubular linear motors (11 mm thrust rod), used as
    generators. The other defaults are plausible values for a motor of that size, not datasheet
    values; ``emf_constant_v_s_per_m`` and ``generator_efficiency`` are the two to calibrate
    against a measured power.

    Parameters
    ----------
    emf_constant_v_s_per_m : float
        e_c, phase EMF amplitude per unit relative heave rate in V/(m/s), > 0. Default 15.12: the
        low end of a small tubular motor's back-EMF constant (force constant 1.5 e_c = 23 N per
        peak ampere). With generator_efficiency 0.4 and the default resistances it gives
        c_pto = 247 N s/m at 0.47 ohm, within a small factor of the 100 N s/m friction that the
        thesis found changed the tank response considerably (section 4.6.3), which a much larger
        e_c would contradict. Chosen, with generator_efficiency, so that the restrained mean
        power is of the order of thesis 5.1's (4 W at 0.3 m, 0.8 Hz) while c_pto, and so the
        damping range of the speed controller, spans the speed-power trade-off of Fig. 5.13.
    pole_width_m : float
        w_p, length of one electrical cycle of the magnet rod in m, > 0. Default 0.03: a few cm,
        the order of a pole-pair pitch for an 11 mm rod; it sets the EMF's commutation frequency
        but not the mean damping (the three-phase sum of cos^2 is constant).
    internal_resistance_ohm : float
        R_i, winding resistance per phase in ohm, >= 0. Default 3.0: a few ohm for a small forcer
        wound for a 48-72 V drive; against the 0.47 ohm load only 14 % of the electrical power
        reaches the load, in line with the thesis' remark that the device is an inefficient
        generator.
    inductance_h : float
        L_i, inductance per phase in H, >= 0 (0 = resistive limit). Default 2e-3: order of a mH;
        L/(R_i + R_L) = 0.58 ms, far below the wave period (~1.25 s) and the electrical period
        (w_p / |dh_e/dt| ~ 20 ms at 1.5 m/s).
    load_resistance_ohm : float
        R_L used when no damping is commanded, ohm, in [min, max]. Default 0.47 (thesis 4.6.1).
    generator_efficiency : float
        eta_g in (0, 1]: electromagnetic power / mechanical power (eddy, hysteresis and other
        losses not in R_i). Default 0.4: a linear servo drive run backwards as a generator,
        which the thesis calls inefficient (4.6.1); with the winding loss the load receives
        0.4 * 0.135 = 5.4 % of the mechanical work at 0.47 ohm. Calibrated with e_c (above).
    friction_damping_n_s_m : float
        c_f, mechanical friction damping in N s/m, >= 0. Default 100 (thesis 4.6.3, 5.1).
    min_load_resistance_ohm, max_load_resistance_ohm : float
        Limits of the load the power electronics can present, ohm, 0 < min <= max < inf.
        Defaults 0.1 (wiring and switch resistance) and 20 (above it the damping gain is small
        and the R-L circuit gets stiff); with the other defaults the achievable generator
        damping is 37.3-276.5 N s/m.
    """

    emf_constant_v_s_per_m: float = 15.12
    pole_width_m: float = 0.03
    internal_resistance_ohm: float = 3.0
    inductance_h: float = 2.0e-3
    load_resistance_ohm: float = 0.47
    generator_efficiency: float = 0.4
    friction_damping_n_s_m: float = 100.0
    min_load_resistance_ohm: float = 0.1
    max_load_resistance_ohm: float = 20.0

    def __post_init__(self) -> None:
        _require('pto.emf_constant_v_s_per_m', self.emf_constant_v_s_per_m, 0.0, False, '> 0')
        _require('pto.pole_width_m', self.pole_width_m, 0.0, False, '> 0')
        _require('pto.internal_resistance_ohm', self.internal_resistance_ohm, 0.0, True, '>= 0')
        _require('pto.inductance_h', self.inductance_h, 0.0, True, '>= 0')
        _require('pto.load_resistance_ohm', self.load_resistance_ohm, 0.0, False, '> 0')
        _require('pto.friction_damping_n_s_m', self.friction_damping_n_s_m, 0.0, True, '>= 0')
        _require('pto.min_load_resistance_ohm', self.min_load_resistance_ohm, 0.0, False, '> 0')
        _require('pto.max_load_resistance_ohm', self.max_load_resistance_ohm, 0.0, False, '> 0')
        eta = self.generator_efficiency
        if not (isinstance(eta, (int, float)) and 0.0 < eta <= 1.0):
            raise TwinConfigError(f'pto.generator_efficiency must be in (0, 1], got {eta!r}')
        r_min, r_max = self.min_load_resistance_ohm, self.max_load_resistance_ohm
        if r_min > r_max:
            raise TwinConfigError(
                f'pto.min_load_resistance_ohm must be <= pto.max_load_resistance_ohm '
                f'({r_max!r}), got {r_min!r}')
        if not r_min <= self.load_resistance_ohm <= r_max:
            raise TwinConfigError(
                f'pto.load_resistance_ohm must be in [{r_min!r}, {r_max!r}] '
                f'(pto.min/max_load_resistance_ohm), got {self.load_resistance_ohm!r}')


def _require(key: str, value: object, bound: float, inclusive: bool, text: str) -> None:
    """Raise TwinConfigError unless ``value`` is a finite real number above ``bound``."""
    ok = (isinstance(value, (int, float)) and not isinstance(value, bool)
          and math.isfinite(value) and (value >= bound if inclusive else value > bound))
    if not ok:
        raise TwinConfigError(f'{key} must be finite and {text}, got {value!r}')


def equivalent_damping_n_s_m(params: PtoParams, load_resistance_ohm: float) -> float:
    """Generator damping in the resistive limit, ``3 e_c^2 / (2 eta_g (R_i + R_L))`` [N s/m].

    Parameters
    ----------
    params : PtoParams
        Generator parameters.
    load_resistance_ohm : float
        Load resistance per phase in ohm, > 0 (``math.inf`` gives 0: open circuit).
    """
    if not load_resistance_ohm > 0.0:
        raise TwinConfigError(f'load_resistance_ohm must be > 0, got {load_resistance_ohm!r}')
    p = params
    return 1.5 * p.emf_constant_v_s_per_m ** 2 / (
        p.generator_efficiency * (p.internal_resistance_ohm + load_resistance_ohm))


def damping_range_n_s_m(params: PtoParams) -> tuple[float, float]:
    """Achievable generator damping ``(c_min, c_max)`` in N s/m for the load limits."""
    return (equivalent_damping_n_s_m(params, params.max_load_resistance_ohm),
            equivalent_damping_n_s_m(params, params.min_load_resistance_ohm))


def _realise_damping(params: PtoParams, damping_n_s_m: float) -> tuple[float, bool]:
    """Load resistance realising ``damping_n_s_m`` and whether the command had to be clipped."""
    p = params
    if math.isnan(damping_n_s_m):
        return p.load_resistance_ohm, False
    r_min, r_max = p.min_load_resistance_ohm, p.max_load_resistance_ohm
    if damping_n_s_m <= 0.0:
        return r_max, True
    raw = 1.5 * p.emf_constant_v_s_per_m ** 2 / (
        p.generator_efficiency * damping_n_s_m) - p.internal_resistance_ohm
    if raw < r_min:
        return r_min, True
    if raw > r_max:
        return r_max, True
    return raw, False


def load_for_damping_ohm(params: PtoParams, damping_n_s_m: float) -> float:
    """Load resistance [ohm] the power electronics set for a commanded generator damping.

    ``R_L = 3 e_c^2 / (2 eta_g c) - R_i`` clipped to ``[min_load_resistance_ohm,
    max_load_resistance_ohm]``; zero, negative and too-small commands give the maximum load,
    too-large (or infinite) ones the minimum. NaN means no command: the configured load.

    Parameters
    ----------
    params : PtoParams
        Generator parameters.
    damping_n_s_m : float
        Commanded generator damping c_pto in N s/m (friction not included).
    """
    return _realise_damping(params, damping_n_s_m)[0]


class PtoSetting(NamedTuple):
    """How the generator realises a damping command, in the resistive limit (module doc)."""

    load_resistance_ohm: float        # R_L the power electronics set
    generator_damping_n_s_m: float    # c_pto = 3 e_c^2 / (2 eta_g (R_i + R_L))
    damping_n_s_m: float              # c_f + c_pto, what the foil's heave feels
    load_share: float                 # eta_g R_L / (R_i + R_L): load power / generator work
    clipped: bool                     # the command was outside the achievable range

    def load_power_w(self, damper_power_w: float) -> float:
        """Load power [W] of a mean power ``damper_power_w`` [W] absorbed by the whole damping.

        The damping c_f + c_pto divides the work in proportion to its parts; of the generator's
        part, the load receives ``load_share`` (the rest is winding loss R_i i^2 and the
        conversion loss (1/eta_g - 1) sum e_p i_p).
        """
        return damper_power_w * self.generator_damping_n_s_m / self.damping_n_s_m \
            * self.load_share


def pto_setting(params: PtoParams, damping_n_s_m: float) -> PtoSetting:
    """The generator's load, damping and load share for a commanded generator damping.

    Parameters
    ----------
    params : PtoParams
        Generator parameters.
    damping_n_s_m : float
        Commanded generator damping c_pto in N s/m (friction not included); clipped to the
        achievable range as ``load_for_damping_ohm`` does. NaN means no command: the configured
        load resistance.

    Returns
    -------
    PtoSetting
        Load resistance, generator and total damping, load share and whether it was clipped.
    """
    r_load, clipped = _realise_damping(params, damping_n_s_m)
    c_gen = equivalent_damping_n_s_m(params, r_load)
    share = params.generator_efficiency * r_load / (r_load + params.internal_resistance_ohm)
    return PtoSetting(r_load, c_gen, params.friction_damping_n_s_m + c_gen, share, clipped)


class PtoStepper:
    """Three-phase PMTLG between one foil and the hull, as a core stepper (see module doc).

    Parameters
    ----------
    foil_id : str
        'fwd' or 'aft'.
    params : PtoParams
        Generator parameters.
    substeps : int
        Minimum number of RK4 substeps per macro step, >= 1 (raised automatically for
        stability and to resolve the electrical angle).
    """

    def __init__(self, foil_id: str, params: PtoParams, *, substeps: int = 4):
        if foil_id not in FOIL_IDS:
            raise TwinConfigError(f'pto foil_id must be one of {FOIL_IDS}, got {foil_id!r}')
        if not isinstance(params, PtoParams):
            raise TwinConfigError(f'pto params must be PtoParams, got {type(params).__name__}')
        if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
            raise TwinConfigError(f'pto.substeps must be an int >= 1, got {substeps!r}')
        self.foil_id = foil_id
        self.params = params
        self.substeps = substeps
        self.name = f'pto.{foil_id}'
        foil = f'foil.{foil_id}'
        self._in_h = f'{foil}.relative_heave_m'
        self._in_v = f'{foil}.relative_heave_rate_m_s'
        self._in_a = f'{foil}.relative_heave_accel_m_s2'
        self._in_cmd = CONTROL.pto_damping_n_s_m
        self.input_signals = (self._in_h, self._in_v, self._in_a, self._in_cmd)
        self._prefix = f'pto.{foil_id}.'
        self.output_signals = tuple(self._prefix + q for q in _OUTPUT_QUANTITIES)
        self._pick_inputs = operator.itemgetter(*self.input_signals)
        self._template = dict.fromkeys(self.output_signals, 0.0)   # the outputs' dict, copied
        p = self.params
        self._generator = tuple(float(x) for x in (
            2.0 * math.pi / p.pole_width_m, p.emf_constant_v_s_per_m, p.internal_resistance_ohm,
            p.inductance_h, p.generator_efficiency, p.friction_damping_n_s_m,
            1.0 / p.generator_efficiency - 1.0, 1.5 * p.emf_constant_v_s_per_m ** 2,
            p.load_resistance_ohm, p.min_load_resistance_ohm, p.max_load_resistance_ohm,
            p.pole_width_m))
        # currents, ledger, counts and the at-rest hold: pto_kernel.STATE_SIZE's layout
        self._state = np.zeros(pto_kernel.STATE_SIZE)
        self._held = np.zeros(len(self.output_signals))
        self._args = (self._state, self._held, self._generator, substeps)
        self._inputs = np.zeros(len(self.input_signals))
        self._outputs = np.zeros(len(self.output_signals))
        load_kernel(pto_kernel.whole_step, self._args, len(self.input_signals),
                    len(self.output_signals))

    @property
    def substeps_used(self) -> int:
        """Diagnostics: the RK4 substeps of the last macro step (0 for a foil held at rest)."""
        return int(self._state[pto_kernel.SUBSTEPS_USED])

    def compiled_step(self) -> tuple[str, tuple]:
        """``('pto', args)`` for pto_kernel.whole_step (core/stepper.py): every step compiles."""
        return 'pto', self._args

    def initial_outputs(self) -> dict[str, float]:
        """All zeros except damping and load resistance at the configured load."""
        p = self.params
        c_gen = equivalent_damping_n_s_m(p, p.load_resistance_ohm)
        out = {name: 0.0 for name in self.output_signals}
        out[self._prefix + 'damping_n_s_m'] = p.friction_damping_n_s_m + c_gen
        out[self._prefix + 'generator_damping_n_s_m'] = c_gen
        out[self._prefix + 'load_resistance_ohm'] = p.load_resistance_ohm
        return out

    def step(self, t_s: float, dt_s: float, inputs: Mapping[str, float]) -> dict[str, float]:
        """Advance from ``t_s`` to ``t_s + dt_s`` [s] with ``inputs`` (step n-1 outputs) held.

        All of it is the compiled pto_kernel.whole_step. Raises TwinConfigError for a bad step
        and IntegrationError for non-finite kinematics (the engine's fused loop, which checks
        the outputs instead, can only meet those after a non-finite output it reports).
        """
        values = self._pick_inputs(inputs)
        if not (dt_s > 0.0 and math.isfinite(dt_s)
                and math.isfinite(values[0] + values[1] + values[2])):
            self._reject(t_s, dt_s, values)
        self._inputs[:] = values
        pto_kernel.whole_step(t_s, dt_s, self._inputs, self._outputs, self._args)
        out = self._template.copy()
        out.update(zip(self.output_signals, self._outputs.tolist()))
        return out

    def _reject(self, t_s: float, dt_s: float, values: tuple) -> None:
        """Raise TwinConfigError for a bad step, IntegrationError for non-finite kinematics."""
        if not (dt_s > 0.0 and math.isfinite(dt_s)):
            raise TwinConfigError(f'{self.name}: dt_s must be finite and > 0, got {dt_s!r}')
        check_finite(self.name, t_s, dict(zip(self.input_signals[:3], map(float, values))))
