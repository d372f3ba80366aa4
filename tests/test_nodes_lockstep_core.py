"""The lockstep rule: results independent of arrival order; acks and commands of outside nodes."""
import itertools
import random

import pytest
from toy_model import build

from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.ros.nodes.lockstep_core import LockstepCore, dt_ns_of
from wavefoil_twin.sim import engine

DT = 0.01
DT_NS = 10_000_000


def run_shuffled(seed: int, n_steps: int = 30) -> list:
    """Drive every toy stepper through its own core, delivering events in a random order."""
    steppers = build()
    producer = {sig: s.name for s in steppers for sig in s.output_signals}
    cores = {}
    for s in steppers:
        topics = {}
        for sig in s.input_signals:
            topics.setdefault(producer[sig], []).append(sig)
        cores[s.name] = LockstepCore(s, DT, topics)
    rng = random.Random(seed)
    pending = [(name, 'tick', 0, None) for name in cores]
    history = []
    tick = 0
    while pending:
        rng.shuffle(pending)
        name, kind, stamp, payload = pending.pop()
        core = cores[name]
        done = core.on_tick(stamp) if kind == 'tick' else core.on_input(kind, stamp, payload)
        for k, out in done:
            history.append((name, k, dict(out)))
            for other, c in cores.items():
                if name in c.topics:
                    pending.append((other, name, k * DT_NS,
                                    {s: out[s] for s in c.topics[name]}))
        if all(c.n == tick for c in cores.values()) and tick < n_steps and not any(
                p[1] == 'tick' for p in pending):
            tick += 1
            pending += [(name, 'tick', tick * DT_NS, None) for name in cores]
    return sorted(history, key=lambda h: (h[0], h[1]))


def test_arrival_order_does_not_matter_and_matches_engine():
    ref = engine.run(build(), 30 * DT, DT)
    runs = [run_shuffled(seed) for seed in range(5)]
    for a, b in itertools.pairwise(runs):
        assert a == b
    for name, k, out in runs[0]:
        for sig, value in out.items():
            assert ref[sig][k] == value, (name, k, sig)


def test_step_waits_for_every_input():
    steppers = build()
    foil = steppers[2]
    core = LockstepCore(foil, DT, {'hull': ['hull.heave_m'], 'wave': ['wave.elevation_m']})
    assert [k for k, _ in core.on_tick(0)] == [0]
    assert core.on_tick(DT_NS) == []
    assert core.on_input('hull', 0, {'hull.heave_m': 0.1}) == []
    assert [k for k, _ in core.on_input('wave', 0, {'wave.elevation_m': 0.0})] == [1]


def test_a_missing_input_always_holds_the_step():
    """No mode holds a late input: realtime is the same rule (the clock paces the ticks)."""
    foil = build()[2]
    core = LockstepCore(foil, DT, {'hull': ['hull.heave_m'], 'wave': ['wave.elevation_m']})
    core.on_tick(0)
    core.on_input('wave', 0, {'wave.elevation_m': 0.0})
    assert core.on_tick(DT_NS) == [] and core.on_tick(2 * DT_NS) == []   # hull 0 missing
    assert [k for k, _ in core.on_input('hull', 0, {'hull.heave_m': 0.2})] == [1]


def control_core(gates=('autopilot',)):
    control = build()[3]
    return control, LockstepCore(control, DT, {'hull': ['hull.heave_rate_m_s']}, gates=gates)


def test_with_gates_a_step_waits_for_every_ack_of_the_step_before():
    _, core = control_core(('a', 'b'))
    core.on_tick(0)
    core.on_tick(DT_NS)
    assert core.on_input('hull', 0, {'hull.heave_rate_m_s': 0.0}) == []
    assert core.on_ack('a', 0) == []
    assert core.on_ack('someone_else', 0) == []          # not gated: ignored
    assert [k for k, _ in core.on_ack('b', 0)] == [1]


@pytest.mark.parametrize('order', ['command, ack, tick', 'tick, command, ack',
                                   'ack before input'])
def test_a_command_before_the_ack_of_step_n_applies_from_step_n_plus_1(order):
    """Whatever the arrival order of tick, input and ack, a command received before the ack
    of t(n) is applied just before step n + 1, one received after it just before n + 2."""
    control, core = control_core()
    applied = []
    core.on_tick(0)
    core.on_ack('autopilot', 0)
    core.on_tick(DT_NS)
    core.on_input('hull', 0, {'hull.heave_rate_m_s': 0.0})
    assert core.n == 1
    sample = {'hull.heave_rate_m_s': 0.0}
    if order == 'command, ack, tick':
        core.on_input('hull', DT_NS, sample)
        assert core.command(lambda k: applied.append(('recovery', k))) == 2
        core.on_ack('autopilot', DT_NS)
        core.on_tick(2 * DT_NS)
    elif order == 'tick, command, ack':
        core.on_tick(2 * DT_NS)
        core.on_input('hull', DT_NS, sample)
        assert core.n == 1                                # held for the ack
        core.command(lambda k: applied.append(('recovery', k)))
        core.on_ack('autopilot', DT_NS)
    else:
        core.command(lambda k: applied.append(('recovery', k)))
        core.on_ack('autopilot', DT_NS)
        core.on_tick(2 * DT_NS)
        core.on_input('hull', DT_NS, sample)
    assert core.n == 2 and applied == [('recovery', 2)]
    core.command(lambda k: applied.append(('late', k)))   # after the ack of t(1): from step 3
    core.on_tick(3 * DT_NS)
    core.on_input('hull', 2 * DT_NS, sample)
    assert core.n == 2 and applied == [('recovery', 2)]
    core.on_ack('autopilot', 2 * DT_NS)
    assert core.n == 3 and applied == [('recovery', 2), ('late', 3)]


def test_without_gates_a_command_applies_from_the_next_step():
    _, core = control_core(gates=())
    applied = []
    core.on_tick(0)
    assert core.command(lambda k: applied.append(k)) == 1
    core.on_tick(DT_NS)
    assert applied == []                                  # step 1 still waits for its input
    core.on_input('hull', 0, {'hull.heave_rate_m_s': 0.0})
    assert applied == [1] and core.n == 1


def test_bad_stamps_and_steps_are_refused():
    core = LockstepCore(build()[0], DT, {})
    with pytest.raises(ValueError, match='multiple'):
        core.on_tick(DT_NS // 2)
    with pytest.raises(TwinConfigError, match='whole number'):
        dt_ns_of(1e-10)
