"""Compiled macro step of the speed/mode controller (core/control.py), one call per macro step.

``whole_step`` is all of ``ControlStepper.step``: the helm's commands when the controller
follows one, the heave-lock ramp, the speed filter, the hybrid damping target (PI speed hold
with conditional integration, or the damping command) behind the damping's rate limit, and the
outputs (core/control.py's module doc). Commands from missions and nodes
(``ControlStepper.command``) write the state array between steps; a helm's speed hold starting
or ending changes the mode in force within a step, which records the change in an event buffer
that ControlStepper drains into its ``mode_timeline``. ``_lower`` and ``_upper`` are Python's
``min`` and ``max`` of two floats (the first argument unless the second compares smaller or
larger), so a step called from Python and one in the engine's compiled loop give the same
doubles, -0.0 and NaN included. Cached on disk (core/jit_kernel.py).
"""
from __future__ import annotations

import math

from wavefoil_twin.core.jit_kernel import kernel

MODES = ('propulsion', 'recovery', 'hybrid')
# the ``control.mode`` signal carries a mode as its index in MODES
PROPULSION = float(MODES.index('propulsion'))
HYBRID = float(MODES.index('hybrid'))
MAX_RUDDER_RAD = 0.5 * math.pi     # what a command may ask; the rudder's own limit clips it

# ``state``, the controller's float64 state array, by index: the commanded mode's code; the
# heave lock (0 free, 1 locked); the damping hybrid mode commands [N s/m]; the speed hold's
# integral [N s/m]; the filtered surge speed [m/s] and 1.0 once it has taken a speed; the
# damping command, the speed setpoint [m/s], the helm's speed setpoint [m/s] and rudder
# command [rad] (NaN: none); the commanded rudder angle [rad]; the end time of the last step [s];
# the number of mode changes in ``events`` not yet drained
(MODE, LOCK, DAMPING, INTEGRAL, SPEED, SPEED_STARTED, DAMPING_COMMAND, SETPOINT, HELM_SPEED,
 HELM_RUDDER, RUDDER, TIME, EVENT_COUNT) = range(13)
STATE_SIZE = 13
# ``events``, float64 (EVENT_CAPACITY, 2): per change of the mode in force, the end time [s] of
# its step and the new mode's code. The mode in force changes only when a helm's speed hold
# starts or ends, at most once a step; ControlStepper drains the buffer after every Python step
# and in compiled_step(), which the engine calls before each run of at most
# sim/fused.CHUNK_STEPS (500) compiled steps, so CHUNK_STEPS + 1 events hold a run's with one
# to spare (tests/test_control_kernel.py checks it against CHUNK_STEPS). Not imported from
# sim/fused.py: that imports core/macro_kernel.py, which imports this module.
EVENT_CAPACITY = 501
# ``constants``, by index (ControlStepper packs them from ControlParams, SI units): the lock
# ramp's transition time, the damping rate limit, the speed hold's kp and ki, the speed filter's
# time constant, the damping range, and 1.0 when the controller follows a helm
CONSTANTS = ('transition_s', 'damping_rate_n_s_m_per_s', 'speed_kp_n_s2_m2', 'speed_ki_n_s_m3',
             'speed_filter_s', 'min_damping_n_s_m', 'max_damping_n_s_m', 'follow_helm')


@kernel
def _lower(a, b):
    """Python's ``min(a, b)`` of two floats."""
    return b if b < a else a


@kernel
def _upper(a, b):
    """Python's ``max(a, b)`` of two floats."""
    return b if b > a else a


@kernel
def mode_in_force(state):
    """The code of the mode in force: hybrid while the helm asks a speed, else the commanded."""
    return HYBRID if state[HELM_SPEED] == state[HELM_SPEED] else state[MODE]


@kernel
def setpoint_in_force(state):
    """The speed to hold [m/s]: the helm's while it asks one, else the commanded (NaN: none)."""
    helm = state[HELM_SPEED]
    return helm if helm == helm else state[SETPOINT]


@kernel
def take_helm(state, rudder, speed):
    """Take the helm's rudder [rad] and speed setpoint [m/s] of the last step (NaN: none); a
    speed hold the helm starts or ends restarts the integral."""
    state[HELM_RUDDER] = (_lower(_upper(rudder, -MAX_RUDDER_RAD), MAX_RUDDER_RAD)
                          if rudder == rudder else math.nan)
    helm_speed = _upper(speed, 0.0) if speed == speed else math.nan
    if (helm_speed != helm_speed) != (state[HELM_SPEED] != state[HELM_SPEED]):
        state[INTEGRAL] = 0.0
    state[HELM_SPEED] = helm_speed


