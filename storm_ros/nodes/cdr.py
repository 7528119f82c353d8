"""
CDR bytes of the cell's high-rate message types, read and written without rclpy.

sensor_msgs/JointState (1 kHz), trajectory_msgs/JointTrajectory and
geometry_msgs/PoseStamped (every plan) cost a node more in rclpy's conversion
between messages and Python objects than in all it does with them (measured
in docs/realtime.md). The nodes subscribe to them raw, publish bytes, and go
between the bytes and numpy arrays with this module.

The format is plain CDR (XCDR1), what ROS 2's DDS middlewares put on the wire
and in bags: a 4-byte encapsulation header (byte 1: 1 little-endian, 0
big-endian), then the fields in order, each primitive aligned to its size
counted from the end of that header; a string is a uint32 length (the closing
NUL included), its bytes and the NUL; a sequence is a uint32 count and its
elements. Both byte orders are read, little-endian is written. Anything else
(another encapsulation, truncated bytes) raises ValueError with one line.
"""

from dataclasses import dataclass
import functools
import re
import struct
from typing import NamedTuple

import numpy as np

_ENCAPSULATION_LE = b'\x00\x01\x00\x00'
_ORIGIN = 4  # alignment counts from the end of the encapsulation header


def sec_nanosec(seconds: float) -> tuple[int, int]:
    """Return a time (s) as builtin_interfaces' (sec, nanosec), rounded to the nanosecond."""
    nanoseconds = int(round(seconds * 1e9))
    return nanoseconds // 1_000_000_000, nanoseconds % 1_000_000_000


class CdrReader:
    """Reads the fields of one CDR-serialized message in order."""

    def __init__(self, data: bytes):
        if len(data) < _ORIGIN or data[0] != 0 or data[1] not in (0, 1):
            raise ValueError('not a plain CDR-serialized message')
        self.order = '<' if data[1] == 1 else '>'
        self._data = data
        self._offset = _ORIGIN
        self.padding: list[tuple[int, int]] = []  # (offset, size) of the alignment bytes passed
        self._uint32 = struct.Struct(self.order + 'I')
        self._int32 = struct.Struct(self.order + 'i')
        self._double = np.dtype(self.order + 'f8')

    @property
    def offset(self) -> int:
        """Return the position of the next byte to read in the data."""
        return self._offset

    def align(self, alignment: int) -> None:
        """Move to the next multiple of ``alignment`` (counted from the payload start)."""
        self._take(0, alignment)

    def skip(self, size: int) -> None:
        """Move past ``size`` bytes."""
        self._take(size, 1)

    def _take(self, size: int, alignment: int) -> int:
        """Return where the next ``size`` bytes aligned to ``alignment`` start; move past."""
        start = self._offset + (-(self._offset - _ORIGIN)) % alignment
        if start + size > len(self._data):
            raise ValueError('CDR message ends early')
        if start > self._offset:
            self.padding.append((self._offset, start - self._offset))
        self._offset = start + size
        return start

    def uint32(self) -> int:
        return self._uint32.unpack_from(self._data, self._take(4, 4))[0]

    def int32(self) -> int:
        return self._int32.unpack_from(self._data, self._take(4, 4))[0]

    def sec_nanosec(self) -> tuple[int, int]:
        """Return a builtin_interfaces Time or Duration as its (int32 sec, uint32 nanosec)."""
        return self.int32(), self.uint32()

    def time(self) -> float:
        """Return a builtin_interfaces Time or Duration in s."""
        sec, nanosec = self.sec_nanosec()
        return sec + nanosec * 1e-9

    def string(self) -> str:
        length = self.uint32()
        start = self._take(length, 1)
        return self._data[start:start + max(length - 1, 0)].decode('utf-8', 'replace')

    def strings(self) -> list[str]:
        return [self.string() for _ in range(self.uint32())]

    def peek_records(self, dtype: np.dtype, count: int) -> np.ndarray | None:
        """
        Return the next ``count`` records of ``dtype`` without reading past them.

        None if the data is shorter or they would not start 4 bytes past an
        8-byte boundary.
        """
        start = self._offset
        if (start - _ORIGIN) % 8 != 4 or start + count * dtype.itemsize > len(self._data):
            return None
        return np.frombuffer(self._data, dtype, count, start)

    def remaining(self) -> int:
        """Return how many bytes are left."""
        return len(self._data) - self._offset

    def doubles(self) -> np.ndarray:
        """Return a sequence<float64> as a new (k,) float array."""
        count = self.uint32()
        if count == 0:
            return np.zeros(0)
        start = self._take(8 * count, 8)
        return np.frombuffer(self._data, self._double, count, start).astype(float)


