"""/tf of a run (ros/tf.py): the frame tree's geometry and its TFMessage bytes, which rosbags
writes without tf2_msgs installed and rosbags and mcap (+ mcap-ros2-support) read back."""
import math
import random

import pytest

from wavefoil_twin.bags.rosbag2 import BagWriter, TopicSpec, bag_info, read_messages
from wavefoil_twin.core import navigation as nav
from wavefoil_twin.core.hull import _lever_x, _pivot_heave
from wavefoil_twin.core.signals import HULL, foil_signals
from wavefoil_twin.ros import qos
from wavefoil_twin.ros.codec import NavigationCodec, TopicCodec
from wavefoil_twin.ros.nodes.params import load_model
from wavefoil_twin.ros.tf import FoilFrame, TfBuilder, decode_tf, foil_transform, tf_message
from wavefoil_twin.ros.topics import TF_MESSAGE, build_topics, nav_topic

FRAMES = [('odom', 'base_link', (1.5, -2.0, 0.01), nav.quaternion_xyzw(0.0, 0.02, 1.0)),
          ('base_link', 'foil_fwd', (1.2, 0.0, -0.25), nav.quaternion_xyzw(0.0, -0.3, 0.0))]


def test_tf_message_round_trips_through_rosbags():
    data = tf_message(3_250_000_000, FRAMES)
    got = decode_tf(data)
    assert [(p, c, t, q) for _, p, c, t, q in got] == FRAMES
    assert {s for s, *_ in got} == {3_250_000_000}


def test_tf_in_a_bag_reads_back_with_rosbags_and_export(tmp_path):
    bag = tmp_path / 'bag'
    with BagWriter(bag, [TopicSpec('/tf', TF_MESSAGE, qos.LOCKSTEP)]) as w:
        for k in range(3):
            w.write_serialized('/tf', k * 10**8, tf_message(k * 10**8, FRAMES), canonical=True)
    assert bag_info(bag)['topics'][0]['type'] == TF_MESSAGE
    msgs = list(read_messages(bag))
    assert [s for _, s, _ in msgs] == [0, 10**8, 2 * 10**8]
    tr = msgs[2][2].transforms[1]
    assert (tr.header.frame_id, tr.child_frame_id) == ('base_link', 'foil_fwd')
    assert tr.transform.translation.x == 1.2 and tr.header.stamp.nanosec == 2 * 10**8


def test_tf_in_a_bag_decodes_with_mcap_ros2(tmp_path):
    """The mcap library with its ROS 2 decoder (mcap-ros2-support), where it is installed."""
    decoder = pytest.importorskip('mcap_ros2.decoder')
    from mcap.reader import make_reader
    bag = tmp_path / 'bag'
    with BagWriter(bag, [TopicSpec('/tf', TF_MESSAGE, qos.LOCKSTEP)]) as w:
        w.write_serialized('/tf', 5, tf_message(5, FRAMES), canonical=True)
    with open(next(bag.glob('*.mcap')), 'rb') as f:
        got = [m for _, _, _, m in make_reader(f, decoder_factories=[
            decoder.DecoderFactory()]).iter_decoded_messages()]
    assert len(got) == 1
    tr = got[0].transforms[0]
    assert (tr.header.frame_id, tr.child_frame_id) == ('odom', 'base_link')
    assert (tr.transform.translation.x, tr.transform.rotation.w) == (1.5, FRAMES[0][3][3])


@pytest.mark.parametrize('q,theta,he', [(0.0, 0.0, 0.0), (0.08, -0.4, 0.03),
                                        (-0.15, 0.25, -0.05)])
def test_foil_frame_sits_at_the_pivot_the_hull_model_uses(q, theta, he):
    """odom -> base_link -> foil_<id> puts the pivot where core/hull.py does (eq. 3.27, plus
    the PTO's relative heave, vertical in the world) and the foil at its absolute angle
    theta + eta5."""
    h, yaw = 0.021, 0.0
    for frame in (FoilFrame('fwd', 1.2, 0.25), FoilFrame('aft', -1.2, 0.4)):
        t, r = foil_transform(frame, q, theta, he)
        hull_q = nav.quaternion_xyzw(0.0, q, yaw)
        p = nav.rotate(hull_q, t)
        z_ref, _ = _pivot_heave(frame.x_m, frame.depth_m, h, 0.0, 0.0, math.sin(q), math.cos(q))
        assert p[2] + h == pytest.approx(z_ref + he, abs=1e-15)
        assert p[0] == pytest.approx(_lever_x(frame.x_m, frame.depth_m, math.sin(q),
                                              math.cos(q)), abs=1e-15)
        chord = nav.rotate(hull_q, nav.rotate(r, (1.0, 0.0, 0.0)))     # the foil's x axis
        assert chord == pytest.approx((math.cos(q + theta), 0.0, -math.sin(q + theta)),
                                      abs=1e-15)


@pytest.fixture(scope='module')
def fleur():
    return load_model('config/fleur.yaml', [])


def test_builder_makes_one_message_per_odom_sample_from_raw_messages(fleur):
    dt_ns = 10_000_000
    builder = TfBuilder(fleur, dt_ns, 5)
    specs = {s.name: s for s in build_topics(fleur)}
    assert set(builder.topics) == {'odom', 'hull/attitude', 'foil/fwd/joint_states',
                                   'foil/aft/joint_states'}
    odom = NavigationCodec(nav_topic('odom'), nav.SensorModel(nav.NavigationParams()))
    rng = random.Random(1)
    messages = []
    for k in (4, 5):
        s = {name: rng.uniform(-0.3, 0.3) for spec in specs.values() for name in spec.signals}
        messages += [(t, TopicCodec(specs[t]).encode(k * dt_ns, s)) for t in builder.topics
                     if t != 'odom'] + [('odom', odom.encode(k * dt_ns, k, s))]
        if k == 5:
            expected = s
    rng.shuffle(messages)
    out = [m for t, d in messages for m in builder.feed(t, d)]
    assert [stamp for stamp, _ in out] == [5 * dt_ns]           # step 4 is no odom step
    got = {c: (tr, rot) for _, _, c, tr, rot in decode_tf(out[0][1])}
    e = expected
    assert got['base_link'][0] == (e[HULL.east_m], e[HULL.north_m], e[HULL.heave_m])
    fwd = foil_signals('fwd')
    frame = next(f for f in builder.frames if f.foil_id == 'fwd')
    assert frame.x_m == 1.2 and frame.depth_m == 0.25
    assert got['foil_fwd'] == foil_transform(frame, e[HULL.pitch_rad], e[fwd.pitch_rad],
                                             e[fwd.relative_heave_m])
