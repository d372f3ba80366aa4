"""Speed/mode controller: trades speed for power through the PTO damping (thesis 1.2.2, 5.2.4,
5.6.6).

Modes: ``propulsion`` locks the foils in heave (pure wave propulsion, no power); ``recovery``
frees them against the generator at its configured load; ``hybrid`` frees them and sets the PTO
damping by command, or, with a speed setpoint, by a PI speed-hold loop (a setpoint of 0 is
station keeping). More damping stiffens the foil-hull link, so the vessel goes faster and
recovers less (Fig. 5.13): the loop raises the damping when the vessel is too slow.

The loop acts on the surge speed low-passed over ``speed_filter_s`` (first order), because
the speed swings with every wave (in FLEUR's 0.06 m tank waves by a few hundredths of a m/s
about its mean): unfiltered, the proportional term would throw the damping from one end of the
generator's range to the other twice a wave period, and the mean speed would follow the
setpoint only loosely. Only the
speeds between those at the generator's minimum and maximum damping can be held; outside that
band the command rests at the nearer limit (conditional integration keeps the integral from
winding up there).

The controller also carries the helm: the rudder angle commanded (``rudder_angle_rad``, the
config's ``rudder.angle_deg`` or an autopilot's command), which the hull's rudder follows at its
rate limit (core/maneuvering.py). When a helm runs (core/helm.py, ``follow_helm``) the
controller takes its outputs as inputs: a finite ``helm.rudder_angle_rad`` is the rudder
command (NaN: the helm does not steer, and the controller's own command is in force again),
and a finite ``helm.speed_setpoint_m_s`` (station keeping by ``hold``) is the speed to hold,
in hybrid mode for as long as the helm asks it (the heave lock ramps as on any mode change);
NaN returns to the controller's own mode and command.

Mode changes are smooth: the heave lock ramps between 0 and 1 over ``transition_s`` and the
damping command is rate limited, so no force jumps into the foils' integration.
"""
from __future__ import annotations

import math
import operator
from dataclasses import dataclass

import numpy as np

from wavefoil_twin.core import control_kernel as ck
from wavefoil_twin.core.control_kernel import MAX_RUDDER_RAD, MODES
from wavefoil_twin.core.signals import CONTROL, HELM, HULL
from wavefoil_twin.core.stepper import load_kernel
from wavefoil_twin.errors import TwinConfigError, is_number

__all__ = ['MODES', 'ControlParams', 'ControlStepper', 'mode_code', 'mode_name',
           'validate_command']

# the signal names the step uses, looked up once
_SPEED = HULL.surge_speed_m_s
_MODE, _LOCK, _DAMPING, _SETPOINT, _RUDDER = (CONTROL.mode, CONTROL.heave_lock,
                                              CONTROL.pto_damping_n_s_m,
                                              CONTROL.speed_setpoint_m_s,
                                              CONTROL.rudder_angle_rad)


def mode_code(mode: str) -> float:
    """The float the ``control.mode`` signal carries for ``mode``: its index in MODES."""
    return float(MODES.index(mode))


def mode_name(code: float) -> str:
    """The mode a ``control.mode`` signal value stands for; ValueError for no mode's code."""
    index = int(code) if math.isfinite(code) else -1
    if index != code or not 0 <= index < len(MODES):
        raise ValueError(f'control.mode signal {code!r} is no mode code; codes: '
                         f'{dict(enumerate(MODES))}')
    return MODES[index]


@dataclass(frozen=True, kw_only=True)
class ControlParams:
    """Controller settings, SI units."""

    mode: str = 'propulsion'
    pto_damping_n_s_m: float | None = None       # hybrid-mode damping command (None: none)
    speed_setpoint_m_s: float | None = None      # hybrid-mode speed hold (None: none)
    min_damping_n_s_m: float = 0.0
    max_damping_n_s_m: float = 2000.0
    transition_s: float = 2.0
    damping_rate_n_s_m_per_s: float = 500.0
    speed_kp_n_s2_m2: float = 4000.0             # damping per speed error [N s/m per m/s]
    speed_ki_n_s_m3: float = 1500.0              # damping per integrated error [N s/m per m]
    speed_filter_s: float = 5.0                  # low-pass time constant of the measured speed
    rudder_angle_rad: float = 0.0                # commanded rudder angle, + turns to port
    follow_helm: bool = False                    # take the helm's rudder and speed (helm runs)

    def __post_init__(self) -> None:
        validate_command(mode=self.mode, pto_damping_n_s_m=self.pto_damping_n_s_m,
                         speed_setpoint_m_s=self.speed_setpoint_m_s,
                         rudder_angle_rad=self.rudder_angle_rad)
        if not 0.0 <= self.min_damping_n_s_m < self.max_damping_n_s_m:
            raise TwinConfigError('control damping range must satisfy 0 <= min < max, got '
                                  f'{self.min_damping_n_s_m!r}, {self.max_damping_n_s_m!r}')
        for key in ('transition_s', 'damping_rate_n_s_m_per_s', 'speed_filter_s'):
            if not getattr(self, key) > 0.0:
                raise TwinConfigError(f'control.{key} must be > 0, got {getattr(self, key)!r}')


