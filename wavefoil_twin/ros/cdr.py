"""Exact little-endian CDR for the few fixed-layout standard messages the graph exchanges.

rclpy's (de)serialization builds nested Python message objects: ~17 us to decode a TwistStamped,
which at ~70 deliveries per macro step would cost more than the physics. The graph's messages are
a header followed by float64 slots (geometry_msgs *Stamped) or by four sequences
(sensor_msgs/JointState), so they are packed and unpacked here with one `struct` call each and
published/received as raw bytes. The output is canonical CDR (exact length, zero padding);
tests/test_topics_cdr.py proves it against rclpy's own serializer for every layout.
"""
from __future__ import annotations

import struct
from operator import itemgetter
from typing import Callable, Sequence

ENCAPSULATION = b'\x00\x01\x00\x00'  # CDR_LE, no options
_HEAD = struct.Struct('<iI')
_U32 = struct.Struct('<I')

# Number of float64 slots after the header of each stamped geometry message, in field order.
GEOMETRY_SLOTS = {
    'geometry_msgs/msg/PoseStamped': ('pose.position.x', 'pose.position.y', 'pose.position.z',
                                      'pose.orientation.x', 'pose.orientation.y',
                                      'pose.orientation.z', 'pose.orientation.w'),
    'geometry_msgs/msg/TwistStamped': tuple(f'twist.{a}.{c}' for a in ('linear', 'angular')
                                            for c in 'xyz'),
    'geometry_msgs/msg/AccelStamped': tuple(f'accel.{a}.{c}' for a in ('linear', 'angular')
                                            for c in 'xyz'),
    'geometry_msgs/msg/WrenchStamped': tuple(f'wrench.{a}.{c}' for a in ('force', 'torque')
                                             for c in 'xyz'),
    'geometry_msgs/msg/PointStamped': ('point.x', 'point.y', 'point.z'),
    'geometry_msgs/msg/Vector3Stamped': ('vector.x', 'vector.y', 'vector.z'),
}
JOINT_STATE = 'sensor_msgs/msg/JointState'


class _Builder:
    """Accumulates a struct format for one message layout, tracking CDR alignment."""

    def __init__(self) -> None:
        self.fmt = ['<4siI']
        self.offset = 8          # body offset (after the encapsulation) once the stamp is written
        self.plan: list = []     # bytes (constant) or int (number of float64 values)

    def _align(self, n: int) -> None:
        pad = -self.offset % n
        if pad:
            self.fmt.append(f'{pad}x')
            self.offset += pad

    def const(self, data: bytes) -> None:
        self.fmt.append(f'{len(data)}s')
        self.plan.append(data)
        self.offset += len(data)

    def u32(self, value: int) -> None:
        self.scalar('I', value)

    def string(self, text: str) -> None:
        data = text.encode() + b'\x00'
        self.u32(len(data))
        self.const(data)

    def scalar(self, fmt: str, value: int) -> None:
        """A constant integer field ('b' int8, 'B' uint8, 'H' uint16, 'I' uint32), aligned."""
        size = struct.calcsize(fmt)
        self._align(size)
        self.const(struct.pack('<' + fmt, value))

    def float64s(self, n: int) -> None:
        if n:
            self._align(8)
            self.fmt.append(f'{n}d')
            self.plan.append(n)
            self.offset += 8 * n

    def build(self) -> 'Encoder':
        return Encoder(struct.Struct(''.join(self.fmt)), tuple(self.plan))


