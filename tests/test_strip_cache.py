"""The hull coefficient table is computed once per hull: in memory per process and, for a
graph run, once per run on disk (sim.model.strip_theory)."""
import numpy as np

from wavefoil_twin.sim import model
from wavefoil_twin.sim.config import load_config
from wavefoil_twin.sim.runs import simulate


def fresh(cfg):
    model._STRIPS.clear()
    return cfg


def test_a_process_builds_a_hull_table_once():
    cfg = fresh(load_config('fleur'))
    a, b = model.build_vessel(cfg), model.build_vessel(cfg)
    assert a.strip is b.strip
    other = load_config('fleur', ['environment.rho_kg_m3=1025.0'])
    assert model.build_vessel(other).strip is not a.strip


def test_the_table_file_is_what_a_node_reads(tmp_path):
    """A second process (memory cache empty) takes the table from the file: a table changed in
    the file comes back changed, so it was read, not computed again."""
    cfg = fresh(load_config('fleur'))
    built = model.strip_theory(cfg, cache_dir=tmp_path)
    [file] = tmp_path.glob('strip_*.npz')
    with np.load(file) as data:
        stored = dict(data)
    assert np.array_equal(stored['a3'], built.a3) and np.array_equal(stored['b3'], built.b3)
    fresh(cfg)
    with model.strip_cache_dir(tmp_path):
        again = model.build_vessel(cfg).strip
    assert again is not built
    assert np.array_equal(again.a3, built.a3) and again._radiation_rows == built._radiation_rows
    np.savez(file, **{**stored, 'a3': 2.0 * stored['a3']})
    fresh(cfg)
    assert np.array_equal(model.strip_theory(cfg, cache_dir=tmp_path).a3, 2.0 * built.a3)


def test_a_table_held_in_memory_is_written_to_a_folder_that_lacks_it(tmp_path):
    """A second graph run from one process: the launcher finds the table in memory, and its
    run's folder, which the nodes read, still gets the file (the same table, not computed
    again)."""
    cfg = fresh(load_config('fleur'))
    built = model.strip_theory(cfg)
    assert not list(tmp_path.glob('*'))
    with model.strip_cache_dir(tmp_path / 'run1'):
        assert model.build_vessel(cfg).strip is built
    [file] = (tmp_path / 'run1').glob('strip_*.npz')
    with np.load(file) as data:
        stored = dict(data)
    assert np.array_equal(stored['a3'], built.a3) and np.array_equal(stored['b3'], built.b3)
    assert np.array_equal(stored['wave_coefficient'], built.wave_table.coefficients_kg_m)
    assert np.array_equal(stored['wave_tau'], built.wave_table.tau)
    fresh(cfg)
    with model.strip_cache_dir(tmp_path / 'run1'):
        again = model.strip_theory(cfg)
    assert again is not built and again._radiation_rows == built._radiation_rows
    np.savez(file, **{**stored, 'a3': 2.0 * stored['a3']})    # read, not computed again:
    fresh(cfg)
    with model.strip_cache_dir(tmp_path / 'run1'):
        assert np.array_equal(model.strip_theory(cfg).a3, 2.0 * built.a3)


def test_a_folder_that_cannot_be_written_is_said_once(tmp_path, caplog):
    """A cache below a file cannot be written: one warning, not one per build of the vessel
    (a sweep's every case, the summary's second call)."""
    cfg = fresh(load_config('fleur'))
    (tmp_path / 'taken').write_text('a file')
    with model.strip_cache_dir(tmp_path / 'taken' / 'cache'), caplog.at_level('WARNING'):
        for _ in range(3):
            model.build_vessel(cfg)
    file = tmp_path / 'taken' / 'cache' / f'strip_{model.strip_key(cfg)}.npz'
    said = [r.getMessage() for r in caplog.records if 'hull table not cached' in r.getMessage()]
    assert len(said) == 1 and said[0].startswith(f'hull table not cached in {file}: ')


