"""The stepper contract every subsystem follows (thesis section 3.3, hybrid discrete-continuous).

At macro step n every stepper advances its own state from t(n-1) to t(n) holding the other
subsystems' outputs from t(n-1) (Jacobi order). The engine runs the steppers in one process;
the ROS nodes run one stepper each and exchange the same signals as messages, so both produce
the same numbers.

Signals are plain floats keyed by fully qualified names ``'<subsystem>.<quantity_unit>'``, e.g.
``'hull.heave_m'`` or ``'foil.fwd.pitch_rad'``, each spelled once in core/signals.py. A stepper
lists the signals it reads in ``input_signals`` and returns exactly ``output_signals`` from
``step``. Every output is finite, except those a stepper lists in ``optional_signals``: a command
that may be absent (no damping command, no speed setpoint) is NaN then, on the wire as in the
engine, never an in-band number.

Compiled steps. A stepper whose whole step is one compiled kernel also offers
``compiled_step()``: ``(kind, args)``, or None while its next step needs Python (a
crossfade); a hull may also need Python for a step while it gives args (its excitation rebuilt
for a new heading: ``hull_kernel.whole_step_ready``, which the loop asks before every step).
``kind`` is one of ``COMPILED_KINDS``, the kernels that core/macro_kernel.py's loop calls by
name: ``<kind>_kernel.whole_step(t_s, dt_s, inputs, outputs, args)`` advances from ``t_s`` to
``t_s + dt_s`` with ``inputs`` (float64, in ``input_signals`` order) held and writes
``outputs`` (float64, in ``output_signals`` order). ``args`` is a tuple of the stepper's own
state arrays, which the kernel updates in place, and its constants, with the same numba types
for every stepper of a kind. The stepper's ``step`` makes the same call, so the engine's fused
loop, the Python loop and the nodes all compute the same doubles.
"""
from __future__ import annotations

import math
from typing import Callable, Collection, Mapping, Protocol, Sequence

import numpy as np

from wavefoil_twin.errors import IntegrationError

# the steppers with a compiled whole step (module docstring), by their kernel modules' names
COMPILED_KINDS = ('wave', 'hull', 'foil', 'pto', 'control', 'helm')


class Stepper(Protocol):
    """What the engine and the nodes need from a subsystem."""

    name: str
    input_signals: tuple[str, ...]
    output_signals: tuple[str, ...]
    # optional: ``optional_signals``, the outputs that are NaN when absent (see check_outputs)

    def initial_outputs(self) -> dict[str, float]:
        """Outputs at t = 0, before the first step."""

    def step(self, t_s: float, dt_s: float, inputs: Mapping[str, float]) -> dict[str, float]:
        """Advance from ``t_s`` to ``t_s + dt_s`` with ``inputs`` (outputs of step n-1) held."""


def load_kernel(whole_step, args: tuple, n_inputs: int, n_outputs: int) -> None:
    """Load ``whole_step`` for the types of ``args`` (compiling it on the first run) when the
    stepper is built, not in its first step, where a node has a step deadline: one call on
    copies of ``args``' arrays and zero inputs, so the stepper's state does not move."""
    scratch = tuple(a.copy() if isinstance(a, np.ndarray) else a for a in args)
    try:
        whole_step(0.0, 1.0e-3, np.zeros(n_inputs), np.zeros(n_outputs), scratch)
    except (ArithmeticError, ValueError):       # zero inputs may divide by zero: loaded anyway
        pass


def rk4_step(rhs: Callable[[float, Sequence[float]], list[float]], t: float,
             y: Sequence[float], h: float) -> list[float]:
    """One classical Runge-Kutta step of size ``h`` for a small state held as a Python list.

    Plain floats beat numpy for states of 2-6 entries (no array allocation per stage).
    """
    hh = 0.5 * h
    k1 = rhs(t, y)
    k2 = rhs(t + hh, [yi + hh * ki for yi, ki in zip(y, k1)])
    k3 = rhs(t + hh, [yi + hh * ki for yi, ki in zip(y, k2)])
    k4 = rhs(t + h, [yi + h * ki for yi, ki in zip(y, k3)])
    h6 = h / 6.0
    return [yi + h6 * (a + 2.0 * b + 2.0 * c + d) for yi, a, b, c, d in zip(y, k1, k2, k3, k4)]


def check_finite(subsystem: str, t_s: float, values: Mapping[str, float],
                 optional: Collection[str] = ()) -> None:
    """Raise IntegrationError naming the first non-finite value; the keys in ``optional`` may be
    NaN (absent), though not infinite."""
    # one sum is cheaper than a test per value; any inf or nan makes the sum non-finite
    if math.isfinite(sum(values.values())):
        return
    for key, value in values.items():
        if not math.isfinite(value) and not (value != value and key in optional):
            raise IntegrationError(subsystem, t_s, f'{key}={value!r}')


def check_outputs(stepper: Stepper, t_s: float, outputs: Mapping[str, float]) -> None:
    """check_finite on a stepper's outputs at ``t_s``, its ``optional_signals`` allowed NaN."""
    check_finite(stepper.name, t_s, outputs, getattr(stepper, 'optional_signals', ()))
