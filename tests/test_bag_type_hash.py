"""Bags as rosbag2 Jazzy writes them: ros_distro jazzy, and each MCAP channel's topic_type_hash
(REP-2011 RIHS01) equal to the hash the installed message package ships."""
from __future__ import annotations

import copy
import hashlib
import json

import pytest
import yaml
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader
from sensor_msgs.msg import JointState

from tests.toy_model import build as toy_steppers
from wavefoil_twin.bags.rosbag2 import ROS_DISTRO, BagWriter, TopicSpec, read_messages
from wavefoil_twin.bags.type_hash import shipped_hash, shipped_type_description, type_hash
from wavefoil_twin.ros import qos
from wavefoil_twin.ros.tf import tf_message
from wavefoil_twin.ros.topics import (
    EXTRA_TOPICS,
    NAV_TOPICS,
    TF_MESSAGE,
    build_topics,
)

FRAMES = [('odom', 'base_link', (1.5, -2.0, 0.01), (0.0, 0.0, 0.0, 1.0))]


def rep2011_hash(description: dict) -> str:
    """REP-2011 written out here on its own: the type description without default values,
    as Python's json.dumps text, SHA-256."""
    hashable = copy.deepcopy(description)
    for struct in [hashable['type_description'], *hashable['referenced_type_descriptions']]:
        for field in struct['fields']:
            field.pop('default_value', None)
    return 'RIHS01_' + hashlib.sha256(json.dumps(hashable).encode()).hexdigest()


def recorded_types() -> set[str]:
    """Every type a recorder bag can hold (the topic table, navigation, extras, /tf)."""
    return ({s.type_name for s in build_topics(toy_steppers())}
            | {t.type_name for t in NAV_TOPICS} | {e.type_name for e in EXTRA_TOPICS}
            | {TF_MESSAGE})


def test_shipped_hashes_follow_rep2011():
    """The installed packages' JSON files hold the hash of their own type description."""
    checked = 0
    for type_name in sorted(recorded_types() - {TF_MESSAGE}):
        doc = shipped_type_description(type_name)
        assert doc is not None, f'{type_name}: no share/<pkg>/msg/<Name>.json installed'
        assert rep2011_hash(doc['type_description_msg']) == shipped_hash(type_name)
        assert type_hash(type_name) == shipped_hash(type_name)
        checked += 1
    assert checked >= 8


def test_tf_message_hash_is_rep2011_of_its_jazzy_definition():
    """tf2_msgs is not installed: TFMessage (geometry_msgs/TransformStamped[] transforms) gets
    the hash REP-2011 gives from the shipped TransformStamped description."""
    assert shipped_hash(TF_MESSAGE) is None
    nested = shipped_type_description('geometry_msgs/msg/TransformStamped')['type_description_msg']
    description = {
        'type_description': {'type_name': TF_MESSAGE, 'fields': [{
            'name': 'transforms',
            'type': {'type_id': 1 + 144,      # FIELD_TYPE_NESTED_TYPE, unbounded sequence
                     'capacity': 0, 'string_capacity': 0,
                     'nested_type_name': 'geometry_msgs/msg/TransformStamped'},
            'default_value': ''}]},
        'referenced_type_descriptions': sorted(
            [nested['type_description'], *nested['referenced_type_descriptions']],
            key=lambda d: d['type_name'])}
    assert type_hash(TF_MESSAGE) == rep2011_hash(description)


def test_the_typestore_alone_would_not_do():
    """Where the rosbags typestore's Jazzy definition differs from the installed package's, the
    bag takes the installed package's hash (the one its publishers announce)."""
    from wavefoil_twin.bags.rosbag2 import _typestore
    char = 'std_msgs/msg/Char'
    assert _typestore().hash_rihs01(char) != shipped_hash(char) == type_hash(char)


@pytest.fixture
def bag(tmp_path):
    path = tmp_path / 'run'
    topics = [TopicSpec('/foil/joints', 'sensor_msgs/msg/JointState', qos.LOCKSTEP),
              TopicSpec('/tf', TF_MESSAGE, qos.LOCKSTEP)]
    with BagWriter(path, topics) as writer:
        for k in range(3):
            writer.write('/foil/joints', k * 10**8, JointState(name=['a'], position=[k * 1.0]))
            writer.write_serialized('/tf', k * 10**8, tf_message(k * 10**8, FRAMES),
                                    canonical=True)
    return path