def test_a_table_file_of_other_stations_is_not_used(tmp_path):
    cfg = fresh(load_config('fleur'))
    built = model.strip_theory(cfg, cache_dir=tmp_path)
    [file] = tmp_path.glob('strip_*.npz')
    with np.load(file) as data:
        stored = dict(data)
    np.savez(file, **{**stored, 'a3': 2.0 * stored['a3'],
                      'stations_beam_m': 1.1 * stored['stations_beam_m']})
    fresh(cfg)
    assert np.array_equal(model.strip_theory(cfg, cache_dir=tmp_path).a3, built.a3)


def test_a_run_on_a_table_read_back_is_bit_identical(tmp_path):
    cfg = fresh(load_config('fleur', ['simulation.duration_s=3']))
    ts_fresh, _ = simulate(cfg)
    model.strip_theory(fresh(cfg), cache_dir=tmp_path)
    fresh(cfg)
    with model.strip_cache_dir(tmp_path):
        ts_read, _ = simulate(cfg)
    assert ts_fresh.values.tobytes() == ts_read.values.tobytes()      # NaN commands too


def test_a_table_of_an_outer_cache_folder_is_read_and_copied_inward(tmp_path):
    """The graph launcher reads a later run's table from the shared folder (outer block) and
    gives its nodes a copy in the run's folder (inner block)."""
    shared, run = tmp_path / 'shared', tmp_path / 'run'
    cfg = fresh(load_config('fleur'))
    built = model.strip_theory(cfg, cache_dir=shared)
    [file] = shared.glob('strip_*.npz')
    with np.load(file) as data:
        stored = dict(data)
    np.savez(file, **{**stored, 'a3': 2.0 * stored['a3']})
    fresh(cfg)
    with model.strip_cache_dir(shared), model.strip_cache_dir(run):
        read = model.strip_theory(cfg)
    fresh(cfg)                    # no doubled table left in memory for later tests
    assert np.array_equal(read.a3, 2.0 * built.a3)            # read, not computed
    [copy] = run.glob('strip_*.npz')
    assert copy.name == file.name
    with np.load(copy) as data:
        assert np.array_equal(data['a3'], 2.0 * built.a3)


def test_the_shared_cache_folder_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv(model.CACHE_ENV, str(tmp_path))
    folder = model.shared_cache_dir()
    assert folder.parent == tmp_path and folder.name.startswith('strip_tables-')
    monkeypatch.setenv(model.CACHE_ENV, '')
    assert model.shared_cache_dir() is None
    monkeypatch.delenv(model.CACHE_ENV)
    monkeypatch.setenv('XDG_CACHE_HOME', str(tmp_path / 'xdg'))
    assert model.shared_cache_dir().parent == tmp_path / 'xdg' / 'wavefoil_twin'


def test_the_console_script_reads_the_table_kept_between_runs(tmp_path):
    """`wavefoil-twin simulate` writes the hull's table into the shared folder, and a later
    run reads it back: a table planted there with a3 5 % larger moves its result."""
    import json
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    env = {**os.environ, model.CACHE_ENV: str(tmp_path / 'cache')}

    def speed() -> float:
        out = subprocess.run([sys.executable, '-m', 'wavefoil_twin.cli.main', 'simulate',
                              'fleur', '--duration', '2', '--json'], cwd=root, env=env,
                             capture_output=True, text=True, timeout=300,
                             stdin=subprocess.DEVNULL)
        assert out.returncode == 0, out.stderr
        return json.loads(out.stdout)['mean_speed_m_s']

    first = speed()
    [file] = (tmp_path / 'cache').glob('strip_tables-*/strip_*.npz')
    assert speed() == first                                   # read back: the same run
    with np.load(file) as data:
        stored = dict(data)
    np.savez(file, **{**stored, 'a3': 1.05 * stored['a3']})
    assert speed() != first