class CdrWriter:
    """Writes the fields of one message in order as little-endian CDR."""

    def __init__(self):
        self._buffer = bytearray(_ENCAPSULATION_LE)

    def _align(self, alignment: int) -> None:
        self._buffer.extend(bytes((-(len(self._buffer) - _ORIGIN)) % alignment))

    def uint32(self, value: int) -> None:
        self._align(4)
        self._buffer.extend(struct.pack('<I', value))

    def time(self, value: float | tuple[int, int]) -> None:
        """Write a Time or Duration, given in s or as exact (sec, nanosec)."""
        self._align(4)
        self._buffer.extend(struct.pack(
            '<iI', *(value if isinstance(value, tuple) else sec_nanosec(value))))

    def string(self, text: str) -> None:
        encoded = text.encode('utf-8')
        self.uint32(len(encoded) + 1)
        self._buffer.extend(encoded + b'\x00')

    def strings(self, texts) -> None:
        self.uint32(len(texts))
        for text in texts:
            self.string(text)

    def doubles(self, values) -> None:
        values = np.ascontiguousarray(values, '<f8').reshape(-1)
        self.uint32(len(values))
        if len(values):
            self._align(8)
            self._buffer.extend(values.tobytes())

    def float64_array(self, values) -> None:
        """Write a fixed-size float64 array (or consecutive float64 fields): no count."""
        self._align(8)
        self._buffer.extend(np.ascontiguousarray(values, '<f8').tobytes())

    def raw(self, data: bytes) -> None:
        """Append bytes laid out by the caller (aligned as they need)."""
        self._buffer.extend(data)

    def data(self) -> bytes:
        """Return the message written so far."""
        return bytes(self._buffer)


class JointStateFields(NamedTuple):
    """
    A decoded sensor_msgs/JointState.

    It has the attributes of the message that messages.joint_state_arrays
    reads. header_stamp: the stamp as sent, (sec, nanosec); name: k joint
    names; position, velocity, effort: (k,) or (0,) rad, rad/s, N m, in the
    order of ``name``; values: the three as rows of one (3, k) view when all
    have k values, else None.
    """

    header_stamp: tuple[int, int]
    frame_id: str
    name: list[str]
    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray
    values: np.ndarray | None = None

    @property
    def stamp(self) -> float:
        """Return the header stamp in s."""
        return self.header_stamp[0] + self.header_stamp[1] * 1e-9


_STAMP_SIZE = 8  # int32 sec, uint32 nanosec, right after the encapsulation header
_VALUE_FIELDS = 3  # position, velocity, effort


@dataclass(frozen=True)
class _JointStateLayout:
    """
    Where the parts of one JointState message lie that vary within a stream.

    Messages of one stream differ only in their stamp (bytes 4-12), their
    values and their alignment bytes (which writers need not zero);
    ``pattern`` matches the messages of the same length with every other byte
    as in this one (one regular-expression match: 0.8 against 2.6 us for a
    comparison run by run), ``spans`` the (offset, count) of the position,
    velocity and effort doubles; ``stride`` the bytes from one field's values
    to the next when all three have one per joint (then equally spaced: each
    after a count and its padding), else None.
    """

    spans: tuple[tuple[int, int], ...]
    order: str
    frame_id: str
    names: list[str]
    stride: int | None
    pattern: re.Pattern

    @classmethod
    def parse(cls, data: bytes) -> tuple['_JointStateLayout', JointStateFields]:
        """Return the layout of one message and its fields, read field by field."""
        reader = CdrReader(data)
        stamp, frame_id, names = reader.sec_nanosec(), reader.string(), reader.strings()
        values, spans = [], []
        for _ in range(_VALUE_FIELDS):
            array = reader.doubles()
            values.append(array)
            spans.append((reader.offset - 8 * array.size, array.size))
        pattern, start = [], 0
        for cut, size in sorted([(_ORIGIN, _STAMP_SIZE), *((o, 8 * c) for o, c in spans),
                                 *reader.padding]):
            pattern += (re.escape(data[start:cut]), b'.{%d}' % size)
            start = cut + size
        pattern.append(re.escape(data[start:]))
        (first, count), (second, _), (third, _) = spans
        even = (count > 0 and all(c == count for _, c in spans)
                and second - first == third - second)
        layout = cls(tuple(spans), reader.order, frame_id, names,
                     second - first if even else None, re.compile(b''.join(pattern), re.DOTALL))
        return layout, JointStateFields(stamp, frame_id, names, *values)

    def matches(self, data: bytes) -> bool:
        """Whether a message has this layout: its length and all fixed bytes."""
        return self.pattern.fullmatch(data) is not None

    def values(self, buffer) -> np.ndarray:
        """Return the (3, n) view of the three value fields in a message's buffer (stride set)."""
        offset, count = self.spans[0]
        return np.ndarray((_VALUE_FIELDS, count), self.order + 'f8', buffer, offset,
                          (self.stride, 8))


