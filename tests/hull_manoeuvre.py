"""A manoeuvre of the 5 m hull stepper alone, recorded before its horizontal plane was compiled
(tests/test_plane_kernel.py compares with ``data/hull_manoeuvre.npz``).

Only modules that 546b16b had are imported, so that checkout can record the file:
``PYTHONPATH=<546b16b checkout> python tests/hull_manoeuvre.py``.
"""
from pathlib import Path

import numpy as np

import wavefoil_twin
from wavefoil_twin.core.waves import SeaState
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.model import build_vessel

GOLDEN = Path(__file__).parent / 'data' / 'hull_manoeuvre.npz'
MANOEUVRES = {
    'regular': ['waves.relative_heading_deg=135', 'wind.speed_m_s=6',
                'wind.direction_from_deg=70'],
    'jonswap': ['waves.relative_heading_deg=120', 'waves.type=jonswap', 'waves.n_components=30',
                'waves.significant_height_m=1.0', 'waves.peak_period_s=5.0'],
}


def _hull(case: str):
    steppers = build_vessel(load_config('autonaut5m', MANOEUVRES[case])).steppers
    return next(s for s in steppers if s.name == 'hull')


def manoeuvre_names(case: str) -> list[str]:
    """The columns of ``manoeuvre``: the hull's outputs, sorted."""
    return sorted(_hull(case).output_signals)


def manoeuvre(case: str, steps: int = 300) -> np.ndarray:
    """The hull stepper alone (foil inputs zero) for ``steps`` steps of 0.02 s: rudder 0.12
    rad from step 50, a current from step 100, a crossfade to another oblique regular sea
    from step 150, the rudder to -0.2 rad at step 250; every output per step
    (``manoeuvre_names``)."""
    hull = _hull(case)
    inputs = {name: 0.0 for name in hull.input_signals}
    rows, t, dt = [], 0.0, 0.02
    for i in range(steps):
        if i in (50, 250):
            inputs = {**inputs, 'control.rudder_angle_rad': 0.12 if i == 50 else -0.2}
        if i == 100:
            hull.set_current((0.2, -0.1), t)
        if i == 150:
            hull.set_sea_state(SeaState.regular(amplitude_m=0.3, frequency_hz=0.35,
                                                heading='head', axis_rad=0.7), t, 2.0)
        out = hull.step(t, dt, inputs)
        rows.append([out[name] for name in sorted(out)])
        t += dt
    return np.array(rows)


if __name__ == '__main__':
    GOLDEN.parent.mkdir(exist_ok=True)
    np.savez_compressed(GOLDEN, **{case: manoeuvre(case) for case in MANOEUVRES})
    print(f'wrote {GOLDEN} with {Path(wavefoil_twin.__file__).parent}')
