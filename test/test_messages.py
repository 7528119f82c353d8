"""Message conversions that nodes use on their hot paths."""

import numpy as np
import pytest
from rclpy.serialization import serialize_message
from storm_ros.nodes.messages import (
    command_to_trajectory, header_stamp, make_joint_state, seconds_to_duration, seconds_to_stamp,
    trajectory_to_command)
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint


@pytest.mark.parametrize('seconds', [0.0, 1.234, 86400.999])
def test_header_stamp_reads_the_serialized_stamp(seconds):
    msg = make_joint_state(['a', 'b'], seconds_to_stamp(seconds), np.zeros(2), np.ones(2))
    assert header_stamp(serialize_message(msg)) == pytest.approx(seconds, abs=1e-9)


@pytest.mark.parametrize('data', [b'', b'\x00\x01\x00\x00\x01', b'\x07\x07' + bytes(10)])
def test_header_stamp_refuses_what_is_not_cdr_with_a_header(data):
    with pytest.raises(ValueError, match='CDR'):
        header_stamp(data)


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
    command = trajectory_to_command(msg, names)
    np.testing.assert_allclose(command.times, [2.05, 2.07, 2.09])
    np.testing.assert_allclose(command.position[1], [1.0, 2.0, 3.0])
    back = trajectory_to_command(command_to_trajectory(command, names), names)
    for field in ('times', 'position', 'velocity', 'acceleration'):
        np.testing.assert_allclose(getattr(back, field), getattr(command, field), atol=1e-9)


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
        trajectory_to_command(msg, ['a', 'b', 'c'])
