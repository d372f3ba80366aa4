"""The engine's compiled path (sim/fused.py, core/macro_kernel.py) gives the Python loop's
doubles: runs of macro steps in one compiled call, the switch between the two paths, the
failure report, the rows kept (RowStore.extend) and the progress and stop hooks."""
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import yaml

from wavefoil_twin.core.signals import CONTROL
from wavefoil_twin.sim import engine
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.fused import CHUNK_STEPS, FusedSteps
from wavefoil_twin.sim.model import build_vessel

ROOT = Path(__file__).resolve().parents[1]
# (config, --set overrides, dt [s]): FLEUR's three modes in head and following seas, the 5 m
# vessel turning in an oblique regular sea and running in an irregular one
CASES = {
    'propulsion': ('fleur', ['control.mode=propulsion'], 0.01),
    'recovery': ('fleur', ['control.mode=recovery'], 0.01),
    'hybrid': ('fleur', ['control.mode=hybrid', 'control.speed_setpoint_m_s=0.3'], 0.01),
    'following': ('fleur', ['control.mode=propulsion', 'waves.heading=following'], 0.01),
    'following recovery': ('fleur', ['control.mode=recovery', 'waves.heading=following'],
                           0.01),
    'manoeuvring': ('autonaut5m', ['waves.relative_heading_deg=135', 'rudder.angle_deg=10'],
                    0.015),
    'irregular': ('autonaut5m', ['waves.type=jonswap', 'waves.significant_height_m=1.75',
                                 'waves.peak_period_s=5'], 0.015),
}


def _steppers(case):
    config, sets, dt_s = CASES[case]
    return build_vessel(load_config(config, sets)).steppers, dt_s


def _python(steppers, duration_s, dt_s, **kw):
    """The Python loop: a hook before every step keeps the engine off the compiled path."""
    return engine.run(steppers, duration_s, dt_s, before_step=lambda n, t: None, **kw)


@pytest.mark.parametrize('case', list(CASES))
def test_the_compiled_path_gives_the_python_loops_doubles(case):
    steppers, dt_s = _steppers(case)
    names = sorted(engine.merged_initial(steppers))
    assert FusedSteps.of(steppers, names).args() is not None     # the path is taken
    compiled = engine.run(steppers, 12.0, dt_s)
    python = _python(_steppers(case)[0], 12.0, dt_s)
    assert compiled.complete and python.complete
    assert compiled.names == python.names
    assert compiled.t_s.tobytes() == python.t_s.tobytes()
    assert compiled.values.tobytes() == python.values.tobytes()   # NaN and -0.0 included


def test_switching_between_the_paths_keeps_the_doubles():
    """A stepper that needs Python for a while (compiled_step None) sends those steps through
    the Python loop; the runs on either side stay compiled."""
    steppers, dt_s = _steppers('hybrid')
    control = next(s for s in steppers if s.name == 'control')
    compiled_step = control.compiled_step
    calls = []

    def stop():                     # asked before every run of compiled steps
        calls.append(len(calls))
        return False
    control.compiled_step = lambda: None if len(calls) in (2, 3) else compiled_step()
    mixed = engine.run(steppers, 30.0, dt_s, stop=stop)
    python = _python(_steppers('hybrid')[0], 30.0, dt_s)
    assert mixed.values.tobytes() == python.values.tobytes()


def test_a_non_finite_state_fails_the_compiled_run_as_it_fails_the_python_loop():
    def poisoned(path):
        steppers, dt_s = _steppers('propulsion')
        hull = next(s for s in steppers if s.name == 'hull')
        n_poison = 2 * CHUNK_STEPS + 1

        def poison():
            hull.y[3] = math.nan
        if path == 'python':
            return engine.run(steppers, 20.0, dt_s,
                              before_step=lambda n, t: poison() if n == n_poison else None)
        starts = []

        def stop():
            starts.append(1)
            if len(starts) == 3:    # before step 2 x CHUNK_STEPS + 1
                poison()
            return False
        return engine.run(steppers, 20.0, dt_s, stop=stop)
    compiled, python = poisoned('compiled'), poisoned('python')
    assert not compiled.complete
    assert compiled.error == python.error
    assert compiled.error.startswith('hull: state non-finite at t=10.010 s')
    assert compiled.values.tobytes() == python.values.tobytes()   # the rows before it kept


