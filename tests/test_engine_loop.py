"""The engine's per-step bookkeeping: one finiteness check per macro step that reports as a
check after every stepper would, and the row store's packed rows."""
import math

import numpy as np
import pytest

from wavefoil_twin.core import pto_kernel
from wavefoil_twin.core.pto import PtoParams, PtoStepper, _realise_damping
from wavefoil_twin.errors import IntegrationError
from wavefoil_twin.sim import engine


class Source:
    """Outputs ``values`` from t = 0; from step ``bad_at`` on, ``bad`` replaces them."""

    def __init__(self, name, values, *, bad_at=None, bad=None, optional=(), raises_at=None):
        self.name, self.input_signals = name, ()
        self.output_signals = tuple(values)
        self.optional_signals = tuple(optional)
        self._values, self._bad, self._bad_at, self._raises_at = values, bad, bad_at, raises_at
        self.steps = 0

    def initial_outputs(self):
        return dict(self._values)

    def step(self, t_s, dt_s, inputs):
        self.steps += 1
        if self._raises_at is not None and self.steps >= self._raises_at:
            raise IntegrationError(self.name, t_s + dt_s, 'raised inside its step')
        if self._bad_at is not None and self.steps >= self._bad_at:
            return {**self._values, **self._bad}
        return dict(self._values)


def _run(steppers, n_steps=10):
    return engine.run(steppers, n_steps * 0.01, 0.01)


def test_a_nan_output_fails_the_run_naming_stepper_time_and_first_bad_key():
    a = Source('a', {'a.x': 1.0, 'a.y': 2.0, 'a.z': 3.0}, bad_at=4,
               bad={'a.y': math.nan, 'a.z': math.inf})
    b = Source('b', {'b.x': 1.0})
    ts = _run([a, b])
    assert not ts.complete and ts.error == 'a: state non-finite at t=0.040 s: a.y=nan'
    assert ts.t_s.size == 4 and ts.t_s[-1] == pytest.approx(0.03)      # rows before it kept


def test_the_first_failing_stepper_in_order_is_named_when_two_fail_at_once():
    a = Source('a', {'a.x': 1.0}, bad_at=3, bad={'a.x': -math.inf})
    b = Source('b', {'b.x': 1.0}, bad_at=3, bad={'b.x': math.nan})
    assert _run([b, a]).error == 'b: state non-finite at t=0.030 s: b.x=nan'
    a = Source('a', {'a.x': 1.0}, bad_at=3, bad={'a.x': -math.inf})
    b = Source('b', {'b.x': 1.0}, bad_at=3, bad={'b.x': math.nan})
    assert _run([a, b]).error == 'a: state non-finite at t=0.030 s: a.x=-inf'


def test_a_stepper_raising_after_an_earlier_nan_reports_the_earlier_one():
    """A check after each stepper would have stopped at the first one's NaN."""
    a = Source('a', {'a.x': 1.0}, bad_at=5, bad={'a.x': math.nan})
    b = Source('b', {'b.x': 1.0}, raises_at=5)
    assert _run([a, b]).error == 'a: state non-finite at t=0.050 s: a.x=nan'
    a = Source('a', {'a.x': 1.0}, bad_at=6, bad={'a.x': math.nan})
    b = Source('b', {'b.x': 1.0}, raises_at=5)
    assert _run([a, b]).error == 'b: state non-finite at t=0.050 s: raised inside its step'


def test_optional_outputs_may_be_nan_but_not_infinite():
    c = Source('c', {'c.mode': 0.0, 'c.cmd': math.nan}, optional=('c.cmd',), bad_at=7,
               bad={'c.cmd': math.inf})
    ts = _run([Source('a', {'a.x': 1.0}), c])
    assert ts.error == 'c: state non-finite at t=0.070 s: c.cmd=inf'
    assert np.isnan(ts['c.cmd']).all() and ts.t_s.size == 7
    other = Source('c', {'c.mode': 0.0, 'c.cmd': math.nan}, optional=('c.cmd',), bad_at=2,
                   bad={'c.mode': math.nan})
    assert _run([other]).error == 'c: state non-finite at t=0.020 s: c.mode=nan'


def test_step_all_without_a_check_builds_one():
    a = Source('a', {'a.x': 1.0}, bad_at=1, bad={'a.x': math.nan})
    with pytest.raises(IntegrationError, match=r'^a: state non-finite at t=0\.010 s: a\.x=nan'):
        engine.step_all([a], 0.0, 0.01, {'a.x': 1.0})


def test_packed_rows_keep_every_bit_nan_and_signed_zero_included():
    store = engine.RowStore(['a', 'b', 'c'], chunk_rows=4)
    rows = [(float(i) / 3.0, -0.0, math.nan if i % 2 else 1e-310) for i in range(11)]
    for i, row in enumerate(rows):
        store.append(0.5 * i, row)
    t, v = store.arrays()
    assert v.tobytes() == np.array(rows).tobytes() and t.tolist() == [0.5 * i for i in range(11)]


def test_the_pto_kernel_realises_a_command_as_the_interpreted_rule_does():
    stepper = PtoStepper('fwd', PtoParams())
    for cmd in (math.nan, -1.0, 0.0, 1e-3, 30.0, 37.3, 100.0, 150.0, 276.0, 300.0, math.inf):
        assert pto_kernel.realise_damping(stepper._generator, cmd) == \
            _realise_damping(stepper.params, cmd), cmd
