"""Compiled macro steps: the engine's loop (sim/engine.py ``JacobiLoop.advance_compiled``,
sim/fused.py ``FusedSteps``) over many Jacobi
macro steps of steppers whose whole step is compiled (core/stepper.py, compiled steps), in
one call.

Each macro step gathers every stepper's inputs from the signal vector of the last step, calls
its kind's ``whole_step`` (the call the stepper's own ``step`` makes, so the doubles are the
ones the Python loop and the nodes compute), scatters its outputs into the new vector, checks
them (``finite``: stepper.check_finite's rule) and keeps the new vector as the step's row.

Arguments, per stepper ``s`` in the engine's order: ``kinds[s]`` the index of its kind in
core/stepper.COMPILED_KINDS, ``slots[s]`` its place among the steppers of that kind (the
tuples ``wave`` ... ``helm`` hold their ``args``, None for a kind no stepper has),
``in_index[s]`` / ``out_index[s]`` the positions of its input and output signals in the
signal vector, ``ins[s]`` / ``outs[s]`` its input and output buffers. ``optional[k]``:
whether signal ``k`` may be NaN (absent).
"""
from __future__ import annotations

import math

from wavefoil_twin.core import (
    control_kernel,
    foil_kernel,
    helm_kernel,
    hull_kernel,
    pto_kernel,
    wave_kernel,
)
from wavefoil_twin.core.jit_kernel import kernel

WAVE, HULL, FOIL, PTO, CONTROL, HELM = range(6)    # core/stepper.COMPILED_KINDS' order
DONE, FAILED, NEEDS_PYTHON, LEFT = range(4)    # how ``advance`` ended


@kernel
def finite(values, optional):
    """Whether every value is finite, those with ``optional`` set NaN or finite
    (stepper.check_finite's rule)."""
    for k in range(values.shape[0]):
        v = values[k]
        if not math.isfinite(v) and not (v != v and optional[k]):
            return False
    return True


@kernel
def _whole_step(kind, slot, t_s, dt_s, inputs, outputs, wave, hull, foil, pto, control, helm):
    """One stepper's step: its kind's ``whole_step`` with its ``args``. A kind no stepper has
    comes as None, and numba drops its branch (so its args need no type)."""
    if kind == WAVE:
        if wave is not None:
            wave_kernel.whole_step(t_s, dt_s, inputs, outputs, wave[slot])
    elif kind == HULL:
        if hull is not None:
            hull_kernel.whole_step(t_s, dt_s, inputs, outputs, hull[slot])
    elif kind == FOIL:
        if foil is not None:
            foil_kernel.whole_step(t_s, dt_s, inputs, outputs, foil[slot])
    elif kind == PTO:
        if pto is not None:
            pto_kernel.whole_step(t_s, dt_s, inputs, outputs, pto[slot])
    elif kind == CONTROL:
        if control is not None:
            control_kernel.whole_step(t_s, dt_s, inputs, outputs, control[slot])
    elif helm is not None:
        helm_kernel.whole_step(t_s, dt_s, inputs, outputs, helm[slot])


@kernel
def _ready(kinds, slots, hull):
    """Whether no stepper needs Python for the next step (a hull whose excitation must be
    rebuilt for its new heading does: hull_kernel.whole_step_ready)."""
    if hull is None:
        return True
    for s in range(kinds.shape[0]):
        if kinds[s] == HULL and not hull_kernel.whole_step_ready(hull[slots[s]]):
            return False
    return True


@kernel
def advance(n_first, n_steps, dt_s, signals, new, kinds, slots, in_index, out_index, ins, outs,
            optional, wave, hull, foil, pto, control, helm, watch, watched, times, rows):
    """Macro steps ``n_first`` ... ``n_first + n_steps - 1``, step n advancing from
    t = (n - 1) dt_s [s] to n dt_s.

    ``signals`` (the signal vector after step n_first - 1) is updated in place after each
    step; ``times[i]``, ``rows[i]`` get the time [s] and the signal vector after the i-th.
    ``watch`` >= 0: the steps end after the first whose signal ``watch`` is not ``watched``
    (a mission's helm moving on to the next leg).

    Returns (steps completed, ``DONE``, ``FAILED``, ``NEEDS_PYTHON`` or ``LEFT``): FAILED
    leaves the failed step's outputs in ``new`` (``signals`` stays the last good step's);
    NEEDS_PYTHON stops before a step a stepper must take in Python; LEFT after the step whose
    watched signal left its value.
    """
    n_steppers = kinds.shape[0]
    for i in range(n_steps):
        if not _ready(kinds, slots, hull):
            return i, NEEDS_PYTHON
        n = n_first + i
        t_prev = (n - 1) * dt_s
        for s in range(n_steppers):
            inputs, outputs, take, put = ins[s], outs[s], in_index[s], out_index[s]
            for j in range(take.shape[0]):
                inputs[j] = signals[take[j]]
            _whole_step(kinds[s], slots[s], t_prev, dt_s, inputs, outputs, wave, hull, foil,
                        pto, control, helm)
            for j in range(put.shape[0]):
                new[put[j]] = outputs[j]
        if not finite(new, optional):
            return i, FAILED
        signals[:] = new
        times[i] = n * dt_s
        rows[i, :] = signals
        if watch >= 0 and signals[watch] != watched:
            return i + 1, LEFT
    return n_steps, DONE