def test_progress_and_stop_come_between_runs_of_steps():
    steppers, dt_s = _steppers('propulsion')
    seen = []
    ts = engine.run(steppers, 25.0, dt_s, progress=seen.append,
                    stop=lambda: len(seen) >= 3)
    assert seen == pytest.approx([5.0, 10.0, 15.0])
    assert not ts.complete and ts.error == engine.INTERRUPTED
    assert ts.t_s[-1] == pytest.approx(15.0)


def test_the_compiled_rows_thin_out_as_appended_rows_do():
    steppers, dt_s = _steppers('propulsion')
    compiled = engine.run(steppers, 12.0, dt_s, keep_rows=100)
    python = _python(_steppers('propulsion')[0], 12.0, dt_s, keep_rows=100)
    assert compiled.t_s.size < 200
    assert compiled.t_s.tobytes() == python.t_s.tobytes()
    assert compiled.values.tobytes() == python.values.tobytes()


@pytest.mark.parametrize('keep_rows, chunk_rows', [(2, 1), (3, 2), (8, 5), (16, 4), (7, 7)])
def test_row_store_extend_keeps_what_appends_keep(keep_rows, chunk_rows):
    rng = np.random.default_rng(keep_rows * 10 + chunk_rows)
    for _ in range(40):
        n = int(rng.integers(1, 80))
        t, v = np.arange(n, dtype=float), rng.normal(size=(n, 3))
        one, many = (engine.RowStore(['a', 'b', 'c'], keep_rows, chunk_rows) for _ in range(2))
        for i in range(n):
            one.append(t[i], tuple(v[i]))
        i = 0
        while i < n:                # batches of random sizes, some rows appended one by one
            m = min(int(rng.integers(0, 12)), n - i)       # 0: an empty run of steps
            if m and rng.random() < 0.3:
                many.append(t[i], tuple(v[i]))
                m = 1
            else:
                many.extend(t[i:i + m], v[i:i + m])
            i += m
        (ta, va), (tb, vb) = one.arrays(), many.arrays()
        assert ta.tobytes() == tb.tobytes() and va.tobytes() == vb.tobytes()
        assert (one.stride, one.given) == (many.stride, many.given)


def test_a_run_ends_after_the_step_its_watched_signal_leaves_its_value():
    """``advance_compiled(until=...)``: a mission leg ends on the step its helm moves on; here
    the controller's mode, commanded between two runs of compiled steps."""
    steppers, dt_s = _steppers('propulsion')
    control = next(s for s in steppers if s.name == 'control')
    loop = engine.JacobiLoop(steppers, dt_s)
    names = sorted(loop.signals)
    starts, rows, single = [], [], []

    def stop():
        starts.append(loop.n)
        if len(starts) == 2:
            control.command(mode='recovery')
        return False
    mode = loop.signals[CONTROL.mode]
    error = loop.advance_compiled(
        5 * CHUNK_STEPS, names, row=lambda n, s: single.append(n),
        rows=lambda n, t, v: rows.append((n, len(t))), stop=stop, until=(CONTROL.mode, mode))
    assert error is None and not single
    assert rows == [(1, CHUNK_STEPS), (CHUNK_STEPS + 1, 1)]
    assert loop.n == CHUNK_STEPS + 1 and loop.signals[CONTROL.mode] != mode


def test_the_steppers_load_their_compiled_steps_when_built():
    """A node's first step has a deadline: building the vessel loads (on a first run
    compiles) every whole step, so none is compiled or loaded inside a step."""
    code = textwrap.dedent('''
        from wavefoil_twin.core import (control_kernel, foil_kernel, helm_kernel, hull_kernel,
                                        pto_kernel, wave_kernel)
        from wavefoil_twin.core.helm import HelmParams, HelmStepper
        from wavefoil_twin.sim.config import load_config
        from wavefoil_twin.sim.model import build_vessel
        kernels = (wave_kernel, hull_kernel, foil_kernel, pto_kernel, control_kernel,
                   helm_kernel)
        assert not any(k.whole_step.signatures for k in kernels)
        build_vessel(load_config('fleur'))
        HelmStepper(HelmParams(max_rudder_rad=0.5, max_rudder_rate_rad_s=0.2), dt_s=0.01)
        print([len(k.whole_step.signatures) for k in kernels])
    ''')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         timeout=300, stdin=subprocess.DEVNULL,
                         env={**os.environ, 'PYTHONPATH': str(ROOT)})
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.split()[-6:] == ['[1,', '1,', '1,', '1,', '1,', '1]']