@kernel
def damping_target(state, constants, dt_s):
    """The damping [N s/m] hybrid mode heads for over ``dt_s`` [s]: the command (or the damping
    in force) within the range, or the PI speed hold, whose integral grows only while the
    unclipped command lies within the range (conditional integration, no wind-up)."""
    kp, ki, lo, hi = constants[2], constants[3], constants[5], constants[6]
    setpoint = setpoint_in_force(state)
    if setpoint != setpoint:
        command = state[DAMPING_COMMAND]
        return _lower(_upper(command if command == command else state[DAMPING], lo), hi)
    error = setpoint - state[SPEED]
    proposal = state[INTEGRAL] + ki * error * dt_s
    unclipped = lo + kp * error + proposal
    if lo <= unclipped and unclipped <= hi:
        state[INTEGRAL] = proposal
    return _lower(_upper(lo + kp * error + state[INTEGRAL], lo), hi)


@kernel
def write_outputs(state, outputs):
    """ControlStepper.output_signals from ``state``: mode code, heave lock, damping command
    (NaN outside hybrid mode), speed setpoint (NaN outside hybrid mode or without a speed
    hold) and rudder command (the helm's while it steers)."""
    mode = mode_in_force(state)
    hybrid = mode == HYBRID
    rudder = state[HELM_RUDDER]
    outputs[0] = mode
    outputs[1] = state[LOCK]
    outputs[2] = state[DAMPING] if hybrid else math.nan
    outputs[3] = setpoint_in_force(state) if hybrid else math.nan
    outputs[4] = rudder if rudder == rudder else state[RUDDER]


@kernel
def record_event(state, events, mode):
    """Append (the step's end time [s], ``mode``'s code) to ``events``."""
    k = int(state[EVENT_COUNT])
    events[k, 0] = state[TIME]
    events[k, 1] = mode
    state[EVENT_COUNT] = k + 1.0


@kernel
def whole_step(t_s, dt_s, inputs, outputs, args):
    """ControlStepper.step from ``t_s`` to ``t_s + dt_s`` [s] (core/stepper.py's compiled step).

    ``inputs``: the surge speed [m/s], then, when following a helm, its rudder command [rad]
    and speed setpoint [m/s]; ``outputs``: ControlStepper.output_signals. ``args``:
    (``state``, float64 array as ``STATE_SIZE`` lays it out; ``constants``, 8 floats as
    ``CONSTANTS`` names them; ``events``, float64 (EVENT_CAPACITY, 2), the mode changes not yet
    drained). The lock ramps towards the mode's over the transition time; the speed filter is
    first order, backward Euler (stable for any dt), and runs in every mode so that a speed
    hold starts from the mean speed; the damping follows its target at the rate limit. A step
    that changes the mode in force records it in ``events``. Raises RuntimeError, before any
    change, when a step following a helm finds ``events`` full (not drained in time).
    """
    state, constants, events = args
    following_helm = constants[7] == 1.0
    if following_helm and state[EVENT_COUNT] >= events.shape[0]:
        raise RuntimeError('control: mode change events not drained (ControlStepper)')
    before = mode_in_force(state)
    if following_helm:
        take_helm(state, inputs[1], inputs[2])
    mode = mode_in_force(state)
    target_lock = 1.0 if mode == PROPULSION else 0.0
    ramp = dt_s / constants[0]
    lock = state[LOCK]
    state[LOCK] = _lower(_upper(target_lock, lock - ramp), lock + ramp)
    speed = inputs[0]
    if state[SPEED_STARTED] == 0.0:
        state[SPEED] = speed
        state[SPEED_STARTED] = 1.0
    state[SPEED] = state[SPEED] + (speed - state[SPEED]) * dt_s / (constants[4] + dt_s)
    if mode == HYBRID:
        target = damping_target(state, constants, dt_s)
        rate = constants[1] * dt_s
        damping = state[DAMPING]
        state[DAMPING] = _lower(_upper(target, damping - rate), damping + rate)
    state[TIME] = t_s + dt_s
    write_outputs(state, outputs)
    if outputs[0] != before:
        record_event(state, events, outputs[0])
