"""Print the figures the README quotes, each from the runs that give it.

    python scripts/readme_figures.py convergence   # dt = 0.01 s against 0.001 s, per spring
    python scripts/readme_figures.py restrained    # recovery power and pitch against dt
    python scripts/readme_figures.py friction      # the tank 4.6 friction factor and hull heave
    python scripts/readme_figures.py hybrid        # hybrid speed under way against dt
    python scripts/readme_figures.py mode-change   # propulsion -> recovery -> propulsion vs dt
    python scripts/readme_figures.py wave-resistance  # Michell R_W/R_SW; Table 6.1 with and without
    python scripts/readme_figures.py tank          # Table 6.1, restrained cases: compare trees
    python scripts/readme_figures.py sea-added-resistance  # 5 m head seas: eq. 3.55 against GB
    python scripts/readme_figures.py surging       # 5 m following seas: free against towed

Each section names its config overrides; the README cites the section beside every figure.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.runs import simulate

SPRINGS_NM_PER_RAD = (5, 10, 20, 40)
RESTRAINED = ('hull.surge=locked', 'control.mode=recovery', 'foil.spring_constant_nm_per_rad=40',
              'waves.frequency_hz=0.8', 'waves.amplitude_m=0.3',
              'simulation.duration_s=40', 'simulation.settle_s=20')


def run(*overrides: str) -> dict:
    """The summary of one engine run of FLEUR with ``overrides``."""
    _, summary = simulate(load_config('fleur', list(overrides)))
    return summary


def power_w(summary: dict) -> float:
    return sum(p['mean_power_w'] for p in summary['pto'].values())


def convergence() -> None:
    """Mean speed at dt 0.01 s against dt 0.001 s (40 s runs, FLEUR's default sea)."""
    print('spring [N m/rad]  speed dt=0.001 [m/s]  speed dt=0.01 [m/s]  difference')
    for k in SPRINGS_NM_PER_RAD:
        base = ('simulation.duration_s=40', f'foil.spring_constant_nm_per_rad={k}')
        fine = run(*base, 'simulation.dt_s=0.001')['mean_speed_m_s']
        coarse = run(*base, 'simulation.dt_s=0.01')['mean_speed_m_s']
        print(f'{k:16d}  {fine:20.4f}  {coarse:19.4f}  {100 * (coarse / fine - 1):+9.2f} %')


def restrained() -> None:
    """Restrained recovery (tank 4.6: 0.3 m, 0.8 Hz, 40 N m/rad) against the time step."""
    print('dt [s]   power [W]  fwd pitch [deg]')
    for dt in (0.0025, 0.005, 0.01, 0.02, 0.05):
        s = run(*RESTRAINED, f'simulation.dt_s={dt}')
        state = '' if s['complete'] else f'  (stopped: {s["error"]})'
        print(f'{dt:6.4f}  {power_w(s):9.3f}  {s["foils"]["fwd"]["pitch_amplitude_deg"]:15.3f}'
              f'{state}')


def friction() -> None:
    """Removing the 100 N s/m PTO friction in the restrained case: power and hull heave."""
    with_f = run(*RESTRAINED)
    without = run(*RESTRAINED, 'pto.friction_damping_n_s_m=0')
    print(f'power: {power_w(with_f):.3f} W with friction, {power_w(without):.3f} W without '
          f'(x{power_w(without) / power_w(with_f):.2f})')
    print(f'hull heave amplitude: {with_f["heave_amplitude_m"]:.4f} m -> '
          f'{without["heave_amplitude_m"]:.4f} m')
    for f in with_f['foils']:
        a = with_f['foils'][f]['relative_heave_amplitude_m']
        b = without['foils'][f]['relative_heave_amplitude_m']
        print(f'{f} relative heave amplitude: {a:.4f} m -> {b:.4f} m ({100 * (b / a - 1):+.0f} %)')


def hybrid() -> None:
    """Hybrid mode under way (150 N s/m generator damping, 60 s): mean speed against dt."""
    speeds = {dt: run('control.mode=hybrid', 'control.pto_damping_n_s_m=150',
                      f'simulation.dt_s={dt}')['mean_speed_m_s']
              for dt in (0.001, 0.0025, 0.005, 0.01)}
    for dt, u in speeds.items():
        print(f'dt {dt:6.4f} s: {u:.4f} m/s ({100 * (u / speeds[0.001] - 1):+.2f} % '
              f'against dt 0.001 s)')


MODE_CHANGE = """name: mode_change
vessel: fleur
settle_s: 10.0
legs:
  - {name: sail, duration_s: 30, sea: {type: regular, frequency_hz: 0.65, amplitude_m: 0.06},
     command: {mode: propulsion}}
  - {name: recover, duration_s: 30, sea: {type: regular, frequency_hz: 0.65, amplitude_m: 0.06},
     command: {mode: recovery}}
  - {name: sail again, duration_s: 30, sea: {type: regular, frequency_hz: 0.65,
     amplitude_m: 0.06}, command: {mode: propulsion}}
report: {plots: false, csv: false, predict: false}
"""


def mode_change() -> None:
    """A mission that locks and frees the foils' heave twice, through the CLI, against dt."""
    with tempfile.TemporaryDirectory() as tmp:
        mission = Path(tmp) / 'mode_change.yaml'
        mission.write_text(MODE_CHANGE)
        for dt in (0.01, 0.02, 0.03):
            done = subprocess.run(
                [sys.executable, '-m', 'wavefoil_twin.cli.main', 'mission', str(mission),
                 '--set', f'simulation.dt_s={dt}', '--no-predict', '--json',
                 '--out', str(Path(tmp) / f'dt{dt}')],
                capture_output=True, text=True, timeout=600)
            if done.returncode not in (0, 3):
                print(f'dt {dt:.2f} s: exit {done.returncode}: {done.stderr.strip()[-200:]}')
                continue
            summary = json.loads(done.stdout)
            legs = ', '.join(f"{leg['name']} {leg['mean_speed_m_s']:.3f} m/s"
                             for leg in summary['legs'])
            status = 'complete' if summary.get('complete') else 'stopped (non-finite)'
            print(f'dt {dt:.2f} s: {status}; {legs}')


def wave_resistance() -> None:
    """Michell's R_W against the friction R_SW on the shipped hulls; Table 6.1 with and
    without it."""
    import math

    from wavefoil_twin.core.resistance import still_water_resistance_n, wave_resistance_n
    from wavefoil_twin.sim.model import build_vessel
    for name in ('fleur', 'autonaut5m'):
        hull = build_vessel(load_config(name)).hull
        length = hull.resistance.length_m
        ratios = []
        for fn in (0.1, 0.2, 0.3, 0.4):
            u = fn * math.sqrt(hull.g_m_s2 * length)
            ratio = wave_resistance_n(u, hull.resistance) / still_water_resistance_n(
                u, hull.resistance)
            ratios.append(f'Fn {fn}: {ratio:.3f}')
        print(f'{name}: R_W/R_SW ' + ', '.join(ratios))
    for k in SPRINGS_NM_PER_RAD:
        spring = f'foil.spring_constant_nm_per_rad={k}'
        u0 = run(spring, 'hull.wave_resistance=none')['mean_speed_m_s']
        u1 = run(spring)['mean_speed_m_s']
        print(f'k {k} N m/rad: {u0:.4f} m/s without R_W, {u1:.4f} m/s with '
              f'({100 * (u1 / u0 - 1):+.2f} %)')


def tank() -> None:
    """Table 6.1 (speed, flapping phases per spring), the restrained recovery cases and
    following 0.6 Hz: run it in two checkouts to compare them."""
    for k in SPRINGS_NM_PER_RAD:
        s = run(f'foil.spring_constant_nm_per_rad={k}')
        print(f"k {k} N m/rad: speed {s['mean_speed_m_s']:.4f} m/s, flapping phase fwd "
              f"{s['foils']['fwd']['flapping_phase_deg']:.2f} aft "
              f"{s['foils']['aft']['flapping_phase_deg']:.2f} deg")
    for f_hz, a_m in ((0.8, 0.3), (0.65, 0.06), (1.0, 0.1)):
        s = run(*RESTRAINED, f'waves.frequency_hz={f_hz}', f'waves.amplitude_m={a_m}')
        print(f"restrained {f_hz} Hz {a_m} m: power {power_w(s):.4f} W, fwd foil pitch "
              f"{s['foils']['fwd']['pitch_amplitude_deg']:.3f} deg, heave "
              f"{s['heave_amplitude_m']:.4f} m")
    s = run('waves.heading=following', 'waves.frequency_hz=0.6')
    print(f"following 0.6 Hz: speed {s['mean_speed_m_s']:.4f} m/s")


HEAD_SEA = ('waves.type=jonswap', 'waves.gamma=3.3', 'waves.n_components=150', 'waves.seed=18',
            'control.mode=propulsion', 'waves.heading=head', 'simulation.settle_s=45',
            'simulation.duration_s=120', 'simulation.dt_s=0.02')


def sea_added_resistance() -> None:
    """config/autonaut.yaml in short head-sea runs with eq. 3.55 (joosen) and with the
    relative-motion form (gerritsma_beukelman); the bare hull's sigma_aw at Fn 0.2."""
    import math

    from wavefoil_twin.core.added_resistance import added_resistance_per_amplitude2
    from wavefoil_twin.sim.model import build_vessel
    for hs_m, tp_s in ((2.5, 5.0), (1.0, 5.0), (2.5, 7.0), (1.0, 3.0), (0.5, 7.0)):
        cells = []
        for method in ('joosen', 'gerritsma_beukelman'):
            _, s = simulate(load_config('autonaut', [
                *HEAD_SEA, f'waves.significant_height_m={hs_m}', f'waves.peak_period_s={tp_s}',
                f'hull.head_added_resistance={method}']))
            cells.append(f"{method} {s['mean_speed_m_s']:.3f} m/s, R_aw "
                         f"{s['mean_added_resistance_n']:.0f} N" if s['complete']
                         else f"{method} {s['error']}")
        print(f'Hs {hs_m} m Tp {tp_s} s: ' + '; '.join(cells))
    vessel = build_vessel(load_config('autonaut'))
    strip, hull = vessel.strip, vessel.hull
    length_m, beam_m = strip.stations.length_m, float(max(strip.stations.beam_m))
    norm = strip.rho * strip.g * beam_m ** 2 / length_m
    speed = 0.2 * math.sqrt(strip.g * length_m)
    sigma = {lam: added_resistance_per_amplitude2(
        strip, hull, {}, omega_rad_s=math.sqrt(strip.g * 2 * math.pi / (lam * length_m)),
        speed_m_s=speed, heading='head') / norm for lam in (0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0)}
    print('bare hull sigma_aw at Fn 0.2 by lambda/L: '
          + ', '.join(f'{lam}: {v:.2f}' for lam, v in sigma.items()))


FOLLOWING_SEA = ('hull.horizontal_plane=held', 'waves.type=jonswap', 'waves.gamma=3.3',
                 'waves.n_components=150', 'waves.seed=18', 'waves.relative_heading_deg=0',
                 'waves.significant_height_m=1.75', 'waves.peak_period_s=5.0',
                 'simulation.dt_s=0.02', 'simulation.duration_s=600', 'simulation.settle_s=200')


def surging() -> None:
    """config/autonaut.yaml in a following sea (Hs 1.75 m, Tp 5 s, heading held, 600 s,
    settled from 200 s): free in surge, then towed at the free run's mean speed; the surge
    balance of each (means over the settled window)."""
    import numpy as np

    from wavefoil_twin.core.signals import HULL, foil_signals
    free = None
    for label in ('free', 'towed'):
        extra = [] if free is None else ['hull.surge=towed',
                                         f"hull.towed_speed_m_s={free['mean_speed_m_s']:.3f}"]
        ts, s = simulate(load_config('autonaut', [*FOLLOWING_SEA, *extra]))
        free = free or s
        sel = ts.t_s >= s['settle_s']
        u = ts[HULL.surge_speed_m_s][sel]
        thrust = sum(float(ts[foil_signals(f).force_x_n][sel].mean()) for f in s['foils'])
        print(f"{label}: speed {u.mean():.3f} m/s (std {u.std():.2f}, {u.min():.2f} to "
              f"{u.max():.2f}, above 3 m/s {100 * np.mean(u > 3.0):.0f} % of the time); "
              f"mean wave surge force {ts[HULL.wave_surge_force_n][sel].mean():.1f} N, "
              f"resistance {ts[HULL.resistance_n][sel].mean():.1f} N, foils' net force_x "
              f"{thrust:.1f} N; surging {s['validity']['surging']['value']:.2f}")
    print(free['validity']['surf_riding']['note'])


SECTIONS = {'convergence': convergence, 'restrained': restrained, 'friction': friction,
            'hybrid': hybrid, 'mode-change': mode_change, 'wave-resistance': wave_resistance,
            'tank': tank, 'sea-added-resistance': sea_added_resistance, 'surging': surging}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('section', nargs='+', choices=sorted(SECTIONS))
    for name in parser.parse_args(argv).section:
        print(f'== {name}: {SECTIONS[name].__doc__}')
        SECTIONS[name]()
    return 0


if __name__ == '__main__':
    sys.exit(main())
