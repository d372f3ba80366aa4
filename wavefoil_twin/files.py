"""Reading input files and writing results safely.

Inputs (configs, missions, sweeps) are read as bounded UTF-8 YAML: a file larger than
``MAX_INPUT_BYTES``, an alias tree that expands past ``MAX_YAML_NODES`` nodes (a "billion
laughs" file) or a key given twice is refused with a one-line message naming the file.
Results are written atomically (a temporary file in the same directory, then a rename), so a
reader never sees half a file and an interrupted write leaves the earlier file whole; JSON is
strict (no bare NaN: non-finite floats become null) with real booleans.
"""
from __future__ import annotations

import contextlib
import json
import math
import os
import re
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from wavefoil_twin.errors import TwinConfigError

MAX_INPUT_BYTES = 1 << 20          # 1 MiB: the largest shipped input is a few kB
MAX_YAML_NODES = 100_000           # scalars + collections after alias expansion
MAX_LABEL_CHARS = 80


class _StrictLoader(yaml.SafeLoader):
    """Safe YAML that refuses duplicate mapping keys (YAML 1.2 forbids them)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            if isinstance(key, (list, dict)):
                continue               # unhashable keys: let the base class report them
            if key in seen:
                raise TwinConfigError(f'key {str(key)[:60]!r} is given twice '
                                      f'(line {key_node.start_mark.line + 1})')
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def _expanded_size(node, memo: dict) -> int:
    """Number of nodes ``node`` stands for once every alias is expanded (memoised per node)."""
    got = memo.get(id(node))
    if got is not None:
        return got
    memo[id(node)] = 1                 # a recursive alias counts once instead of looping
    if isinstance(node, yaml.MappingNode):
        size = 1 + sum(_expanded_size(k, memo) + _expanded_size(v, memo) for k, v in node.value)
    elif isinstance(node, yaml.SequenceNode):
        size = 1 + sum(_expanded_size(v, memo) for v in node.value)
    else:
        size = 1
    memo[id(node)] = size
    return size


def parse_yaml(text: str, source: str) -> Any:
    """Parse YAML ``text`` (bounded, no duplicate keys); errors name ``source``."""
    loader = _StrictLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        size = _expanded_size(node, {})
        if size > MAX_YAML_NODES:
            raise TwinConfigError(f'{source}: expands to {size} YAML nodes through aliases '
                                  f'(at most {MAX_YAML_NODES} allowed)')
        return loader.construct_document(node)
    except TwinConfigError as exc:
        msg = str(exc)
        raise TwinConfigError(msg if msg.startswith(source) else f'{source}: {msg}') from None
    except yaml.YAMLError as exc:
        where = getattr(exc, 'problem_mark', None)
        line = f' (line {where.line + 1})' if where is not None else ''
        problem = getattr(exc, 'problem', None) or type(exc).__name__
        raise TwinConfigError(f'{source}: not valid YAML{line}: {problem}') from None
    except ValueError as exc:          # a scalar its constructor refuses (2020-13-45, 10**5000)
        raise TwinConfigError(f'{source}: not valid YAML: {str(exc)[:80]}') from None
    except RecursionError:
        raise TwinConfigError(f'{source}: nested too deeply') from None
    finally:
        loader.dispose()


def read_text_file(path: str | Path, what: str) -> str:
    """The UTF-8 text of an input file, at most ``MAX_INPUT_BYTES``; one-line errors."""
    p = Path(path)
    try:
        size = p.stat().st_size
        if not p.is_file():
            raise TwinConfigError(f'{what} {_shown(p)} is not a file')
        if size > MAX_INPUT_BYTES:
            raise TwinConfigError(f'{what} {_shown(p)} has {size} bytes '
                                  f'(at most {MAX_INPUT_BYTES} allowed)')
        data = p.read_bytes()
    except OSError as exc:
        raise TwinConfigError(f'{what} {_shown(p)} cannot be read: '
                              f'{exc.strerror or type(exc).__name__}') from None
    try:
        return data.decode('utf-8')
    except UnicodeDecodeError as exc:
        raise TwinConfigError(f'{what} {_shown(p)} is not UTF-8 text '
                              f'(byte {exc.start})') from None


def load_yaml_file(path: str | Path, what: str = 'file') -> Any:
    """Read and parse a bounded YAML input file (see the module docstring)."""
    return parse_yaml(read_text_file(path, what), _shown(Path(path)))


def load_yaml_mapping(path: str | Path, what: str = 'file') -> dict:
    """A YAML input file whose top level is a mapping (an empty file gives {})."""
    data = load_yaml_file(path, what)
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise TwinConfigError(f'{_shown(Path(path))}: top level must be a mapping, '
                              f'got {type(data).__name__}')
    return data


def _shown(p: Path) -> str:
    """A path for a message, cut to a readable length."""
    s = str(p)
    return repr(s if len(s) <= 120 else s[:57] + '...' + s[-60:])


def json_ready(obj: Any) -> Any:
    """``obj`` as plain JSON values: non-finite floats -> None, numpy scalars and arrays ->
    Python numbers and lists, bools stay bools, paths and other objects -> str."""
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, int):
        return obj
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, Mapping):
        return {str(k): json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_ready(v) for v in obj]
    item = getattr(obj, 'item', None)            # numpy scalar
    if callable(item) and getattr(obj, 'shape', None) == ():
        return json_ready(item())
    tolist = getattr(obj, 'tolist', None)        # numpy array
    if callable(tolist):
        return json_ready(tolist())
    return str(obj)


def to_json(obj: Any, indent: int | None = 2) -> str:
    """Strict JSON text of ``obj`` (see ``json_ready``)."""
    return json.dumps(json_ready(obj), indent=indent, allow_nan=False)


def write_bytes_atomic(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same directory + rename."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f'.{p.name}.', suffix='.tmp', dir=p.parent)
    try:
        os.fchmod(fd, 0o666 & ~_umask())      # mkstemp's 0600 would hide results from others
        with os.fdopen(fd, 'wb') as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return p


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path: str | Path):
    """A temporary path beside ``path`` to write to; renamed onto ``path`` when the block ends
    without an exception, removed otherwise (for writers that take a file name: csv, plots)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(f'.{p.name}.{os.getpid()}.tmp{p.suffix}')
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, p)
    finally:
        tmp.unlink(missing_ok=True)


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) atomically; see ``write_bytes_atomic``."""
    return write_bytes_atomic(path, text.encode('utf-8'))


def write_json(path: str | Path, obj: Any) -> Path:
    """Write ``obj`` as strict, indented JSON, atomically."""
    return write_text_atomic(path, to_json(obj) + '\n')


def check_output_dir(path: str | Path, what: str, *, overwrite: bool = False,
                     results: tuple[str, ...] = ()) -> Path:
    """Check an output directory before anything is computed, and return it as a Path.

    Refused (TwinConfigError naming ``what``): a path that is an existing non-directory, a
    directory (or the nearest existing parent) that is not writable, and, unless
    ``overwrite``, a directory that already holds one of ``results`` (an earlier run's files).
    """
    p = Path(path)
    if str(path) == '':
        raise TwinConfigError(f'{what} must not be empty')
    if p.exists() and not p.is_dir():
        raise TwinConfigError(f'{what} {_shown(p)} exists and is not a directory')
    existing = p if p.exists() else next((q for q in p.parents if q.exists()), Path('.'))
    if not existing.is_dir() or not os.access(existing, os.W_OK | os.X_OK):
        raise TwinConfigError(f'{what} {_shown(p)} is not writable '
                              f'({_shown(existing)} does not allow it)')
    if p.is_dir() and not overwrite:
        found = [name for name in results if (p / name).exists()]
        if found:
            raise TwinConfigError(f'{what} {_shown(p)} already holds {", ".join(found)} '
                                  f'(give --overwrite to replace)')
    return p


_UNSAFE = re.compile(r'[^A-Za-z0-9._-]+')


def label(name: str) -> str:
    """A run's name as a file-name label: never a path (no separators, no leading dots)."""
    text = _UNSAFE.sub('_', str(name)).strip('._') or 'run'
    return text[:MAX_LABEL_CHARS]


def label_dir(base: str | Path, name: str, suffix: str = '') -> Path:
    """``base / label(name) + suffix``: a default output directory that stays under ``base``."""
    return Path(base) / (label(name) + suffix)


def unused_dir(path: str | Path) -> Path:
    """``path``, or ``path-2``, ``path-3``, ... the first that does not exist: a default
    directory that is new for each run, also for two runs started in the same second."""
    candidate, k = Path(path), 1
    while candidate.exists():
        k += 1
        candidate = Path(path).with_name(f'{Path(path).name}-{k}')
    return candidate
