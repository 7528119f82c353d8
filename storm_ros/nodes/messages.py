"""
Conversions between ROS messages and numpy arrays, with validation.

Every ``*_to_*`` reader raises ValueError with a one-line reason for bad input,
so a node can log it once and keep its last good state.
"""


from builtin_interfaces.msg import Time
from geometry_msgs.msg import Pose
import numpy as np
from sensor_msgs.msg import JointState, PointCloud2, PointField
from storm_ros.control.reference import JointCommand
from storm_ros.nodes.cdr import (
    decode_trajectory, encode_trajectory, JointStateFields, sec_nanosec)

_FLOAT32 = PointField.FLOAT32


def stamp_to_seconds(stamp: Time) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def seconds_to_stamp(seconds: float) -> Time:
    sec, nanosec = sec_nanosec(seconds)
    return Time(sec=sec, nanosec=nanosec)


def trajectory_to_command(data: bytes, names: list[str]) -> JointCommand:
    """
    Return CDR bytes of a JointTrajectory as a JointCommand with joints in ``names`` order.

    Point i is due at header.stamp + its time_from_start; empty velocities or
    accelerations read as zeros. Raises ValueError (one line) for bytes that
    are not such a message, missing, unknown or repeated joints, no points,
    wrong lengths, non-finite values or times that do not increase.
    """
    msg = decode_trajectory(data)
    if not msg.time_from_start.size:
        raise ValueError('no trajectory points')
    times = msg.stamp + msg.time_from_start
    if msg.joint_names == names:  # the planner's order: no reordering
        return JointCommand(msg.stamp, msg.positions, msg.velocities, msg.accelerations, times)
    index = {name: i for i, name in enumerate(msg.joint_names)}
    unknown = sorted(set(index) - set(names))
    missing = [name for name in names if name not in index]
    if unknown or missing or len(index) != len(msg.joint_names):
        raise ValueError(f'joint names: missing {missing}, unknown {unknown}, '
                         f'{len(msg.joint_names) - len(index)} repeated')
    order = [index[name] for name in names]
    return JointCommand(msg.stamp, msg.positions[:, order], msg.velocities[:, order],
                        msg.accelerations[:, order], times)


def command_to_cdr(command: JointCommand, names: list[str], frame_id: str = '') -> bytes:
    """Return a JointCommand (joints in ``names`` order) as CDR bytes of a JointTrajectory."""
    return encode_trajectory(command.stamp, names, command.times, command.position,
                             command.velocity, command.acceleration, frame_id)


def joint_state_arrays(msg: JointState | JointStateFields, names: list[str]):
    """
    (q, qd, effort) arrays (n,) in ``names`` order; qd/effort None when not sent.

    ``msg``: a JointState, or one decoded from CDR bytes (cdr.JointStateDecoder).

    Raises ValueError for missing, unknown or repeated joints, length mismatches
    and non-finite values.
    """
    block = getattr(msg, 'values', None)  # a decoded stream message: one check for all
    if block is not None and msg.name == names and np.isfinite(block).all():
        return msg.position, msg.velocity, msg.effort
    order = None  # the names in order: no reordering (the 1 kHz case)
    if list(msg.name) != names:
        index = {name: i for i, name in enumerate(msg.name)}
        if len(index) != len(msg.name):
            raise ValueError('repeated joint names')
        unknown = sorted(set(index) - set(names))
        missing = [name for name in names if name not in index]
        if unknown or missing:
            raise ValueError(f'joints missing {missing}, unknown {unknown}')
        order = [index[name] for name in names]
    arrays = []
    for field in ('position', 'velocity', 'effort'):
        values = np.asarray(getattr(msg, field), dtype=float)
        if values.size == 0 and field != 'position':
            arrays.append(None)
            continue
        if values.size != len(msg.name):
            raise ValueError(f'{field} has {values.size} values for {len(msg.name)} joints')
        if order is not None:
            values = values[order]
        if not np.isfinite(values).all():
            raise ValueError(f'non-finite {field}')
        arrays.append(values)
    return tuple(arrays)


def make_joint_state(names: list[str], stamp: Time, position, velocity=None,
                     effort=None) -> JointState:
    msg = JointState()
    msg.header.stamp = stamp
    msg.name = list(names)
    msg.position = [float(v) for v in position]
    msg.velocity = [] if velocity is None else [float(v) for v in velocity]
    msg.effort = [] if effort is None else [float(v) for v in effort]
    return msg


def pose_to_arrays(pose: Pose):
    """(position (3,), quaternion (4,) x y z w) of a Pose; ValueError if not finite."""
    position = np.array([pose.position.x, pose.position.y, pose.position.z])
    quat = np.array([pose.orientation.x, pose.orientation.y, pose.orientation.z,
                     pose.orientation.w])
    if not (np.all(np.isfinite(position)) and np.all(np.isfinite(quat))):
        raise ValueError('pose has NaN or infinite values')
    return position, quat


def arrays_to_pose(position, quat_xyzw) -> Pose:
    pose = Pose()
    pose.position.x, pose.position.y, pose.position.z = (float(v) for v in position)
    (pose.orientation.x, pose.orientation.y, pose.orientation.z,
     pose.orientation.w) = (float(v) for v in quat_xyzw)
    return pose


def cloud_to_xyz(msg: PointCloud2) -> np.ndarray:
    """
    Points (N, 3) float32 of a PointCloud2 with float32 x, y, z fields.

    Works for organised and unorganised clouds and both endiannesses; other
    fields are ignored; points with a NaN or infinite coordinate are dropped.
    """
    fields = {field.name: field for field in msg.fields}
    for axis in 'xyz':
        field = fields.get(axis)
        if field is None:
            raise ValueError(f'PointCloud2 has no {axis!r} field')
        if field.datatype != _FLOAT32 or field.count not in (0, 1):
            raise ValueError(f'PointCloud2 field {axis!r} is not a single float32')
    count = msg.width * msg.height
    if count == 0:
        return np.zeros((0, 3), np.float32)
    if msg.point_step < 12 or msg.row_step < msg.width * msg.point_step:
        raise ValueError('PointCloud2 point_step/row_step inconsistent with its fields')
    if len(msg.data) < msg.row_step * msg.height:
        raise ValueError('PointCloud2 data shorter than row_step * height')
    order = '>' if msg.is_bigendian else '<'
    dtype = np.dtype({'names': list('xyz'), 'formats': [order + 'f4'] * 3,
                      'offsets': [fields[a].offset for a in 'xyz'],
                      'itemsize': msg.point_step})
    data = np.frombuffer(bytes(msg.data), dtype=np.uint8)
    rows = data[:msg.row_step * msg.height].reshape(msg.height, msg.row_step)
    rows = np.ascontiguousarray(rows[:, :msg.width * msg.point_step])
    records = rows.reshape(-1).view(dtype)
    points = np.stack([records[a].astype(np.float32) for a in 'xyz'], axis=1)
    return points[np.all(np.isfinite(points), axis=1)]


def xyz_to_cloud(points: np.ndarray, frame_id: str, stamp: Time) -> PointCloud2:
    """Unorganised little-endian PointCloud2 of points (N, 3)."""
    points = np.ascontiguousarray(points, dtype='<f4').reshape(-1, 3)
    msg = PointCloud2()
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    msg.height, msg.width = 1, len(points)
    msg.fields = [PointField(name=a, offset=4 * i, datatype=_FLOAT32, count=1)
                  for i, a in enumerate('xyz')]
    msg.is_bigendian = False
    msg.point_step, msg.row_step = 12, 12 * len(points)
    msg.is_dense = True
    msg.data = points.tobytes()
    return msg