class JointStateDecoder:
    """
    Decodes CDR-serialized sensor_msgs/JointState messages of one stream.

    A message is read field by field once; the following ones with the same
    bytes but for the stamp and the values (the names, the counts) are read at
    the offsets found then, the 1 kHz stream's three value fields as one view:
    4 us a message back to back (13 us before that view and the one-match
    layout check, docs/realtime.md, seventh session).
    """

    def __init__(self):
        self._layout = None

    def __call__(self, data: bytes) -> JointStateFields:
        """Return the fields of one message; its arrays may be read-only views into data."""
        layout = self._layout
        if layout is None or not layout.matches(data):
            self._layout, fields = _JointStateLayout.parse(data)
            return fields
        stamp = struct.unpack_from(layout.order + 'iI', data, _ORIGIN)
        if layout.stride is not None:  # the 1 kHz stream: one view for the three fields
            values = layout.values(data)
            return JointStateFields(stamp, layout.frame_id, layout.names, *values, values)
        return JointStateFields(stamp, layout.frame_id, layout.names, *(
            np.frombuffer(data, layout.order + 'f8', count, offset)
            for offset, count in layout.spans))


class JointStateEncoder:
    """Writes sensor_msgs/JointState messages of fixed joint names and frame as CDR bytes."""

    def __init__(self, names, frame_id: str = ''):
        self._after_stamp = _frame_and_names(frame_id, tuple(names))
        self._joints = len(names)
        zeros = np.zeros(self._joints)
        # a message with one value per joint in each field, written over for each call
        self._message = bytearray(self._write((0, 0), zeros, zeros, zeros))
        layout = _JointStateLayout.parse(bytes(self._message))[0]
        self._values = None if layout.stride is None else layout.values(self._message)

    def __call__(self, stamp: float | tuple[int, int], position, velocity=(),
                 effort=()) -> bytes:
        """
        Return one message.

        stamp: s, or exact (sec, nanosec); position, velocity, effort: (k,) in
        the order of the names, or empty.
        """
        values = self._values
        if values is None or not len(position) == len(velocity) == len(effort) == self._joints:
            return self._write(stamp, *(np.asarray(v, '<f8')
                                        for v in (position, velocity, effort)))
        values[0], values[1], values[2] = position, velocity, effort
        struct.pack_into('<iI', self._message, _ORIGIN,
                         *(stamp if isinstance(stamp, tuple) else sec_nanosec(stamp)))
        return bytes(self._message)

    def _write(self, stamp, position, velocity, effort) -> bytes:
        writer = CdrWriter()
        writer.time(stamp)
        writer.raw(self._after_stamp)
        for values in (position, velocity, effort):
            writer.doubles(values)
        return writer.data()


@functools.lru_cache(maxsize=8)
def _point_dtype(joints: int, order: str = '<') -> np.dtype:
    """
    Return the layout of a JointTrajectoryPoint starting 4 bytes past an 8-byte boundary.

    The point has ``joints`` positions, velocities and accelerations and no
    efforts. Every point after the first starts so (the first ends there whatever its
    start), which makes points 1.. one array of these records.
    """
    k = 8 * joints
    return np.dtype({
        'names': ['q_count', 'q', 'qd_count', 'qd', 'qdd_count', 'qdd', 'effort_count', 'sec',
                  'nanosec'],
        'formats': [order + 'u4', (order + 'f8', joints), order + 'u4', (order + 'f8', joints),
                    order + 'u4', (order + 'f8', joints), order + 'u4', order + 'i4',
                    order + 'u4'],
        'offsets': [0, 4, 4 + k, 12 + k, 12 + 2 * k, 20 + 2 * k, 20 + 3 * k, 24 + 3 * k,
                    28 + 3 * k],
        'itemsize': 32 + 3 * k})


