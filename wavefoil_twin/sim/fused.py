"""The engine's compiled path (core/macro_kernel.py): runs of Jacobi macro steps in one call
while every stepper's step is compiled (core/stepper.py, compiled steps), the Python loop
(sim/engine.py, ``step_all``) otherwise.

The signal vector is the engine's row: the signals in ``names`` order. The kernels are the
ones the steppers' own ``step`` calls, so both paths give the same doubles.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from wavefoil_twin.core import macro_kernel
from wavefoil_twin.core.stepper import COMPILED_KINDS, Stepper

CHUNK_STEPS = 500               # macro steps per call: the engine's progress interval
DONE, FAILED, NEEDS_PYTHON, LEFT = (macro_kernel.DONE, macro_kernel.FAILED,
                                    macro_kernel.NEEDS_PYTHON, macro_kernel.LEFT)


class FusedSteps:
    """The compiled macro steps of ``steppers`` over the signal vector ``names``.

    Use ``FusedSteps.of``: None when some stepper has no compiled step at all.
    """

    def __init__(self, steppers: Sequence[Stepper], names: Sequence[str]):
        index = {name: k for k, name in enumerate(names)}
        self.steppers = list(steppers)
        self.names = list(names)
        self.in_index = tuple(np.array([index[n] for n in s.input_signals], dtype=np.int64)
                              for s in steppers)
        self.out_index = tuple(np.array([index[n] for n in s.output_signals], dtype=np.int64)
                               for s in steppers)
        self.ins = tuple(np.empty(len(s.input_signals)) for s in steppers)
        self.outs = tuple(np.empty(len(s.output_signals)) for s in steppers)
        optional = {n for s in steppers for n in getattr(s, 'optional_signals', ())}
        self.optional = np.array([n in optional for n in names], dtype=np.bool_)
        self._new = np.empty(len(names))

    @classmethod
    def of(cls, steppers: Sequence[Stepper], names: Sequence[str]) -> FusedSteps | None:
        """The compiled path of ``steppers``, or None if one of them never has a compiled
        step (no ``compiled_step``)."""
        if not all(callable(getattr(s, 'compiled_step', None)) for s in steppers):
            return None
        return cls(steppers, names)

    def args(self) -> tuple | None:
        """(kinds, slots, the args of each kind, None for a kind no stepper has) for the
        next steps, or None while some stepper needs Python."""
        by_kind: list[list] = [[] for _ in COMPILED_KINDS]
        slots = np.empty(len(self.steppers), dtype=np.int64)
        kinds = np.empty(len(self.steppers), dtype=np.int64)
        for i, s in enumerate(self.steppers):
            step = s.compiled_step()
            if step is None:
                return None
            kind = COMPILED_KINDS.index(step[0])
            kinds[i], slots[i] = kind, len(by_kind[kind])
            by_kind[kind].append(step[1])
        return kinds, slots, tuple(tuple(group) if group else None for group in by_kind)

    def advance(self, args: tuple, n_first: int, n_steps: int, dt_s: float,
                signals: np.ndarray, times: np.ndarray, rows: np.ndarray,
                until: tuple[str, float] | None = None) -> tuple[int, int]:
        """``macro_kernel.advance`` from step ``n_first``: (steps done, how it ended);
        ``until`` = (signal, value): end after the step where the signal leaves the value."""
        kinds, slots, (wave, hull, foil, pto, control, helm) = args
        watch, watched = (-1, 0.0) if until is None else (self.names.index(until[0]),
                                                         float(until[1]))
        done, status = macro_kernel.advance(
            n_first, n_steps, dt_s, signals, self._new, kinds, slots, self.in_index,
            self.out_index, self.ins, self.outs, self.optional, wave, hull, foil, pto, control,
            helm, watch, watched, times, rows)
        return int(done), int(status)

    def failed_outputs(self) -> list[dict[str, float]]:
        """Each stepper's outputs of the step that failed (after ``advance`` ended FAILED)."""
        new = self._new.tolist()
        return [{n: new[k] for n, k in zip(s.output_signals, put.tolist())}
                for s, put in zip(self.steppers, self.out_index)]
