"""Recording runs as rosbag2 bags and reading them back.

A bag is a directory holding metadata.yaml (rosbag2 version 9) and one MCAP file, storage `mcap`,
serialization `cdr`, so `ros2 bag info`, Foxglove, `rosbags` and the `mcap` library all read it.
Messages are real rclpy message objects serialized by rclpy, stored as exact CDR (canonical_cdr).
As rosbag2 Jazzy writes them: metadata.yaml (and its copy in the MCAP 'rosbag2' metadata record)
says ``ros_distro: jazzy``, and each MCAP channel's metadata holds ``offered_qos_profiles`` and
``topic_type_hash`` (the RIHS01 hash of its type, bags/type_hash.py), the same hash as the topic's
``type_description_hash`` in metadata.yaml. Stamps are in ns of the bag's time base (custom_data
'wavefoil_twin.time_base': 'sim', from 0, or 'utc', start_time + sim time; see BagWriter).
"""
from __future__ import annotations

import csv
import importlib
import os
import re
import shutil
import struct
import tempfile
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import ExitStack
from dataclasses import dataclass
from functools import cache
from io import BytesIO, StringIO
from operator import index
from pathlib import Path
from typing import Any, Self

from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.rosbag2.storage_mcap import Channel, McapWriter, write_channel, write_string
from rosbags.typesys import Stores, get_typestore
from ruamel.yaml import YAML

from wavefoil_twin.bags.check import METADATA, check_bag, check_metadata, shown
from wavefoil_twin.bags.mcap_append import CHUNK_BYTES, appender
from wavefoil_twin.bags.time_shift import stamp_shifter
from wavefoil_twin.bags.type_hash import type_hash
from wavefoil_twin.errors import TwinConfigError
from wavefoil_twin.files import check_output_dir, write_text_atomic
from wavefoil_twin.sim.time_base import UTC, iso_utc

try:
    from rosidl_runtime_py.utilities import get_message
except ImportError:  # rosidl_runtime_py has no pip wheel; this is the same lookup
    def get_message(identifier: str) -> type:
        """Message class for 'pkg/msg/Name'."""
        pkg, kind, name = identifier.split('/')
        return getattr(importlib.import_module(f'{pkg}.{kind}'), name)

ROS_DISTRO = 'jazzy'       # the message packages and typestore this package is built on
# what a bag directory may hold for overwrite=True (.orig: kept by bag_repair)
BAG_FILES = ('metadata.yaml', '.mcap', '.mcap.orig', 'metadata.yaml.orig')


@dataclass(frozen=True)
class TopicSpec:
    """One recorded topic: absolute name, ROS 2 type name and the publisher's offered QoS."""

    name: str
    type_name: str
    qos: QoSProfile | list[Qos]    # rosbags' profiles as read from a bag, when copying one


@cache
def _typestore():
    return get_typestore(Stores.ROS2_JAZZY)


def _message_class(type_name: str) -> type | None:
    try:
        return get_message(type_name)
    except (ImportError, AttributeError, ValueError):
        return None


def canonical_cdr(type_name: str, data: bytes) -> bytes:
    """The same message re-encoded as exact little-endian CDR with zeroed padding.

    rclpy's serialize_message (rmw_fastrtps) leaves uninitialized padding bytes and sizes the
    buffer by an estimate, e.g. 8 trailing bytes for a JointState, which strict readers (rosbags)
    reject as a size mismatch; it also makes bags differ byte-wise between identical runs.
    """
    ts = _typestore()
    msgdef = ts.get_msgdef(type_name)
    if len(data) < 4 or bytes(data[:2]) not in (b'\x00\x00', b'\x00\x01'):
        raise ValueError(f'{type_name}: not CDR (encapsulation header {bytes(data[:4])!r})')
    deserialize = msgdef.deserialize_cdr_le if data[1] else msgdef.deserialize_cdr_be
    try:
        message, _ = deserialize(memoryview(data)[4:], 0, msgdef.cls, ts)
    except (struct.error, UnicodeDecodeError, ValueError, IndexError) as exc:
        raise ValueError(f'{type_name}: bytes do not decode as this type: {exc}') from exc
    return bytes(ts.serialize_cdr(message, type_name, little_endian=True))