def test_channels_carry_qos_and_type_hash_and_the_bag_says_jazzy(bag):
    with open(next(bag.glob('*.mcap')), 'rb') as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        records = [m.metadata for m in reader.iter_metadata() if m.name == 'rosbag2']
    schemas = {s.id: s.name for s in summary.schemas.values()}
    for channel in summary.channels.values():
        assert set(channel.metadata) == {'offered_qos_profiles', 'topic_type_hash'}
        assert channel.metadata['topic_type_hash'] == type_hash(schemas[channel.schema_id])
        assert channel.metadata['offered_qos_profiles'].startswith('- ')
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['ros_distro'] == ROS_DISTRO == 'jazzy'
    assert {t['topic_metadata']['type']: t['topic_metadata']['type_description_hash']
            for t in info['topics_with_message_count']} == {
        'sensor_msgs/msg/JointState': shipped_hash('sensor_msgs/msg/JointState'),
        TF_MESSAGE: type_hash(TF_MESSAGE)}
    assert len(records) == 1
    assert yaml.safe_load(records[0]['serialized_metadata']) == info


def test_jazzy_bag_still_decodes_everywhere(bag):
    with AnyReader([bag]) as reader:
        assert reader.message_count == 6
        assert {c.digest for c in reader.connections} == {
            shipped_hash('sensor_msgs/msg/JointState'), type_hash(TF_MESSAGE)}
        decoded = [reader.deserialize(d, c.msgtype) for c, _, d in reader.messages()]
    assert [m.position[0] for m in decoded if hasattr(m, 'position')] == [0.0, 1.0, 2.0]
    tf = [m for _, _, m in read_messages(bag, ['/tf'])]
    assert tf[2].transforms[0].child_frame_id == 'base_link'
    decoder = pytest.importorskip('mcap_ros2.decoder')
    with open(next(bag.glob('*.mcap')), 'rb') as f:
        got = [m for _, _, _, m in make_reader(f, decoder_factories=[
            decoder.DecoderFactory()]).iter_decoded_messages()]
    assert len(got) == 6


def _rosbags_dump(doc: dict) -> str:
    """YAML as rosbags' writer dumps a bag's metadata (ruamel, safe, block style)."""
    from io import StringIO

    from ruamel.yaml import YAML
    dumper = YAML(typ='safe')
    dumper.default_flow_style = False
    out = StringIO()
    dumper.dump(doc, out)
    return out.getvalue()


@pytest.mark.parametrize('custom', [
    None, {'wavefoil_twin.time_base': 'sim'}, {'note': 'two\nlines: ros_distro: rosbags'},
    {'ros_distro': 'rosbags'}, {'text': 'x\nros_distro: rosbags\n'}])
@pytest.mark.parametrize('top_key', [True, False])
def test_the_distro_line_is_set_as_a_yaml_round_trip_sets_it(custom, top_key, monkeypatch):
    """metadata.yaml (under the top key) and the MCAP record (without it, stripped): the text
    edit gives the round trip's text, also where custom data holds look-alike lines."""
    from wavefoil_twin.bags import rosbag2
    from wavefoil_twin.bags.rosbag2 import _round_trip_ros_distro, as_ros_distro
    info = {'version': 9, 'storage_identifier': 'mcap', 'relative_file_paths': ['bag.mcap'],
            'duration': {'nanoseconds': 10**9}, 'message_count': 3,
            'topics_with_message_count': [{'topic_metadata': {
                'name': '/clock', 'type': 'rosgraph_msgs/msg/Clock',
                'offered_qos_profiles': '- history: 1\n  depth: 64\n'}, 'message_count': 3}],
            'custom_data': custom, 'ros_distro': 'rosbags'}
    text = _rosbags_dump({'rosbag2_bagfile_information': info}) if top_key \
        else _rosbags_dump(info).strip()
    assert as_ros_distro(text) == _round_trip_ros_distro(text)
    if custom is None or 'wavefoil_twin.time_base' in custom:     # what the recorder writes
        monkeypatch.setattr(rosbag2, '_round_trip_ros_distro', None)   # the text edit alone
        assert as_ros_distro(text) == _round_trip_ros_distro(text)
    loaded = yaml.safe_load(as_ros_distro(text))
    loaded = loaded['rosbag2_bagfile_information'] if top_key else loaded
    assert loaded == {**info, 'ros_distro': ROS_DISTRO}
