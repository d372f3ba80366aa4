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
from dataclasses import dataclass

from wavefoil_twin.core.signals import CONTROL, HELM, HULL
from wavefoil_twin.errors import TwinConfigError, is_number

MODES = ('propulsion', 'recovery', 'hybrid')
MAX_RUDDER_RAD = 0.5 * math.pi     # what a command may ask; the rudder's own limit clips it
__all__ = ['MODES', 'ControlParams', 'ControlStepper', 'mode_code', 'mode_name',
           'validate_command']


# the signal names and mode codes the step uses, looked up once
_MODE, _LOCK, _DAMPING, _SETPOINT, _RUDDER = (CONTROL.mode, CONTROL.heave_lock,
                                              CONTROL.pto_damping_n_s_m,
                                              CONTROL.speed_setpoint_m_s,
                                              CONTROL.rudder_angle_rad)
_SPEED = HULL.surge_speed_m_s


def mode_code(mode: str) -> float:
    """The float the ``control.mode`` signal carries for ``mode``: its index in MODES."""
    return float(MODES.index(mode))


_MODE_CODES = {mode: mode_code(mode) for mode in MODES}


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


class ControlStepper:
    """Mode logic, heave-lock ramp and the speed-hold PI loop."""

    name = 'control'
    input_signals = (HULL.surge_speed_m_s,)
    output_signals = (CONTROL.mode, CONTROL.heave_lock, CONTROL.pto_damping_n_s_m,
                      CONTROL.speed_setpoint_m_s, CONTROL.rudder_angle_rad)
    # NaN when absent: no damping command outside hybrid mode, no setpoint without a speed hold
    optional_signals = (CONTROL.pto_damping_n_s_m, CONTROL.speed_setpoint_m_s)

    def __init__(self, params: ControlParams):
        self.p = params
        self.mode = params.mode
        self.damping_command = params.pto_damping_n_s_m
        self.speed_setpoint = params.speed_setpoint_m_s
        self.rudder = params.rudder_angle_rad
        self._helm_speed: float | None = None       # the helm's speed setpoint in force
        self._helm_rudder: float | None = None      # the helm's rudder command in force
        if params.follow_helm:
            self.input_signals = ControlStepper.input_signals + (HELM.rudder_angle_rad,
                                                                  HELM.speed_setpoint_m_s)
        self.lock = 1.0 if params.mode == 'propulsion' else 0.0
        self.damping = self._initial_damping()
        self._integral = 0.0
        self._speed: float | None = None            # filtered speed; None: take the next one
        self.mode_timeline: list[tuple[float, str]] = [(0.0, self.mode)]
        self._t = 0.0

    def _initial_damping(self) -> float:
        if self.damping_command is not None:
            return self.damping_command
        return 0.5 * (self.p.min_damping_n_s_m + self.p.max_damping_n_s_m)

    def command(self, mode: str | None = None, speed_setpoint_m_s: float | None = None,
                pto_damping_n_s_m: float | None = None,
                rudder_angle_rad: float | None = None) -> None:
        """Take an autopilot or mission command; invalid ones raise and change nothing."""
        validate_command(mode=mode, pto_damping_n_s_m=pto_damping_n_s_m,
                         speed_setpoint_m_s=speed_setpoint_m_s, rudder_angle_rad=rudder_angle_rad)
        if rudder_angle_rad is not None:
            self.rudder = float(rudder_angle_rad)
        if mode is not None and mode != self.mode:
            self.mode = mode
            self.mode_timeline.append((self._t, mode))
        if pto_damping_n_s_m is not None:
            self.damping_command = float(pto_damping_n_s_m)
            self.speed_setpoint = None
        if speed_setpoint_m_s is not None:
            # an autopilot may repeat its setpoint every cycle: only a new value restarts the
            # integral (the filtered speed always runs on, see step)
            if float(speed_setpoint_m_s) != self.speed_setpoint:
                self._integral = 0.0
            self.speed_setpoint = float(speed_setpoint_m_s)

    @property
    def _mode(self) -> str:
        """The mode in force: hybrid while the helm asks a speed, else the commanded one."""
        return 'hybrid' if self._helm_speed is not None else self.mode

    @property
    def _setpoint(self) -> float | None:
        return self._helm_speed if self._helm_speed is not None else self.speed_setpoint

    def _outputs(self, mode: str | None = None) -> dict[str, float]:
        """The output signals; ``mode``: the mode in force when the caller has it."""
        if mode is None:
            mode = self._mode
        hybrid = mode == 'hybrid'
        setpoint = self._setpoint
        return {_MODE: _MODE_CODES[mode],
                _LOCK: self.lock,
                _DAMPING: self.damping if hybrid else math.nan,
                _SETPOINT: setpoint if hybrid and setpoint is not None else math.nan,
                _RUDDER: self.rudder if self._helm_rudder is None else self._helm_rudder}

    def initial_outputs(self) -> dict[str, float]:
        return self._outputs()

    def _follow_helm(self, inputs) -> None:
        """Take the helm's rudder and speed setpoint of the last step (module docstring)."""
        rudder = inputs[HELM.rudder_angle_rad]
        self._helm_rudder = (min(max(rudder, -MAX_RUDDER_RAD), MAX_RUDDER_RAD)
                             if rudder == rudder else None)
        speed = inputs[HELM.speed_setpoint_m_s]
        helm_speed = max(speed, 0.0) if speed == speed else None
        if (helm_speed is None) != (self._helm_speed is None):
            self._integral = 0.0            # a new speed hold starts its integral afresh
            before = self._mode
            self._helm_speed = helm_speed
            if self._mode != before:
                self.mode_timeline.append((self._t, self._mode))
        self._helm_speed = helm_speed

    def step(self, t_s, dt_s, inputs):
        p = self.p
        self._t = t_s + dt_s
        if p.follow_helm:
            self._follow_helm(inputs)
        mode = self._mode
        target_lock = 1.0 if mode == 'propulsion' else 0.0
        ramp = dt_s / p.transition_s
        self.lock = min(max(target_lock, self.lock - ramp), self.lock + ramp)
        # the speed filter runs in every mode, so a speed hold starts from the mean speed
        # (backward Euler: stable for any dt)
        speed = inputs[_SPEED]
        if self._speed is None:
            self._speed = speed
        self._speed += (speed - self._speed) * dt_s / (p.speed_filter_s + dt_s)
        if mode == 'hybrid':
            target = self._damping_target(dt_s)
            rate = p.damping_rate_n_s_m_per_s * dt_s
            self.damping = min(max(target, self.damping - rate), self.damping + rate)
        return self._outputs(mode)

    def _damping_target(self, dt_s: float) -> float:
        p = self.p
        lo, hi = p.min_damping_n_s_m, p.max_damping_n_s_m
        setpoint = self._setpoint
        if setpoint is None:
            return min(max(self.damping_command if self.damping_command is not None
                           else self.damping, lo), hi)
        error = setpoint - self._speed
        proposal = self._integral + p.speed_ki_n_s_m3 * error * dt_s
        # conditional integration: stop winding up against a damping limit
        unclipped = lo + p.speed_kp_n_s2_m2 * error + proposal
        if lo <= unclipped <= hi:
            self._integral = proposal
        return min(max(lo + p.speed_kp_n_s2_m2 * error + self._integral, lo), hi)