class Encoder:
    """Packs (stamp, float values) into CDR bytes for one fixed layout, and reads it back."""

    def __init__(self, packer: struct.Struct, plan: tuple):
        self._struct = packer
        self._pack = packer.pack
        self._plan = plan
        self.n_values = sum(p for p in plan if isinstance(p, int))
        # positions in packer.unpack(...) of the constants and of each value
        pos, self._const_pos, self._consts, self.value_pos = 3, [], [], []
        for p in plan:
            if isinstance(p, int):
                self.value_pos.extend(range(pos, pos + p))
                pos += p
            else:
                self._const_pos.append(pos)
                self._consts.append(p)
                pos += 1

    @property
    def size(self) -> int:
        """Length [bytes] of this layout's messages (canonical: no trailing padding)."""
        return self._struct.size

    def encode(self, stamp_ns: int, values: Sequence[float]) -> bytes:
        return self.pack(self.args(stamp_ns, values))

    def args(self, stamp_ns: int, values: Sequence[float]) -> list:
        """The packer's arguments; value j sits at args[value_pos[j]], sec and nsec at 1, 2."""
        if len(values) != self.n_values:
            raise ValueError(f'expected {self.n_values} values, got {len(values)}')
        sec, nsec = divmod(stamp_ns, 1_000_000_000)
        args = [ENCAPSULATION, sec, nsec]
        i = 0
        for p in self._plan:
            if isinstance(p, int):
                args.extend(values[i:i + p])
                i += p
            else:
                args.append(p)
        return args

    def pack(self, args: Sequence) -> bytes:
        """CDR bytes of a full argument list as made by args()."""
        return self._pack(*args)

    def matcher(self, positions: Sequence[int]) -> Callable[[bytes], tuple | None]:
        """match(data) -> (stamp_ns, values at `positions` of the value list), or None.

        None unless the bytes have exactly this layout (same length, frame id, names and array
        sizes): then the caller decodes them the general way. One unpack per message.
        """
        unpack, size = self._struct.unpack, self._struct.size
        consts = tuple([ENCAPSULATION, *self._consts])
        const_of = _getter([0, *self._const_pos])
        values_of = _getter([self.value_pos[i] for i in positions])

        def match(data) -> tuple | None:
            if len(data) != size:
                return None
            u = unpack(data)
            if const_of(u) != consts:
                return None
            return u[1] * 1_000_000_000 + u[2], values_of(u)
        return match


def _getter(positions: Sequence[int]) -> Callable[[tuple], tuple]:
    """u -> tuple of u at positions (also for zero or one position)."""
    if len(positions) == 1:
        (i,) = positions
        return lambda u: (u[i],)
    if not positions:
        return lambda u: ()
    return itemgetter(*positions)


def geometry_encoder(type_name: str, frame_id: str) -> Encoder:
    """Encoder for a stamped geometry message: values are all its float64 slots in order."""
    b = _Builder()
    b.string(frame_id)
    b.float64s(len(GEOMETRY_SLOTS[type_name]))
    return b.build()


def joint_state_encoder(frame_id: str, names: Sequence[str], n_position: int,
                        n_velocity: int, n_effort: int) -> Encoder:
    """Encoder for a JointState with fixed names: values are position + velocity + effort."""
    b = _Builder()
    b.string(frame_id)
    b.u32(len(names))
    for name in names:
        b.string(name)
    for n in (n_position, n_velocity, n_effort):
        b.u32(n)
        b.float64s(n)
    return b.build()


# navigation messages (ros/topics.py NAV_TOPICS): float64 slots after the strings, in order
ODOMETRY = 'nav_msgs/msg/Odometry'
IMU = 'sensor_msgs/msg/Imu'
NAV_SAT_FIX = 'sensor_msgs/msg/NavSatFix'
NAV_SLOTS = {
    ODOMETRY: (*(f'pose.pose.position.{c}' for c in 'xyz'),
               *(f'pose.pose.orientation.{c}' for c in 'xyzw'),
               *(f'pose.covariance.{i}' for i in range(36)),
               *(f'twist.twist.{a}.{c}' for a in ('linear', 'angular') for c in 'xyz'),
               *(f'twist.covariance.{i}' for i in range(36))),
    IMU: (*(f'orientation.{c}' for c in 'xyzw'),
          *(f'orientation_covariance.{i}' for i in range(9)),
          *(f'angular_velocity.{c}' for c in 'xyz'),
          *(f'angular_velocity_covariance.{i}' for i in range(9)),
          *(f'linear_acceleration.{c}' for c in 'xyz'),
          *(f'linear_acceleration_covariance.{i}' for i in range(9))),
    NAV_SAT_FIX: ('latitude', 'longitude', 'altitude',
                  *(f'position_covariance.{i}' for i in range(9))),
}
# sensor_msgs/NavSatStatus and NavSatFix constants
STATUS_FIX, SERVICE_GPS, COVARIANCE_TYPE_DIAGONAL_KNOWN = 0, 1, 2