@dataclass(frozen=True)
class TrajectoryFields:
    """
    A decoded trajectory_msgs/JointTrajectory.

    stamp: header stamp (s); joint_names: k names; positions, velocities,
    accelerations (P, k) rad, rad/s, rad/s^2 in the order of joint_names
    (points sent without velocities or accelerations: zeros, the ROS
    convention); time_from_start (P,) s. Efforts are read past, not kept.
    """

    stamp: float
    frame_id: str
    joint_names: list[str]
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    time_from_start: np.ndarray


_POINT_FIELDS = ('positions', 'velocities', 'accelerations')
_MIN_POINT_SIZE = 24  # four sequence counts and a Duration


def decode_trajectory(data: bytes) -> TrajectoryFields:
    """
    Return the fields of a CDR-serialized trajectory_msgs/JointTrajectory.

    ValueError also for a point whose positions, velocities or
    accelerations are not one per joint name (empty velocities and
    accelerations excepted).
    """
    reader = CdrReader(data)
    stamp, frame_id, names = reader.time(), reader.string(), reader.strings()
    count, joints = reader.uint32(), len(names)
    if count * _MIN_POINT_SIZE > reader.remaining():
        raise ValueError('CDR message ends early')
    arrays = [np.zeros((count, joints)) for _ in _POINT_FIELDS]
    times = np.zeros(count)
    layout = _point_dtype(joints, reader.order) if joints else None
    point = 0
    while point < count:
        records = None if layout is None else reader.peek_records(layout, count - point)
        if records is not None and _all_full(records, joints):
            for array, key in zip(arrays, ('q', 'qd', 'qdd')):
                array[point:] = records[key]
            times[point:] = records['sec'] + records['nanosec'] * 1e-9
            break
        for field, array in zip(_POINT_FIELDS, arrays):
            values = reader.doubles()
            if values.size == joints:
                array[point] = values
            elif values.size or field == 'positions':
                raise ValueError(f'point {point} has {values.size} {field} for {joints} joints')
        reader.doubles()
        times[point] = reader.time()
        point += 1
    return TrajectoryFields(stamp, frame_id, names, *arrays, times)


def _all_full(records: np.ndarray, joints: int) -> bool:
    """Return whether every point record has all three fields and no efforts."""
    return bool((records['effort_count'] == 0).all() and all(
        (records[key] == joints).all() for key in ('q_count', 'qd_count', 'qdd_count')))


def encode_trajectory(stamp: float, names, times, position, velocity, acceleration,
                      frame_id: str = '') -> bytes:
    """
    Return a trajectory_msgs/JointTrajectory as CDR bytes.

    stamp: header stamp (s); times (P,): when each point is due (s, the same
    clock; time_from_start = times - stamp); position, velocity, acceleration
    (P, k) in the order of ``names``; no efforts.
    """
    writer = CdrWriter()
    writer.time(stamp)
    writer.raw(_frame_and_names(frame_id, tuple(names)))
    writer.uint32(len(times))
    if len(times):
        writer.doubles(position[0])
        writer.doubles(velocity[0])
        writer.doubles(acceleration[0])
        writer.doubles(())
        writer.time(times[0] - stamp)
        records = np.zeros(len(times) - 1, _point_dtype(len(names)))
        for key, values in (('q', position), ('qd', velocity), ('qdd', acceleration)):
            records[key] = values[1:]
            records[key + '_count'] = len(names)
        nanoseconds = np.round((np.asarray(times[1:]) - stamp) * 1e9).astype(np.int64)
        records['sec'], records['nanosec'] = np.divmod(nanoseconds, 1_000_000_000)
        writer.raw(records.tobytes())
    return writer.data()


@functools.lru_cache(maxsize=16)
def _frame_and_names(frame_id: str, names: tuple[str, ...]) -> bytes:
    """
    Return the bytes between the stamp and the values of a JointState or JointTrajectory.

    Both start with a std_msgs/Header and a string[] of joint names. The bytes
    after the stamp start at one offset, so their alignment is the same in
    every message.
    """
    writer = CdrWriter()
    writer.time((0, 0))
    writer.string(frame_id)
    writer.strings(names)
    return writer.data()[_ORIGIN + _STAMP_SIZE:]


def encode_pose_stamped(stamp: float, frame_id: str, position, quaternion) -> bytes:
    """Return a geometry_msgs/PoseStamped as CDR bytes; position (3,) m, quaternion x y z w."""
    writer = CdrWriter()
    writer.time(stamp)
    writer.string(frame_id)
    writer.float64_array(np.concatenate([position, quaternion]))
    return writer.data()