def validate_command(*, mode: str | None = None, pto_damping_n_s_m: float | None = None,
                     speed_setpoint_m_s: float | None = None,
                     rudder_angle_rad: float | None = None) -> None:
    """Raise TwinConfigError naming the command, the value and what is allowed.

    None is no command; there is no in-band "no command" number (a negative value is an error).
    """
    if mode is not None and mode not in MODES:
        raise TwinConfigError(f'control.mode must be one of {MODES}, got {mode!r}')
    if pto_damping_n_s_m is not None and not (
            is_number(pto_damping_n_s_m, finite=True) and pto_damping_n_s_m >= 0.0):
        raise TwinConfigError(
            'control.pto_damping_n_s_m must be a finite number >= 0 N s/m (null or left out: '
            f'no damping command), got {pto_damping_n_s_m!r}')
    if speed_setpoint_m_s is not None and not (
            is_number(speed_setpoint_m_s, finite=True) and 0.0 <= speed_setpoint_m_s <= 20.0):
        raise TwinConfigError(
            'control.speed_setpoint_m_s must be in [0, 20] m/s (null or left out: no speed '
            f'hold), got {speed_setpoint_m_s!r}')
    if rudder_angle_rad is not None and not (
            is_number(rudder_angle_rad, finite=True) and abs(rudder_angle_rad) <= MAX_RUDDER_RAD):
        raise TwinConfigError(
            f'rudder angle command must be in [-90, 90] deg, got {rudder_angle_rad!r} rad')


def _none_as_nan(value: float | None) -> float:
    """A command for the state array: NaN for no command."""
    return math.nan if value is None else float(value)


def _nan_as_none(value: float) -> float | None:
    """A command from the state array: None for no command."""
    return None if value != value else float(value)