def navigation_encoder(type_name: str, frame_id: str, child_frame_id: str = '') -> Encoder:
    """Encoder for one of the NAV_SLOTS messages: values are its float64 slots in order
    (NavSatFix: status STATUS_FIX, service GPS, covariance type DIAGONAL_KNOWN)."""
    b = _Builder()
    b.string(frame_id)
    if type_name == ODOMETRY:
        b.string(child_frame_id)
    if type_name == NAV_SAT_FIX:
        b.scalar('b', STATUS_FIX)
        b.scalar('H', SERVICE_GPS)
    b.float64s(len(NAV_SLOTS[type_name]))
    if type_name == NAV_SAT_FIX:
        b.scalar('B', COVARIANCE_TYPE_DIAGONAL_KNOWN)
    return b.build()


def clock_encoder() -> Encoder:
    """Encoder for rosgraph_msgs/Clock (no values)."""
    return _Builder().build()


def _check(data) -> None:
    if len(data) < 12 or data[0] != 0 or data[1] != 1:
        raise ValueError(f'not little-endian CDR: {bytes(data[:4])!r}')


def stamp_ns(data) -> int:
    """Header stamp (or Clock time) of a message whose first field is a Time, in ns."""
    sec, nsec = _HEAD.unpack_from(data, 4)
    return sec * 1_000_000_000 + nsec


def _after_frame(data) -> int:
    """Body offset just after the header's frame_id string."""
    (n,) = _U32.unpack_from(data, 12)
    return 12 + n


def decode_geometry(data, n_slots: int) -> tuple[int, tuple[float, ...]]:
    """(stamp_ns, float64 slots) of a stamped geometry message."""
    _check(data)
    offset = _after_frame(data)
    offset += -offset % 8
    return stamp_ns(data), struct.unpack_from(f'<{n_slots}d', data, 4 + offset)


# Layouts of JointStates seen before, by message length: (bytes from the frame id to the end of
# the names, names, [(struct, offset) of position, velocity, effort]). The graph's JointStates
# keep their names and array sizes from step to step, so after the first message a decode is one
# bytes comparison and three unpacks.
_JS_LAYOUTS: dict[int, list] = {}


def decode_joint_state(data) -> tuple[int, list[str], tuple, tuple, tuple]:
    """(stamp_ns, names, position, velocity, effort) of a sensor_msgs/JointState."""
    for prefix, names, arrays in _JS_LAYOUTS.get(len(data), ()):
        if data[12:12 + len(prefix)] == prefix and all(
                _U32.unpack_from(data, pos)[0] == n for _, _, pos, n in arrays):
            _check(data)
            return (stamp_ns(data), list(names),
                    *(fmt.unpack_from(data, off) for fmt, off, _, _ in arrays))
    return _decode_joint_state_slow(data)


def _decode_joint_state_slow(data) -> tuple[int, list[str], tuple, tuple, tuple]:
    _check(data)
    offset = _after_frame(data)
    offset += -offset % 4
    (count,) = _U32.unpack_from(data, 4 + offset)
    offset += 4
    names = []
    for _ in range(count):
        offset += -offset % 4
        (n,) = _U32.unpack_from(data, 4 + offset)
        names.append(bytes(data[8 + offset:8 + offset + n - 1]).decode())
        offset += 4 + n
    prefix = bytes(data[12:4 + offset])
    arrays, layout = [], []
    for _ in range(3):
        offset += -offset % 4
        count_pos = 4 + offset
        (n,) = _U32.unpack_from(data, count_pos)
        offset += 4
        if n:
            offset += -offset % 8
        fmt = struct.Struct(f'<{n}d')
        arrays.append(fmt.unpack_from(data, 4 + offset))
        layout.append((fmt, 4 + offset, count_pos, n))
        offset += 8 * n
    if 4 + offset == len(data):
        seen = _JS_LAYOUTS.setdefault(len(data), [])
        if len(seen) < 64:
            seen.append((prefix, tuple(names), layout))
    return stamp_ns(data), names, arrays[0], arrays[1], arrays[2]


def frame_id(data) -> str:
    """The header's frame_id of a message whose first field is a std_msgs/Header."""
    (n,) = _U32.unpack_from(data, 12)
    return bytes(data[16:15 + n]).decode('utf-8', 'replace') if n else ''