def _mission_run(cut_s, monkeypatch, compiled):
    """The 24 h benchmark mission with every leg cut to ``cut_s`` of sim and every step
    recorded, on the compiled path or (FusedSteps.of None) the Python loop."""
    from wavefoil_twin.missions.runner import MissionRunner
    from wavefoil_twin.missions.spec import mission_from_dict
    path = ROOT / 'config' / 'missions' / 'bench_24h.yaml'
    data = yaml.safe_load(path.read_text())
    for leg in data['legs']:
        leg['time_limit_s'] = cut_s
        if 'station_keep' in leg:
            leg['station_keep']['duration_s'] = cut_s
    data['record_interval_s'] = 7 * data['dt_s']        # every 7th step: runs cut rows
    data['sea_transition_s'] = 5.0
    calls, progress = [], []
    with monkeypatch.context() as patch:
        if compiled:
            advance = FusedSteps.advance
            patch.setattr(FusedSteps, 'advance',
                          lambda self, *a, **k: calls.append(1) or advance(self, *a, **k))
        else:
            patch.setattr(FusedSteps, 'of', classmethod(lambda cls, steppers, names: None))
        runner = MissionRunner(mission_from_dict(data, source=str(path), base_dir=path.parent),
                               progress=lambda t, label: progress.append((t, label)))
        result = runner.run()
    return result, runner, len(calls), progress


def test_a_mission_on_the_compiled_path_is_the_python_loops(monkeypatch):
    """Transits, station keeping, sea changes (crossfades: Python) and the helm ending each
    leg on its step: the same rows, leg ends and helm logs."""
    compiled, runner, calls, progress = _mission_run(40.0, monkeypatch, compiled=True)
    python, python_runner, _, python_progress = _mission_run(40.0, monkeypatch, compiled=False)
    assert calls > 5                                    # the compiled path was taken
    assert compiled.complete and python.complete
    assert compiled.timeseries.t_s.tobytes() == python.timeseries.t_s.tobytes()
    assert compiled.timeseries.values.tobytes() == python.timeseries.values.tobytes()
    assert progress == python_progress and len(progress) > 10
    assert [(r.t_start_s, r.t_end_s, r.complete) for r in runner.records] == \
        [(r.t_start_s, r.t_end_s, r.complete) for r in python_runner.records]
    helm = next(s for s in runner.steppers if s.name == 'helm')
    python_helm = next(s for s in python_runner.steppers if s.name == 'helm')
    assert helm.leg_log == python_helm.leg_log and helm.station_log == python_helm.station_log


def test_a_kernel_that_raises_keeps_the_steps_before_it(monkeypatch):
    """An exception out of a compiled run ends the steps as a failing stepper does: the
    message returned, the steps the run finished kept (their times are written as they
    finish)."""
    steppers, dt_s = _steppers('propulsion')
    loop = engine.JacobiLoop(steppers, dt_s)
    names = sorted(loop.signals)
    advance, kept = FusedSteps.advance, []

    def three_then_raise(self, args, n_first, n_steps, *rest, **kw):
        advance(self, args, n_first, 3, *rest, **kw)
        raise RuntimeError('control: mode change events not drained')
    monkeypatch.setattr(FusedSteps, 'advance', three_then_raise)
    error = loop.advance_compiled(100, names, row=lambda n, s: None,
                                  rows=lambda n, t, v: kept.append((n, t.copy())))
    assert error == 'control: mode change events not drained'
    assert loop.n == 3 and [n for n, _ in kept] == [1]
    assert kept[0][1].tolist() == [dt_s, 2 * dt_s, 3 * dt_s]
