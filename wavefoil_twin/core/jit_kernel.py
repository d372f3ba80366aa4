"""The decorator of the steppers' compiled kernels (core/control_kernel.py, foil_kernel.py,
helm_kernel.py, hold_kernel.py, hull_kernel.py, macro_kernel.py, plane_kernel.py,
pto_kernel.py, sea_kernel.py, wave_kernel.py).

numba ``njit`` with its on-disk cache: machine code is compiled on the first run and loaded on
every later one. numba keeps the cache in ``__pycache__`` next to the source when that is
writable, else in the user's cache directory (``~/.cache/numba``, e.g. for a read-only colcon
or pip install), or under ``NUMBA_CACHE_DIR`` when set. Where none is writable the kernels are
compiled in every process instead (correct, only slower to start).

numba checks a cached kernel against its own file only, and the kernels call each other
across files (hold_kernel uses foil_kernel's |C(k)|, wave_kernel hull_kernel's ramp): after
an edit of one kernel file the others would load machine code built on its old version. So
the in-tree cache is stamped with a hash of every kernel file, and cleared when that changes
(``clear_stale_cache``). An installed package rewrites its files on every install, which numba
sees by itself.
"""
from __future__ import annotations

import hashlib
from pathlib import Path

from numba import njit

KERNEL_FILES = ('control_kernel.py', 'foil_kernel.py', 'helm_kernel.py', 'hold_kernel.py',
                'hull_kernel.py', 'jit_kernel.py', 'macro_kernel.py', 'plane_kernel.py',
                'pto_kernel.py', 'sea_kernel.py', 'wave_kernel.py')
STAMP_PREFIX = 'kernels-'
STAMP_SUFFIX = '.stamp'


def sources_hash(folder: Path, names=KERNEL_FILES) -> str:
    """16 hex digits of SHA-256 over the names and bytes of the kernel files in ``folder``."""
    h = hashlib.sha256()
    for name in names:
        path = folder / name
        h.update(name.encode())
        h.update(path.read_bytes() if path.exists() else b'')
    return h.hexdigest()[:16]


def clear_stale_cache(cache_dir: Path, stamp: str, names=KERNEL_FILES) -> bool:
    """Remove numba's index and data files (``*.nbi``, ``*.nbc``) of the kernel modules in
    ``cache_dir`` unless it holds the stamp file of ``stamp``; then write that stamp. Returns
    whether it cleared. A ``cache_dir`` that cannot be written is left alone (False)."""
    marker = cache_dir / f'{STAMP_PREFIX}{stamp}{STAMP_SUFFIX}'
    if marker.exists():
        return False
    stems = tuple(Path(n).stem + '.' for n in names)
    try:
        cache_dir.mkdir(exist_ok=True)      # a fresh tree: stamp it before numba fills it
        for path in cache_dir.iterdir():
            old_stamp = path.name.startswith(STAMP_PREFIX) and path.suffix == STAMP_SUFFIX
            cached = path.suffix in ('.nbi', '.nbc') and path.name.startswith(stems)
            if old_stamp or cached:
                path.unlink(missing_ok=True)
        marker.touch()
    except OSError:                 # read-only tree: numba uses the user cache instead
        return False
    return True


_HERE = Path(__file__).resolve().parent
clear_stale_cache(_HERE / '__pycache__', sources_hash(_HERE))


def kernel(func):
    """``njit(cache=True)`` of ``func``, or plain ``njit`` where no cache directory is writable."""
    try:
        return njit(cache=True)(func)
    except RuntimeError:            # numba: "cannot cache function ...: no locator available"
        return njit(func)