class ControlStepper:
    """Mode logic, heave-lock ramp and the speed-hold PI loop.

    The step is the compiled core/control_kernel.whole_step over the state array; ``command``
    writes it between steps. The commanded mode, damping command, speed setpoint and rudder
    angle, the heave lock and the damping read it. ``mode_timeline`` takes the mode changes a
    helm's speed hold makes from the kernel's event buffer, which step() and compiled_step()
    drain (control_kernel.EVENT_CAPACITY says why it never fills).
    """

    name = 'control'
    input_signals = (_SPEED,)
    output_signals = (_MODE, _LOCK, _DAMPING, _SETPOINT, _RUDDER)
    # NaN when absent: no damping command outside hybrid mode, no setpoint without a speed hold
    optional_signals = (CONTROL.pto_damping_n_s_m, CONTROL.speed_setpoint_m_s)

    def __init__(self, params: ControlParams):
        self.p = params
        if params.follow_helm:
            self.input_signals = ControlStepper.input_signals + (HELM.rudder_angle_rad,
                                                                  HELM.speed_setpoint_m_s)
        self._pick_inputs = operator.itemgetter(*self.input_signals)
        # control_kernel's layout; the speed filter takes the first speed (SPEED_STARTED 0)
        s = self._state = np.zeros(ck.STATE_SIZE)
        s[ck.MODE] = mode_code(params.mode)
        s[ck.LOCK] = 1.0 if params.mode == 'propulsion' else 0.0
        s[ck.DAMPING_COMMAND] = _none_as_nan(params.pto_damping_n_s_m)
        s[ck.SETPOINT] = _none_as_nan(params.speed_setpoint_m_s)
        s[ck.HELM_SPEED] = s[ck.HELM_RUDDER] = math.nan
        s[ck.RUDDER] = params.rudder_angle_rad
        s[ck.DAMPING] = (params.pto_damping_n_s_m if params.pto_damping_n_s_m is not None
                         else 0.5 * (params.min_damping_n_s_m + params.max_damping_n_s_m))
        constants = tuple(float(getattr(params, key)) for key in ck.CONSTANTS)
        self._events = np.zeros((ck.EVENT_CAPACITY, 2))
        self._args = (s, constants, self._events)
        self._inputs = np.zeros(len(self.input_signals))
        self._outputs = np.zeros(len(self.output_signals))
        self._timeline: list[tuple[float, str]] = [(0.0, self.mode)]
        load_kernel(ck.whole_step, self._args, len(self.input_signals),
                    len(self.output_signals))

    @property
    def mode_timeline(self) -> list[tuple[float, str]]:
        """(t [s], mode) from t = 0 on: each new commanded mode, and the mode in force each time
        a helm's speed hold starts or ends (hybrid while it lasts)."""
        self._drain_events()
        return self._timeline

    def _drain_events(self) -> None:
        """Move the kernel's mode change events, in order, to the end of the timeline."""
        s = self._state
        count = int(s[ck.EVENT_COUNT])
        if count:
            self._timeline.extend((t, MODES[int(code)])
                                  for t, code in self._events[:count].tolist())
            s[ck.EVENT_COUNT] = 0.0

    @property
    def mode(self) -> str:
        """The commanded mode (a helm's speed hold runs in hybrid mode whatever it is)."""
        return MODES[int(self._state[ck.MODE])]

    @property
    def damping_command(self) -> float | None:
        """The hybrid-mode damping command [N s/m]; None: none."""
        return _nan_as_none(self._state[ck.DAMPING_COMMAND])

    @property
    def speed_setpoint(self) -> float | None:
        """The commanded speed to hold [m/s]; None: none."""
        return _nan_as_none(self._state[ck.SETPOINT])

    @property
    def rudder(self) -> float:
        """The commanded rudder angle [rad] (a helm's command overrides it while it steers)."""
        return float(self._state[ck.RUDDER])

    @property
    def lock(self) -> float:
        """The heave lock, 0 (free) to 1 (locked)."""
        return float(self._state[ck.LOCK])

    @property
    def damping(self) -> float:
        """The damping [N s/m] hybrid mode commands, rate limited."""
        return float(self._state[ck.DAMPING])

    @property
    def _integral(self) -> float:
        """The speed hold's integral term [N s/m]."""
        return float(self._state[ck.INTEGRAL])

    @property
    def _t(self) -> float:
        """The end time of the last step [s], when a command takes effect."""
        return float(self._state[ck.TIME])

    def command(self, mode: str | None = None, speed_setpoint_m_s: float | None = None,
                pto_damping_n_s_m: float | None = None,
                rudder_angle_rad: float | None = None) -> None:
        """Take an autopilot or mission command; invalid ones raise and change nothing."""
        validate_command(mode=mode, pto_damping_n_s_m=pto_damping_n_s_m,
                         speed_setpoint_m_s=speed_setpoint_m_s, rudder_angle_rad=rudder_angle_rad)
        s = self._state
        if rudder_angle_rad is not None:
            s[ck.RUDDER] = float(rudder_angle_rad)
        if mode is not None and mode != self.mode:
            s[ck.MODE] = mode_code(mode)
            self.mode_timeline.append((self._t, mode))      # after the drained events
        if pto_damping_n_s_m is not None:
            s[ck.DAMPING_COMMAND] = float(pto_damping_n_s_m)
            s[ck.SETPOINT] = math.nan
        if speed_setpoint_m_s is not None:
            # an autopilot may repeat its setpoint every cycle: only a new value restarts the
            # integral (the filtered speed always runs on)
            if float(speed_setpoint_m_s) != self.speed_setpoint:
                s[ck.INTEGRAL] = 0.0
            s[ck.SETPOINT] = float(speed_setpoint_m_s)

    def compiled_step(self) -> tuple[str, tuple]:
        """``('control', args)`` for control_kernel.whole_step (core/stepper.py), the event
        buffer drained for the run of compiled steps to come."""
        self._drain_events()
        return 'control', self._args

    def initial_outputs(self) -> dict[str, float]:
        """The outputs of the configured mode and commands, before the first step."""
        ck.write_outputs(self._state, self._outputs)
        return self._output_dict()

    def step(self, t_s, dt_s, inputs):
        """Advance from ``t_s`` to ``t_s + dt_s`` [s] with ``inputs`` held: whole_step."""
        if self.p.follow_helm:
            return self._step_following_helm(t_s, dt_s, inputs)
        self._inputs[0] = inputs[_SPEED]
        ck.whole_step(t_s, dt_s, self._inputs, self._outputs, self._args)
        return self._output_dict()

    def _step_following_helm(self, t_s, dt_s, inputs):
        """The compiled step with the helm's commands, its mode change event drained."""
        self._inputs[:] = self._pick_inputs(inputs)
        ck.whole_step(t_s, dt_s, self._inputs, self._outputs, self._args)
        if self._state[ck.EVENT_COUNT]:
            self._drain_events()
        return self._output_dict()

    def _output_dict(self) -> dict[str, float]:
        """The outputs array as the output signals' dict (a display: cheaper than a zip)."""
        mode, lock, damping, setpoint, rudder = self._outputs.tolist()
        return {_MODE: mode, _LOCK: lock, _DAMPING: damping, _SETPOINT: setpoint,
                _RUDDER: rudder}
