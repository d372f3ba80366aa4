"""The wave stepper's compiled whole step (core/wave_kernel.py): ``step`` is the kernel called
through ``compiled_step``'s args, its outputs are SeaState's elevation, encounter phase and
frequency, ramp and kinematics at the predicted LCG (eq. 3.1, 3.28-3.30, 3.62-3.64), every
sea gives args of one numba type, and a crossfade leaves the step to Python.
"""
import math

import numba
import numpy as np
import pytest

from wavefoil_twin.core import wave_kernel
from wavefoil_twin.core.spreading import Spreading
from wavefoil_twin.core.waves import SeaState, WaveStepper
from wavefoil_twin.errors import TwinConfigError

SPANS = {'fwd': 0.6, 'aft': 0.3}
SEAS = {
    'regular': SeaState.regular(amplitude_m=0.06, frequency_hz=0.8, axis_rad=0.7),
    'regular_following': SeaState.regular(amplitude_m=0.05, frequency_hz=0.6,
                                          heading='following', ramp_periods=0.0),
    'jonswap': SeaState.jonswap(hs_m=0.8, tp_s=6.5, n_components=50, heading='following'),
    'short_crested': SeaState.jonswap(hs_m=0.6, tp_s=5.0, n_components=30, axis_rad=-0.5,
                                      seed=5, spreading=Spreading(function='cos2s', exponent=10.0)),
}


def random_inputs(stepper, rng):
    inputs = dict(zip(stepper.input_signals, rng.uniform(-3.0, 3.0, len(stepper.input_signals))))
    for f in stepper.foil_ids:
        inputs[f'foil.{f}.z_m'] = -abs(inputs[f'foil.{f}.z_m']) / 3.0
    return {k: float(v) for k, v in inputs.items()}


def from_the_sea(sea, t_s, dt_s, inputs, spans):
    """The outputs as SeaState's own functions give them at the LCG predicted to t + dt."""
    x, y, yaw = inputs['hull.x_m'], inputs['hull.y_m'], inputs['hull.yaw_rad']
    u, v = inputs['hull.surge_speed_m_s'], inputs['hull.sway_speed_m_s']
    c, s = math.cos(yaw), math.sin(yaw)
    vx, vy = u * c - v * s, u * s + v * c
    x, y, t = x + vx * dt_s, y + vy * dt_s, t_s + dt_s
    peak = int(np.argmax(sea.amplitudes_m))
    out = [sea.elevation(x, t, y), sea.component_phase(peak, x, t, y),
           abs(sea.encounter_rate(peak, vx, vy)), sea.ramp(t)]
    for f, span in spans.items():
        out += sea.kinematics(inputs[f'foil.{f}.x_m'], inputs[f'foil.{f}.z_m'], t, vx,
                              inputs[f'foil.{f}.y_m'], vy, yaw, span)
    return out


@pytest.mark.parametrize('name', SEAS)
def test_step_is_the_seas_own_functions(name):
    sea = SEAS[name]
    stepper = WaveStepper(sea, ('fwd', 'aft'), initial_yaw_rad=0.3, spans_m=SPANS)
    rng = np.random.default_rng(3)
    for t in [0.0, 0.37, 2.9, 11.0, 60.0]:
        inputs = random_inputs(stepper, rng)
        if t == 2.9:
            inputs['hull.yaw_rad'] = 0.7            # along a regular sea's axis: no span average
        out = stepper.step(t, 0.01, inputs)
        assert list(out) == list(stepper.output_signals)
        assert list(out.values()) == from_the_sea(sea, t, 0.01, inputs, SPANS)


@pytest.mark.parametrize('name', SEAS)
def test_the_kernel_through_compiled_step_is_step(name):
    stepper, fused = (WaveStepper(SEAS[name], ('fwd', 'aft'), spans_m=SPANS) for _ in range(2))
    kind, args = fused.compiled_step()
    assert kind == 'wave'
    rng = np.random.default_rng(5)
    out = np.empty(len(fused.output_signals))
    for n in range(20):
        inputs = random_inputs(stepper, rng)
        if n % 3:
            inputs['hull.yaw_rad'] = 0.25           # held: the heading's cos and sin kept
        wave_kernel.whole_step(n * 0.01, 0.01, np.array([inputs[k] for k in
                                                         fused.input_signals]), out, args)
        assert out.tolist() == list(stepper.step(n * 0.01, 0.01, inputs).values())
        yaw = inputs['hull.yaw_rad']
        assert args[0].tolist() == [yaw, math.cos(yaw), math.sin(yaw)]


def test_every_sea_and_foil_set_gives_args_of_one_numba_type():
    types = {numba.typeof(WaveStepper(sea, foils, spans_m=SPANS).compiled_step()[1])
             for sea in SEAS.values() for foils in [('fwd', 'aft'), ('fwd',), ()]}
    assert len(types) == 1


def test_a_crossfade_leaves_the_step_to_python_and_the_new_sea_takes_over():
    old, new = SEAS['regular'], SEAS['jonswap']
    stepper = WaveStepper(old)
    inputs = random_inputs(stepper, np.random.default_rng(1))
    stepper.set_sea_state(new, 1.0, 0.5)
    assert stepper.compiled_step() is None
    for n in range(200):
        stepper.step(n * 0.01, 0.01, inputs)
        assert (stepper.compiled_step() is None) == ((n + 1) * 0.01 < 1.5)
    kind, args = stepper.compiled_step()
    assert stepper.sea is new and args[4] is new.kernel_components
    stepper.set_sea_state(old, 2.0)                 # no transition: the new sea at once
    _, args = stepper.compiled_step()
    assert args[2] is old.kernel_regular and args[4] is old.kernel_components
    assert list(stepper.step(2.0, 0.01, inputs).values()) == from_the_sea(
        old, 2.0, 0.01, inputs, {'fwd': 0.0, 'aft': 0.0})


def test_a_crossfade_blends_all_but_the_encounter_phase_and_frequency():
    old, new = SEAS['jonswap'], SEAS['regular_following']
    faded, plain = WaveStepper(old), WaveStepper(new)
    inputs = random_inputs(faded, np.random.default_rng(2))
    faded.set_sea_state(new, 1.0, 2.0)
    w = 0.5 * (1.0 - math.cos(math.pi * 0.5))
    got = faded.step(1.99, 0.01, inputs)
    want = plain.step(1.99, 0.01, inputs)
    for key, value in got.items():
        if key in ('wave.encounter_phase_rad', 'wave.encounter_frequency_rad_s'):
            assert value == want[key]
        else:
            old_value = from_the_sea(old, 1.99, 0.01, inputs, {'fwd': 0.0, 'aft': 0.0})[
                faded.output_signals.index(key)]
            assert value == pytest.approx(w * want[key] + (1.0 - w) * old_value, rel=1e-12,
                                          abs=1e-15)


def test_a_negative_transition_is_refused():
    with pytest.raises(TwinConfigError, match='transition_s must be >= 0, got -1.0'):
        WaveStepper(SEAS['regular']).set_sea_state(SEAS['jonswap'], 1.0, -1.0)