def _qos_time(duration) -> QosTime:
    return QosTime(*divmod(duration.nanoseconds, 10**9))


def to_rosbags_qos(qos: QoSProfile) -> Qos:
    """The rosbags representation of an rclpy QoS profile (durations as sec + nsec)."""
    return Qos(
        history=QosHistory[qos.history.name], depth=qos.depth,
        reliability=QosReliability[qos.reliability.name],
        durability=QosDurability[qos.durability.name],
        deadline=_qos_time(qos.deadline), lifespan=_qos_time(qos.lifespan),
        liveliness=QosLiveliness[qos.liveliness.name],
        liveliness_lease_duration=_qos_time(qos.liveliness_lease_duration),
        avoid_ros_namespace_conventions=qos.avoid_ros_namespace_conventions)


# the line rosbags' writer dumps (rosbags/rosbag2/writer.py), under the top key or alone
_ROSBAGS_DISTRO = re.compile(r'^( *)ros_distro: rosbags$', re.MULTILINE)


def as_ros_distro(metadata_text: str) -> str:
    """rosbags' metadata YAML (with or without its top key) saying ``ros_distro: jazzy``.

    rosbags dumps the document with the safe dumper and block style, as a round trip through
    that dumper would, so the one ``ros_distro: rosbags`` line at the document's own indent is
    replaced in the text (a round trip of ruamel's pure-Python YAML took most of a bag's
    0.7 s close); any other text takes the round trip (``_round_trip_ros_distro``).
    """
    indent = '  ' if metadata_text.startswith('rosbag2_bagfile_information:') else ''
    found = _ROSBAGS_DISTRO.findall(metadata_text)
    if found == [indent]:
        return _ROSBAGS_DISTRO.sub(f'{indent}ros_distro: {ROS_DISTRO}', metadata_text)
    return _round_trip_ros_distro(metadata_text)


def _round_trip_ros_distro(metadata_text: str) -> str:
    """``as_ros_distro`` by loading and dumping the YAML."""
    yaml = YAML(typ='safe')
    yaml.default_flow_style = False
    doc = yaml.load(metadata_text)
    info = doc.get('rosbag2_bagfile_information', doc)
    info['ros_distro'] = ROS_DISTRO
    out = StringIO()
    yaml.dump(doc, out)
    return out.getvalue().strip() if doc is info else out.getvalue()


class _JazzyMcapWriter(McapWriter):
    """rosbags' MCAP storage with the channel metadata and distro rosbag2 Jazzy writes."""

    def add_connection(self, connection, offered_qos_profiles: str) -> None:
        metadata = BytesIO()
        for key, value in (('offered_qos_profiles', offered_qos_profiles),
                           ('topic_type_hash', connection.digest)):
            write_string(metadata, key)
            write_string(metadata, value)
        self.channels.append(Channel(connection.id, connection.msgtype, connection.topic,
                                     connection.ext.serialization_format, metadata.getvalue()))
        self.channel_stats[connection.id] = 0
        write_channel(self.chunk.bio, self.channels[-1], self.schemas)

    def close(self, version: int, metadata: str) -> None:
        super().close(version, as_ros_distro(metadata))


class _JazzyWriter(Writer):
    """rosbags' rosbag2 writer whose MCAP files and metadata.yaml are as rosbag2 Jazzy's."""

    STORAGE_PLUGINS = {**Writer.STORAGE_PLUGINS, StoragePlugin.MCAP: _JazzyMcapWriter}

    def close(self) -> None:
        super().close()
        write_text_atomic(self.metapath, as_ros_distro(
            self.metapath.read_text(encoding='utf-8')))


