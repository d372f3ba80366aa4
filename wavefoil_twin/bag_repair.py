"""Recover a bag whose writer was killed (SIGKILL, power loss): what `ros2 bag reindex` is for.

Such a bag has no metadata.yaml and an MCAP file without its summary, which rosbags and
`ros2 bag info` refuse. Every chunk the writer closed is on disk (mcap_append flushes it), so
``repair`` streams the complete records (schemas, channels with their offered QoS, messages) and
writes them again as a finished bag in the same directory: everything before the open chunk is
kept, and nothing is deleted before its copy is complete.
"""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from mcap.exceptions import McapError
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from rosbags.rosbag2.metadata import parse_qos

from wavefoil_twin.bags import BagWriter, TopicSpec
from wavefoil_twin.nodes.bag_series import file_finished


def is_finished(bag_dir) -> bool:
    """True if the bag has its metadata.yaml and every MCAP file ends with the MCAP magic."""
    path = Path(bag_dir)
    files = sorted(path.glob('*.mcap'))
    if not (path / 'metadata.yaml').is_file() or not files:
        return False
    for file in files:
        with open(file, 'rb') as f:
            if not file_finished(f):
                return False
    return True


def _complete_records(file: Path):
    """Schema, Channel and Message records of an MCAP file, up to its last complete record."""
    with open(file, 'rb') as f:
        try:
            for record in StreamReader(f).records:
                if isinstance(record, (Schema, Channel, Message)):
                    yield record
        except McapError:     # truncated record or chunk: the writer stopped here
            return


def repair(bag_dir) -> int | None:
    """Rewrite an unfinished bag as a finished one; the number of messages kept, or None.

    None (and nothing touched) when the bag is finished already. FileNotFoundError when the
    directory holds no MCAP file.
    """
    path = Path(bag_dir)
    files = sorted(path.glob('*.mcap'))
    if not files:
        raise FileNotFoundError(f'no .mcap file in {path}')
    if is_finished(path):
        return None
    work = Path(tempfile.mkdtemp(prefix='.repair-', dir=path.parent))
    try:
        kept = _copy(files, work / path.name)
        for name in ('metadata.yaml', f'{path.name}.mcap'):
            os.replace(work / path.name / name, path / name)
        for file in files:
            if file.name != f'{path.name}.mcap':
                file.unlink()
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return kept


def _copy(files: list[Path], target: Path) -> int:
    schemas: dict[int, str] = {}
    topics: dict[int, str] = {}
    kept = 0
    with BagWriter(target, custom_data={'wavefoil_twin.repaired': 'writer did not close'}) as out:
        for file in files:
            for record in _complete_records(file):
                if isinstance(record, Schema):
                    schemas[record.id] = record.name
                elif isinstance(record, Channel):
                    if record.topic not in out:
                        out.add_topic(TopicSpec(record.topic, schemas[record.schema_id], parse_qos(
                            record.metadata.get('offered_qos_profiles', ''))))
                    topics[record.id] = record.topic
                else:
                    out.write_serialized(topics[record.channel_id], record.log_time, record.data,
                                         canonical=True)
                    kept += 1
    return kept
