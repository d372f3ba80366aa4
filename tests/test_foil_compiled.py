"""The foil's whole step as one compiled call (core/stepper.py's compiled-step contract):
every configuration compiles, the two foils of a vessel give arguments of one numba type, the
kernel called with compiled_step()'s arguments is step(), and the state attributes are views
of the kernel's state array."""
import math

import numpy as np
import pytest
from numba import typeof

from wavefoil_twin.core import foil_kernel
from wavefoil_twin.core.foil import LOCK_SNAP_M, LOCK_WAIT_S, FoilParams, FoilStepper
from wavefoil_twin.core.stepper import COMPILED_KINDS
from wavefoil_twin.errors import TwinConfigError

CONFIGS = [
    {},
    {'lift_deficiency': 'steady'},
    {'free_surface': True, 'lift_direction': 'flow'},
    {'free_surface': True, 'spring_constant_nm_per_rad': 1.0e4},       # held rigid in pitch
    {'lift_deficiency': 'steady', 'free_surface': True, 'depth_m': 0.06, 'finite_span': False},
    {'spring_constant_nm_per_rad': 10, 'mass_kg': 5},                  # int parameters
]


def inputs_at(stepper, t, lock):
    """Inputs of a foil towed fast through waves that reach it, in input_signals order."""
    f = stepper.foil_id
    values = {name: 0.0 for name in stepper.input_signals}
    values.update({
        'hull.surge_speed_m_s': 2.0 + math.sin(0.5 * t), 'hull.heave_m': 0.03 * math.sin(t),
        'hull.heave_rate_m_s': 0.03 * math.cos(t), 'hull.pitch_rad': 0.02 * math.sin(t),
        'hull.encounter_frequency_rad_s': 4.0, f'wave.orbital.{f}.w_m_s': 0.3 * math.cos(4 * t),
        f'wave.orbital.{f}.w_accel_m_s2': -1.2 * math.sin(4 * t),
        f'wave.orbital.{f}.elevation_m': 0.3 * math.sin(4 * t),
        f'pto.{f}.damping_n_s_m': 300.0, 'control.heave_lock': lock})
    return values


@pytest.mark.parametrize('config', CONFIGS)
def test_every_configuration_compiles_with_the_same_argument_types(config):
    reference = typeof(FoilStepper('fwd', FoilParams(x_m=1.2)).compiled_step()[1])
    for foil_id, x_m in (('fwd', 1.2), ('aft', -1.1)):
        kind, args = FoilStepper(foil_id, FoilParams(x_m=x_m, **config)).compiled_step()
        assert kind == 'foil' and kind in COMPILED_KINDS
        assert typeof(args) == reference


@pytest.mark.parametrize('config', CONFIGS[:5])
def test_the_kernel_on_compiled_step_args_is_step(config):
    p = FoilParams(x_m=1.2, **config)
    by_step, by_kernel = FoilStepper('fwd', p), FoilStepper('fwd', p)
    _, args = by_kernel.compiled_step()
    outputs = np.empty(len(by_kernel.output_signals))
    dt = 0.01
    for n in range(600):
        t, lock = n * dt, (1.0, 0.0, 0.5)[(n // 150) % 3]
        values = inputs_at(by_step, t, lock)
        expected = by_step.step(t, dt, values)
        foil_kernel.whole_step(t, dt, np.array([values[k] for k in by_kernel.input_signals]),
                               outputs, args)
        assert dict(zip(by_kernel.output_signals, outputs.tolist())) == expected
    assert by_kernel.y == by_step.y and by_kernel.locked == by_step.locked


def test_state_attributes_write_the_kernels_state():
    stepper = FoilStepper('fwd', FoilParams(x_m=1.2))
    state = stepper.compiled_step()[1][0]
    stepper.y = [0.01, 0.0, 0.05, 0.0]
    stepper.locked = False
    assert state.tolist()[:5] == [0.01, 0.0, 0.05, 0.0, 0.0]
    stepper.locked = True
    assert stepper.locked is True and state[4] == 1.0
    stepper.substeps = 4
    assert stepper.substeps == 4 and stepper.compiled_step()[1][3][5] == 4.0
    assert stepper.compiled_step()[1][0] is state


def test_bad_substeps_are_refused():
    with pytest.raises(TwinConfigError, match=r'foil.substeps must be an int >= 1, got 0.5'):
        FoilStepper('fwd', FoilParams(x_m=1.2), substeps=0.5)


def test_the_lock_engages_on_a_small_heave_or_after_the_wait():
    state = np.array([0.0, 0.0, 0.05, 0.0, 1.0, 0.0])        # locked, h_e 5 cm
    assert foil_kernel.lock_state(state, 1.5, 0.01) == 1.0   # held: clipped to 1
    assert foil_kernel.lock_state(state, 0.5, 0.01) == 0.5 and state[4] == 0.0
    assert foil_kernel.lock_state(state, -0.3, 0.01) == 0.0
    waits = [foil_kernel.lock_state(state, 1.0, 1.0) for _ in range(int(LOCK_WAIT_S))]
    assert waits == [0.999] * (int(LOCK_WAIT_S) - 1) + [1.0] and state[5] == LOCK_WAIT_S
    foil_kernel.lock_state(state, 0.0, 0.01)
    state[2] = 0.5 * LOCK_SNAP_M
    assert foil_kernel.lock_state(state, math.nan, 0.01) == 1.0   # NaN asks for the lock
    assert state[4] == 1.0 and state[5] == 0.01