class BagWriter:
    """Context manager writing one bag: BagWriter(path, topics, *, overwrite=False).

    Every type name is checked when the topic is added (constructor or add_topic), never at its
    first write. `with` opens the bag and always closes it, also on an exception, so everything
    written before the exception stays readable. message_count counts messages, bytes_written
    their CDR payload bytes as stored (without the MCAP record and index overhead).
    ``chunk_bytes``: MCAP chunk size; each closed chunk is on disk, so a killed writer loses at
    most that much (see bag_repair). ``custom_data``: extra metadata.yaml custom_data entries;
    ``time_base`` is written as 'wavefoil_twin.time_base' (None: not written). ``start_ns``
    (ns since the Unix epoch; sim/time_base.py): the writer is given sim-time stamps and stores
    start_ns + each, in the log times and in the messages' stamps (bags/time_shift.py); the bag
    then says time_base 'utc' and its 'wavefoil_twin.start_time'.
    """

    def __init__(self, path, topics: Iterable[TopicSpec] = (), *, overwrite: bool = False,
                 chunk_bytes: int = CHUNK_BYTES, custom_data: Mapping[str, str] | None = None,
                 time_base: str | None = 'sim', start_ns: int | None = None):
        self.path = Path(path)
        self.start_ns = None if start_ns is None else index(start_ns)
        if self.start_ns is not None:
            time_base = UTC
            custom_data = {**(custom_data or {}),
                           'wavefoil_twin.start_time': iso_utc(self.start_ns)}
        self.overwrite = overwrite
        self.chunk_bytes = chunk_bytes
        self.custom_data = {**({} if time_base is None else {'wavefoil_twin.time_base': time_base}),
                            **(custom_data or {})}
        self.message_count = 0
        self.bytes_written = 0
        self._specs: dict[str, TopicSpec] = {}
        self._classes: dict[str, type] = {}
        self._connections: dict[str, Any] = {}
        self._writers: dict[str, Callable[[int, bytes], None]] = {}   # write_serialized's
        self._writer: Writer | None = None
        for spec in topics:
            self.add_topic(spec)

    def add_topic(self, spec: TopicSpec) -> None:
        """Register a topic; allowed while open, before the first write of that topic."""
        if not spec.name.startswith('/'):
            raise ValueError(f'topic {spec.name!r} is not absolute (must start with "/")')
        if spec.name in self._specs:
            raise ValueError(f'topic {spec.name!r} was already added')
        cls = _message_class(spec.type_name)
        if spec.type_name not in _typestore().fielddefs:
            raise ValueError(f'topic {spec.name!r}: message type {spec.type_name!r} does not '
                             'resolve (not in the ROS2_JAZZY typestore)')
        self._specs[spec.name] = spec
        self._classes[spec.name] = cls
        if self._writer is not None:
            self._connect(spec)

    def __contains__(self, topic: str) -> bool:
        """True if the topic was added."""
        return topic in self._specs

    def _connect(self, spec: TopicSpec) -> None:
        msgdef, _ = _typestore().generate_msgdef(spec.type_name, ros_version=2)
        self._connections[spec.name] = self._writer.add_connection(
            spec.name, spec.type_name, msgdef=msgdef, rihs01=type_hash(spec.type_name),
            offered_qos_profiles=spec.qos if isinstance(spec.qos, list)
            else [to_rosbags_qos(spec.qos)])

    def _prepare_path(self) -> None:
        if not self.path.exists():
            return
        if not self.path.is_dir():
            raise FileExistsError(f'{self.path} exists and is not a bag directory')
        names = [p.name for p in self.path.iterdir()]
        if names and not self.overwrite:
            raise FileExistsError(f'bag directory {self.path} exists and is not empty (replace it '
                                  'with --overwrite, or give another bag directory)')
        if foreign := [n for n in names if not n.endswith(BAG_FILES)]:
            raise FileExistsError(f'{self.path} holds non-bag files {foreign}; not deleting it')
        shutil.rmtree(self.path)

    def open(self) -> Self:
        """Create the bag directory and its connections (what `with` does on entry)."""
        if self._writer is not None:
            raise RuntimeError(f'bag {self.path} is already open')
        self._prepare_path()
        writer = _JazzyWriter(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
        for key, value in self.custom_data.items():
            writer.set_custom_data(key, value)
        writer.open()
        self._writer = writer
        for spec in self._specs.values():
            self._connect(spec)
        return self

    def close(self) -> None:
        """Finish the MCAP file and write metadata.yaml; a no-op when not open."""
        writer, self._writer = self._writer, None
        self._writers.clear()
        if writer is not None:
            writer.close()

    def __enter__(self) -> Self:
        return self.open()

    def __exit__(self, exc_type, exc, tb) -> bool:
        self.close()
        return False

    def write(self, topic: str, stamp_ns: int, message) -> None:
        """Serialize an rclpy message of the topic's type and write it at SIM time stamp_ns."""
        if topic in self._classes and self._classes[topic] is None:
            raise TypeError(f'{topic}: {self._specs[topic].type_name} has no rclpy package '
                            'here; write its CDR bytes with write_serialized')
        cls = self._classes.get(topic)
        if cls is not None and type(message) is not cls:
            raise TypeError(f'{topic}: expected {self._specs[topic].type_name}, '
                            f'got {type(message).__module__}.{type(message).__name__}')
        self.write_serialized(topic, stamp_ns, serialize_message(message))

    def write_serialized(self, topic: str, stamp_ns: int, data: bytes, *,
                         canonical: bool = False) -> None:
        """Write CDR bytes (as from rclpy.serialization.serialize_message) at SIM time stamp_ns.

        The bytes are stored as canonical_cdr() of them (exact length, zero padding), unless the
        caller vouches that they are canonical already (``canonical=True``: no re-encoding).
        """
        write = self._writers.get(topic) or self._writers.setdefault(
            topic, self.canonical_writer(topic))
        if not canonical:
            try:
                data = canonical_cdr(self._specs[topic].type_name, data)
            except ValueError as exc:
                raise ValueError(f'{topic}: {exc}') from None
        write(index(stamp_ns), bytes(data))

    def canonical_writer(self, topic: str) -> Callable[[int, bytes], None]:
        """write(stamp_ns, data) for one topic's canonical CDR bytes: the recorder's hot path.

        The topic is resolved once here, so each call only checks the stamp and appends.
        """
        if self._writer is None:
            raise RuntimeError(f'bag {self.path} is not open')
        if topic not in self._connections:
            raise KeyError(f'topic {topic!r} was not added; have {sorted(self._connections)}')
        opened = self._writer
        append = appender(opened, self._connections[topic], chunk_bytes=self.chunk_bytes)
        offset = self.start_ns or 0
        shift = stamp_shifter(_typestore(), self._specs[topic].type_name, offset)

        def write(stamp_ns: int, data: bytes) -> None:
            if stamp_ns < 0:
                raise ValueError(f'{topic}: negative stamp {stamp_ns} ns')
            if offset:
                stamp_ns += offset
                if shift is not None:
                    data = shift(data)
            if self._writer is not opened:      # closed, or closed and opened again
                raise RuntimeError(f'bag {self.path} is not open (this writer was made for '
                                   'an earlier opening)' if self._writer else
                                   f'bag {self.path} is not open')
            append(stamp_ns, data)
            self.message_count += 1
            self.bytes_written += len(data)
        return write

def _qos_dict(qos: Qos) -> dict:
    return {'reliability': qos.reliability.name.lower(), 'durability': qos.durability.name.lower(),
            'history': qos.history.name.lower(), 'depth': qos.depth}


def bag_info(path) -> dict:
    """Summary of a bag; times in s of its stamps ('time_base' 'sim': sim time; 'utc': s since
    the Unix epoch, t = 0 at 'start_time'), 'qos' is the first offered profile or None."""
    path = Path(path)
    with Reader(path) as reader:
        count = reader.message_count
        start = reader.start_time if count else 0
        end = reader.end_time - 1 if count else 0  # rosbags' end_time is exclusive
        topics = [{'name': c.topic, 'type': c.msgtype, 'count': c.msgcount,
                   'qos': _qos_dict(c.ext.offered_qos_profiles[0])
                   if c.ext.offered_qos_profiles else None} for c in reader.connections]
        fmts = {c.ext.serialization_format for c in reader.connections} or {'cdr'}
        distro = reader.ros_distro
    files = [p for p in path.iterdir() if p.is_file()] if path.is_dir() else [path]
    custom = (check_metadata(path)['rosbag2_bagfile_information'].get('custom_data') or {}
              if (path / METADATA).is_file() else {})
    return {'path': str(path), 'storage': 'mcap', 'serialization': '/'.join(sorted(fmts)),
            'duration_s': (end - start) / 1e9, 'start_s': start / 1e9, 'end_s': end / 1e9,
            'start_ns': start, 'end_ns': end,
            'message_count': count, 'topics': topics,
            'files': sorted(p.name for p in files), 'ros_distro': distro,
            'time_base': custom.get('wavefoil_twin.time_base'),
            'start_time': custom.get('wavefoil_twin.start_time'),
            'size_bytes': sum(p.stat().st_size for p in files)}


def read_messages(path, topics: Iterable[str] | None = None) -> Iterator[tuple[str, int, object]]:
    """Yield (topic, stamp_ns, rclpy message) in log-time order, optionally for some topics only."""
    wanted = None if topics is None else set(topics)
    with Reader(Path(path)) as reader:
        if wanted is not None and (missing := wanted - {c.topic for c in reader.connections}):
            raise ValueError(f'{path}: no topics {sorted(missing)}; '
                             f'have {sorted(c.topic for c in reader.connections)}')
        connections = [c for c in reader.connections if wanted is None or c.topic in wanted]
        decoders = {}
        for c in connections:
            decoders[c.id] = _decoder(c.msgtype)
            if decoders[c.id] is None:
                raise ValueError(f'{path}: topic {c.topic!r} has unknown type {c.msgtype!r}')
        if connections:
            for c, stamp_ns, data in reader.messages(connections):
                yield c.topic, stamp_ns, decoders[c.id](data)


def _decoder(type_name: str) -> Callable[[bytes], object] | None:
    """bytes -> message: rclpy's class where its package is installed, else the rosbags
    typestore's (e.g. tf2_msgs/TFMessage), else None."""
    if (cls := _message_class(type_name)) is not None:
        return lambda data: deserialize_message(data, cls)
    if type_name in _typestore().fielddefs:
        return lambda data: _typestore().deserialize_cdr(data, type_name)
    return None


def _flatten(value, name: str = '', key: tuple = ()) -> Iterator[tuple[tuple, str, object]]:
    """(sort key, dotted column name, value) of every leaf; Time/Duration become <name>_s."""
    cls = type(value)
    if cls.__module__.startswith('builtin_interfaces') and cls.__name__ in ('Time', 'Duration'):
        yield key, f'{name}_s', (value.sec * 10**9 + value.nanosec) / 1e9
    elif cls.__name__ in ('builtin_interfaces__msg__Time', 'builtin_interfaces__msg__Duration'):
        yield key, f'{name}_s', (value.sec * 10**9 + value.nanosec) / 1e9   # rosbags' types
    elif hasattr(value, 'get_fields_and_field_types') or hasattr(value, '__dataclass_fields__'):
        names = (value.get_fields_and_field_types() if hasattr(value, 'get_fields_and_field_types')
                 else [f for f in value.__dataclass_fields__ if f != '__msgtype__'])
        for i, field in enumerate(names):
            yield from _flatten(getattr(value, field), f'{name}.{field}' if name else field,
                                key + (i,))
    elif not isinstance(value, (str, bytes)) and hasattr(value, '__len__'):
        for i, item in enumerate(value):
            yield from _flatten(item, f'{name}.{i}', key + (i,))
    else:
        yield key, name, value.item() if hasattr(value, 'item') else value


def _check_csv_dir(path, what: str, overwrite: bool) -> Path:
    """files.check_output_dir with every CSV already there as an earlier export's result."""
    try:
        out = Path(path)
        held = sorted(p.name for p in out.glob('*.csv')) if str(path) and out.is_dir() else []
        return check_output_dir(path, what, overwrite=overwrite, results=tuple(held[:3]))
    except OSError as exc:
        raise TwinConfigError(f'{what} {shown(path)}: {exc.strerror or exc}') from None


def export_csv(path, out_dir, *, overwrite: bool = False,
               what: str = 'CSV directory') -> list[Path]:
    """One CSV per topic (/a/b -> a__b.csv): stamp_s, then every flattened field; returns files.

    Columns are the union over the topic's messages (variable-length arrays leave empty cells).
    The output directory is checked (`check_output_dir`: ``what`` names it in messages) and
    the bag too (check.check_bag) before a message is read; each CSV is written to a temporary
    file and renamed into place when all are complete, so a failed export replaces nothing.
    """
    out_dir = _check_csv_dir(out_dir, what, overwrite)
    check_bag(path)
    info = bag_info(path)
    columns: dict[str, dict[str, tuple]] = {}
    for t in info['topics']:
        cls = _message_class(t['type'])
        columns[t['name']] = {n: k for k, n, _ in _flatten(cls())} if cls else {}
    files = {topic: out_dir / (topic.strip('/').replace('/', '__') + '.csv') for topic in columns}
    if in_the_way := [f.name for f in files.values() if f.exists() and not f.is_file()]:
        raise TwinConfigError(f'{what} {out_dir}: {in_the_way[0]} is there and is not a file')
    created = not out_dir.exists()
    temps: dict[str, Path] = {}
    done = False
    try:
        try:
            out_dir.mkdir(parents=True, exist_ok=True)
            for topic, file in files.items():
                temps[topic] = _temp_beside(file)
        except OSError as exc:
            raise TwinConfigError(f'{what} {out_dir}: cannot write there: '
                                  f'{exc.strerror or exc}') from None
        for topic, _, msg in read_messages(path):  # first pass: column set
            for k, n, _ in _flatten(msg):
                columns[topic].setdefault(n, k)
        _write_csvs(path, columns, temps)
        for topic, temp in temps.items():
            os.replace(temp, files[topic])
        done = True
    finally:
        for temp in temps.values():
            if temp.exists():
                temp.unlink()
        if created and not done and out_dir.is_dir() and not any(out_dir.iterdir()):
            out_dir.rmdir()
    return list(files.values())


def _temp_beside(file: Path) -> Path:
    """A new empty file beside ``file`` with the permissions open() would give ``file``."""
    fd, name = tempfile.mkstemp(prefix=f'.{file.name}.', suffix='.tmp', dir=file.parent)
    os.close(fd)
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(name, 0o666 & ~mask)
    return Path(name)


def _write_csvs(path, columns: dict[str, dict[str, tuple]], files: dict[str, Path]) -> None:
    with ExitStack() as stack:
        writers = {}
        for topic, cols in columns.items():
            out = stack.enter_context(files[topic].open('w', newline=''))
            writers[topic] = csv.DictWriter(out, ['stamp_s', *sorted(cols, key=cols.get)])
            writers[topic].writeheader()
        for topic, stamp_ns, msg in read_messages(path):
            row = {n: v for _, n, v in _flatten(msg)}
            writers[topic].writerow({'stamp_s': stamp_ns / 1e9, **row})


def _time_lines(info: dict) -> list[str]:
    if info.get('time_base') != UTC:
        return [f"Start (sim time):  {info['start_s']:.9f} s",
                f"End (sim time):    {info['end_s']:.9f} s"]
    return [f"Start (UTC):       {iso_utc(info['start_ns'])}",
            f"End (UTC):         {iso_utc(info['end_ns'])}",
            f"Time base:         utc, sim time 0 at {info['start_time']}"]


def format_info(info: dict) -> str:
    """Human-readable summary of bag_info(), laid out like `ros2 bag info`."""
    lines = [f"Files:             {', '.join(info.get('files', [])) or info['path']}",
             f"Bag size:          {info.get('size_bytes', 0) / 1024:.1f} KiB",
             f"Storage id:        {info['storage']}",
             f"Serialization:     {info['serialization']}",
             *([f"ROS distro:        {info['ros_distro']}"] if info.get('ros_distro') else []),
             f"Duration:          {info['duration_s']:.9f} s",
             *_time_lines(info),
             f"Messages:          {info['message_count']}"]
    width = max((len(t['name']) for t in info['topics']), default=0)
    for i, t in enumerate(info['topics']):
        q = t['qos']
        qos = f"{q['reliability']}/{q['durability']}/{q['history']}({q['depth']})" if q else '-'
        head = 'Topic information: ' if i == 0 else ' ' * 19
        lines.append(f"{head}Topic: {t['name']:<{width}} | Type: {t['type']} | "
                     f"Count: {t['count']} | QoS: {qos}")
    return '\n'.join(lines)
