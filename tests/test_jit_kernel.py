"""The compiled kernels' in-tree cache is cleared when any kernel file changes
(core/jit_kernel.py): numba itself checks a kernel only against its own file."""
from wavefoil_twin.core import jit_kernel


def _tree(tmp_path):
    src = tmp_path / 'core'
    src.mkdir()
    for name in jit_kernel.KERNEL_FILES:
        (src / name).write_text(f'# {name}\n')
    cache = src / '__pycache__'
    cache.mkdir()
    cached = [cache / 'foil_kernel.step-100.py311.nbi', cache / 'hold_kernel.hold-40.py311.nbc']
    other = [cache / 'foil.cpython-311.pyc', cache / 'mine.f-1.py311.nbi']
    for path in cached + other:
        path.write_bytes(b'x')
    return src, cache, cached, other


def test_an_edit_of_any_kernel_file_clears_every_kernels_cache(tmp_path):
    src, cache, cached, other = _tree(tmp_path)
    before = jit_kernel.sources_hash(src)
    assert jit_kernel.clear_stale_cache(cache, before)          # no stamp yet: cleared
    assert not any(p.exists() for p in cached) and all(p.exists() for p in other)
    for path in cached:
        path.write_bytes(b'x')                                  # numba compiles again
    assert not jit_kernel.clear_stale_cache(cache, before)      # same sources: kept
    assert all(p.exists() for p in cached)
    (src / 'foil_kernel.py').write_text('# foil_kernel.py, edited\n')
    after = jit_kernel.sources_hash(src)
    assert after != before
    assert jit_kernel.clear_stale_cache(cache, after)           # a callee changed: cleared
    assert not any(p.exists() for p in cached) and all(p.exists() for p in other)
    stamps = sorted(p.name for p in cache.glob('kernels-*.stamp'))
    assert stamps == [f'kernels-{after}.stamp']


def test_a_fresh_tree_is_stamped_before_numba_fills_it(tmp_path):
    cache = tmp_path / '__pycache__'
    jit_kernel.clear_stale_cache(cache, 'abc')
    assert (cache / 'kernels-abc.stamp').exists()
    (cache / 'pto_kernel.step-1.py311.nbi').write_bytes(b'x')
    assert not jit_kernel.clear_stale_cache(cache, 'abc')
    assert (cache / 'pto_kernel.step-1.py311.nbi').exists()


def test_a_cache_that_cannot_be_written_is_left_alone(tmp_path):
    """Where the tree cannot hold a cache (here the path is a file) nothing is touched and
    numba falls back to the user's cache directory."""
    blocked = tmp_path / '__pycache__'
    blocked.write_bytes(b'not a directory')
    assert not jit_kernel.clear_stale_cache(blocked, 'abc')
    assert blocked.read_bytes() == b'not a directory'
