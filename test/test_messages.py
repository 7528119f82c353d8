"""Message conversions that nodes use on their hot paths, against rclpy's own CDR."""

from builtin_interfaces.msg import Duration
from geometry_msgs.msg import PoseStamped
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from storm_ros.control.reference import JointCommand
from storm_ros.nodes.cdr import (
    decode_trajectory, encode_pose_stamped, JointStateDecoder, JointStateEncoder, sec_nanosec)
from storm_ros.nodes.messages import (
    command_to_cdr, joint_state_arrays, make_joint_state, seconds_to_stamp, stamp_to_seconds,
    trajectory_to_command)
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint


@pytest.mark.parametrize('names, frame_id', [(['a', 'bc'], ''), (['abc'], 'f'),
                                             ([f'panda_joint{i}' for i in range(7)], 'xyz')])
def test_joint_states_read_and_written_as_rclpy_does(names, frame_id):
    rng = np.random.default_rng(len(names))
    n = len(names)
    q, qd, effort = rng.normal(size=(3, n))
    msg = make_joint_state(names, seconds_to_stamp(12.345678901), q, None, effort)
    msg.header.frame_id = frame_id
    fields = JointStateDecoder()(serialize_message(msg))
    assert fields.header_stamp == (12, 345678901) and fields.frame_id == frame_id
    assert fields.name == names and fields.velocity.size == 0
    np.testing.assert_array_equal(fields.position, q)
    np.testing.assert_array_equal(fields.effort, effort)
    back = deserialize_message(JointStateEncoder(names, frame_id)(fields.header_stamp, q, qd),
                               JointState)
    assert (back.header.stamp.sec, back.header.stamp.nanosec) == (12, 345678901)
    assert back.name == names and back.header.frame_id == frame_id and len(back.effort) == 0
    np.testing.assert_array_equal(back.velocity, qd)


@pytest.mark.parametrize('names, frame_id', [(['a', 'bc'], ''), (['abc'], 'f'),
                                             ([f'panda_joint{i}' for i in range(7)], 'xyz')])
def test_full_joint_states_go_both_ways_with_rclpy(names, frame_id):
    decode, encode = JointStateDecoder(), JointStateEncoder(names, frame_id)
    for k in range(3):  # the decoder's second and third read the offsets it found
        q, qd, effort = np.random.default_rng(k).normal(size=(3, len(names)))
        msg = make_joint_state(names, seconds_to_stamp(3.25 + k), q, qd, effort)
        msg.header.frame_id = frame_id
        back = deserialize_message(encode(3.25 + k, q, qd, effort), JointState)
        fields = decode(serialize_message(msg))
        for got in (back, fields):
            assert got.name == names
            for field, values in (('position', q), ('velocity', qd), ('effort', effort)):
                np.testing.assert_array_equal(getattr(got, field), values)
        assert back.header == msg.header and fields.header_stamp == (3 + k, 250000000)
        if k:  # read at the offsets found: the three fields as rows of one view
            np.testing.assert_array_equal(fields.values, [q, qd, effort])


def test_one_decoder_follows_a_stream_whose_layout_changes():
    decode = JointStateDecoder()
    stream = [(['a', 'b'], 'f', 2), (['a', 'b'], 'f', 2), (['a', 'b'], 'g', 2),
              (['a', 'b'], 'g', 0), (['b', 'a'], 'g', 0), (['a', 'b', 'c'], 'g', 3),
              (['a', 'b', 'c'], 'g', 3)]
    for k, (names, frame_id, velocities) in enumerate(stream):
        q = np.arange(len(names)) + k
        data = JointStateEncoder(names, frame_id)((k, 7 * k), q, q[:velocities] / 2)
        fields = decode(data)
        assert fields.header_stamp == (k, 7 * k) and fields.frame_id == frame_id
        assert fields.name == names and fields.position.tolist() == q.tolist()
        assert fields.velocity.tolist() == (q[:velocities] / 2).tolist()
        assert fields.effort.size == 0


@pytest.mark.parametrize('frame_id', ['', 'panda_link0'])
def test_poses_read_by_rclpy_as_written(frame_id):
    position, quaternion = [0.1, -0.2, 0.3], [0.5, 0.5, -0.5, 0.5]
    msg = deserialize_message(encode_pose_stamped(4.000000007, frame_id, position, quaternion),
                              PoseStamped)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (4, 7)
    assert msg.header.frame_id == frame_id
    p, q = msg.pose.position, msg.pose.orientation
    assert [p.x, p.y, p.z] == position and [q.x, q.y, q.z, q.w] == quaternion


def test_decoded_joint_states_feed_the_same_checks_as_messages():
    names = ['a', 'b']
    msg = make_joint_state(['b', 'a'], seconds_to_stamp(1.0), [2.0, float('nan')], [0.0, 0.0])
    for given in (msg, JointStateDecoder()(serialize_message(msg))):
        with pytest.raises(ValueError, match='non-finite position'):
            joint_state_arrays(given, names)


