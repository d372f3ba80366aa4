"""The /tf tree of a run: odom -> base_link and base_link -> foil_<id>, as tf2_msgs/TFMessage.

Made from the graph's own messages of one step: the pose of odom (nav_msgs/Odometry), the hull's
pitch (hull/attitude) and each foil's joints (foil/<id>/joint_states: pitch relative to the hull
and the PTO's relative heave). The bytes are serialized by the rosbags typestore, which knows
tf2_msgs without the package installed, so the recorder writes /tf into every bag; the
navigation node publishes the same bytes live where tf2_msgs is installed (``live_tf``).

Foil frame: at the pivot, pitched with the foil. In base_link the pivot sits at
(x_f - h_e sin eta5, 0, -d_f + h_e cos eta5): the lever (x_f, -d_f) plus the relative heave h_e,
which core/foil.py adds vertically in the world (thesis eq. 3.27 and 3.58), turned into the
pitched body frame; its rotation is Ry(theta), theta the foil pitch relative to the hull.
"""
from __future__ import annotations

import importlib.util
import math
from dataclasses import dataclass
from functools import cache
from typing import Sequence

from rosbags.typesys import Stores, get_typestore

from wavefoil_twin.core.navigation import quaternion_xyzw
from wavefoil_twin.core.signals import HULL, foil_signals
from wavefoil_twin.ros import cdr
from wavefoil_twin.ros.codec import TopicCodec
from wavefoil_twin.ros.topics import (
    BASE_FRAME,
    ODOM_FRAME,
    ODOM_TOPIC,
    ODOMETRY,
    TF_MESSAGE,
    build_topics,
)


def live_tf() -> bool:
    """Whether tf2_msgs is installed here, so /tf can be published live (the type's Python
    package; its import errors are not hidden)."""
    return importlib.util.find_spec('tf2_msgs') is not None


@cache
def _types():
    ts = get_typestore(Stores.ROS2_JAZZY)
    return ts, {k: ts.types[f'{p}/msg/{k}'] for p, k in (
        ('tf2_msgs', 'TFMessage'), ('geometry_msgs', 'TransformStamped'),
        ('geometry_msgs', 'Transform'), ('geometry_msgs', 'Vector3'),
        ('geometry_msgs', 'Quaternion'), ('std_msgs', 'Header'), ('builtin_interfaces', 'Time'))}


@dataclass(frozen=True)
class FoilFrame:
    """A foil's pivot on the hull: id, lever x [m] (+ forward of the LCG), depth d [m]."""

    foil_id: str
    x_m: float
    depth_m: float


def foil_frames(steppers: Sequence) -> list[FoilFrame]:
    """The foils of a model (steppers 'foil.<id>' with FoilParams ``p``)."""
    return [FoilFrame(s.name.split('.', 1)[1], s.p.x_m, s.p.depth_m) for s in steppers
            if s.name.startswith('foil.') and hasattr(s, 'p')]


def tf_message(stamp_ns: int, transforms: Sequence[tuple[str, str, tuple, tuple]]) -> bytes:
    """CDR bytes of a TFMessage of (parent, child, translation, quaternion xyzw) at stamp."""
    ts, t = _types()
    sec, nsec = divmod(stamp_ns, 1_000_000_000)
    stamp = t['Time'](sec=sec, nanosec=nsec)
    msgs = []
    for parent, child, (x, y, z), (qx, qy, qz, qw) in transforms:
        h = t['Header'](stamp=stamp, frame_id=parent)
        msgs.append(t['TransformStamped'](header=h, child_frame_id=child, transform=t[
            'Transform'](translation=t['Vector3'](x=x, y=y, z=z),
                         rotation=t['Quaternion'](x=qx, y=qy, z=qz, w=qw))))
    return bytes(ts.serialize_cdr(t['TFMessage'](transforms=msgs), TF_MESSAGE))


def decode_tf(data: bytes) -> list[tuple[int, str, str, tuple, tuple]]:
    """(stamp_ns, parent, child, translation, quaternion) of each transform of a TFMessage."""
    ts, _ = _types()
    msg = ts.deserialize_cdr(data, TF_MESSAGE)
    return [(tr.header.stamp.sec * 1_000_000_000 + tr.header.stamp.nanosec,
             tr.header.frame_id, tr.child_frame_id,
             (tr.transform.translation.x, tr.transform.translation.y,
              tr.transform.translation.z),
             (tr.transform.rotation.x, tr.transform.rotation.y, tr.transform.rotation.z,
              tr.transform.rotation.w)) for tr in msg.transforms]


def foil_transform(frame: FoilFrame, hull_pitch_rad: float, foil_pitch_rad: float,
                   relative_heave_m: float) -> tuple[tuple, tuple]:
    """(translation in base_link, quaternion) of foil_<id> (module docstring)."""
    s, c = math.sin(hull_pitch_rad), math.cos(hull_pitch_rad)
    translation = (frame.x_m - relative_heave_m * s, 0.0, -frame.depth_m + relative_heave_m * c)
    return translation, quaternion_xyzw(0.0, foil_pitch_rad, 0.0)


class TfBuilder:
    """Collects one step's odom, hull attitude and foil joints from raw messages and returns
    the step's TFMessage once all are there.

    ``feed(topic, data)`` (relative topic names) -> [(stamp_ns, TFMessage bytes)]; only the
    steps that are multiples of ``period`` (odom's) are kept.
    """

    def __init__(self, steppers: Sequence, dt_ns: int, period: int):
        self.dt_ns, self.period = dt_ns, period
        self.frames = foil_frames(steppers)
        specs = {s.name: s for s in build_topics(steppers)}
        self._odom = cdr.navigation_encoder(ODOMETRY, ODOM_FRAME, BASE_FRAME).matcher(range(7))
        self._decoders = {ODOM_TOPIC: self._decode_odom}
        attitude = next(s for s in specs.values() if HULL.pitch_rad in s.signals)
        self._decoders[attitude.name] = TopicCodec(attitude).decode
        for f in self.frames:
            js = next(s for s in specs.values() if foil_signals(f.foil_id).pitch_rad in s.signals)
            self._decoders[js.name] = TopicCodec(js).decode
        self.topics = tuple(self._decoders)
        self._pending: dict[int, dict[str, object]] = {}

    def _decode_odom(self, data):
        got = self._odom(data)
        if got is None:
            raise ValueError(f'{ODOM_TOPIC}: not the layout the navigation node writes')
        return got

    def feed(self, topic: str, data) -> list[tuple[int, bytes]]:
        stamp = cdr.stamp_ns(data)
        k = stamp // self.dt_ns
        if k % self.period or topic not in self._decoders:
            return []
        held = self._pending.setdefault(k, {})
        held[topic] = self._decoders[topic](data)[1]
        if len(held) < len(self._decoders):
            return []
        del self._pending[k]
        return [(stamp, self.message(stamp, held))]

    def message(self, stamp: int, held: dict) -> bytes:
        pose = held[ODOM_TOPIC]
        signals: dict[str, float] = {}
        for topic, values in held.items():
            if topic != ODOM_TOPIC:
                signals.update(values)
        transforms = [(ODOM_FRAME, BASE_FRAME, tuple(pose[:3]), tuple(pose[3:7]))]
        q = signals[HULL.pitch_rad]
        for f in self.frames:
            names = foil_signals(f.foil_id)
            translation, rotation = foil_transform(f, q, signals[names.pitch_rad],
                                                   signals[names.relative_heave_m])
            transforms.append((BASE_FRAME, f'foil_{f.foil_id}', translation, rotation))
        return tf_message(stamp, transforms)