def test_a_stream_state_with_a_nan_is_refused_by_its_one_check():
    names = [f'panda_joint{i}' for i in range(7)]
    decode, encode = JointStateDecoder(), JointStateEncoder(names)
    decode(encode(1.0, np.zeros(7), np.zeros(7), np.zeros(7)))
    fields = decode(encode(1.001, np.zeros(7), np.r_[np.zeros(6), np.nan], np.zeros(7)))
    assert fields.values is not None
    with pytest.raises(ValueError, match='non-finite velocity'):
        joint_state_arrays(fields, names)


@pytest.mark.parametrize('data', [b'', b'\x00\x01\x00\x00\x01', b'\x07\x07' + bytes(10),
                                  b'\x00\x01\x00\x00' + bytes(8) + b'\xff\xff\xff\x7f'])
def test_bytes_that_are_not_such_cdr_are_refused(data):
    with pytest.raises(ValueError, match='CDR'):
        JointStateDecoder()(data)
    with pytest.raises(ValueError, match='CDR'):
        trajectory_to_command(data, ['a'])


def seconds_to_duration(seconds):
    sec, nanosec = sec_nanosec(seconds)
    return Duration(sec=sec, nanosec=nanosec)


def trajectory_message(names):
    """Return a three-point JointTrajectory of len(names) joints, stamped 2.0 s."""
    n = len(names)
    msg = JointTrajectory(joint_names=list(names))
    msg.header.stamp = seconds_to_stamp(2.0)
    msg.points = [JointTrajectoryPoint(positions=[0.1 * k] * n, velocities=[float(k)] * n,
                                       accelerations=[0.0] * n,
                                       time_from_start=seconds_to_duration(0.05 + 0.02 * k))
                  for k in range(3)]
    return msg


def test_trajectory_round_trip_in_names_order():
    names = ['a', 'b', 'c']
    msg = trajectory_message(names)
    msg.joint_names = ['c', 'a', 'b']
    msg.points[1].positions = [3.0, 1.0, 2.0]
    command = trajectory_to_command(serialize_message(msg), names)
    np.testing.assert_allclose(command.times, [2.05, 2.07, 2.09])
    np.testing.assert_allclose(command.position[1], [1.0, 2.0, 3.0])
    back = trajectory_to_command(command_to_cdr(command, names), names)
    for field in ('times', 'position', 'velocity', 'acceleration'):
        np.testing.assert_allclose(getattr(back, field), getattr(command, field), atol=1e-9)


@pytest.mark.parametrize('points', [1, 2, 30])
@pytest.mark.parametrize('frame_id', ['', 'panda_link0'])
def test_trajectories_written_as_rclpy_reads_them(points, frame_id):
    rng = np.random.default_rng(points)
    names = [f'panda_joint{i}' for i in range(1, 8)]
    q, qd, qdd = rng.normal(size=(3, points, 7))
    command = JointCommand(-1.5, q, qd, qdd, times=-1.5 + 0.01 + 0.02 * np.arange(points))
    msg = deserialize_message(command_to_cdr(command, names, frame_id), JointTrajectory)
    assert msg.header.frame_id == frame_id and msg.joint_names == names
    assert stamp_to_seconds(msg.header.stamp) == pytest.approx(-1.5)
    assert len(msg.points) == points
    for k, point in enumerate(msg.points):
        np.testing.assert_array_equal(point.positions, q[k])
        np.testing.assert_array_equal(point.accelerations, qdd[k])
        assert len(point.effort) == 0
        assert stamp_to_seconds(point.time_from_start) == pytest.approx(0.01 + 0.02 * k)


def test_points_with_empty_or_extra_fields_are_read_point_by_point():
    names = ['a', 'b']
    msg = trajectory_message(names)
    msg.points[0].velocities = []
    msg.points[2].accelerations = []
    msg.points[1].effort = [5.0, 6.0]
    fields = decode_trajectory(serialize_message(msg))
    np.testing.assert_array_equal(fields.velocities, [[0, 0], [1, 1], [2, 2]])
    np.testing.assert_array_equal(fields.positions[:, 0], [0.0, 0.1, 0.2])
    np.testing.assert_allclose(fields.time_from_start, [0.05, 0.07, 0.09])


def _decreasing(msg):
    msg.points[2].time_from_start = seconds_to_duration(0.01)


def _no_points(msg):
    msg.points = []


def _short(msg):
    msg.points[1].velocities = [0.0]


def _nan(msg):
    msg.points[2].positions[0] = float('nan')


def _unknown(msg):
    msg.joint_names[0] = 'panda_joint9'


@pytest.mark.parametrize('spoil, reason', [
    (_decreasing, 'not strictly increasing'), (_no_points, 'no trajectory points'),
    (_short, 'point 1 has 1 velocities for 3 joints'), (_nan, 'position has NaN'),
    (_unknown, "unknown \\['panda_joint9'\\]")])
def test_bad_trajectories_are_refused_with_the_reason(spoil, reason):
    msg = trajectory_message(['a', 'b', 'c'])
    spoil(msg)
    with pytest.raises(ValueError, match=reason):
        trajectory_to_command(serialize_message(msg), ['a', 'b', 'c'])
