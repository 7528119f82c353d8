"""
The nodes' CDR codec against rclpy's message conversion, per message.

The cell's high-rate messages as the nodes read and write them
(storm_ros.nodes.cdr): a 7-joint JointState (1 kHz) and a 31-point
JointTrajectory (every plan). The peer is rclpy's own conversion between the
same bytes and a message object alone: building the object from arrays, or
the arrays from it, is not counted for rclpy.
"""

import numpy as np
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from storm_ros.control.reference import JointCommand
from storm_ros.nodes.cdr import JointStateDecoder, JointStateEncoder
from storm_ros.nodes.messages import command_to_cdr, joint_state_arrays, trajectory_to_command
from storm_ros.robot.model import RobotModel
from storm_ros.tooling.bench.timing import header, measure, ratio
from trajectory_msgs.msg import JointTrajectory

POINTS = 31  # a 30-step plan and its start


def add_arguments(parser) -> None:
    parser.add_argument('--repeats', type=int, default=2000)


def run(args) -> None:
    robot = RobotModel.load()
    names, q = robot.joint_names, robot.ready
    encode_state, decode_state = JointStateEncoder(names), JointStateDecoder()
    state = encode_state(1.0, q, q, q)
    command = JointCommand(1.0, [q] * POINTS, [q] * POINTS, [q] * POINTS,
                           times=1.0 + 0.01 * np.arange(POINTS))
    trajectory = command_to_cdr(command, names)
    typed_state = deserialize_message(state, JointState)
    typed_trajectory = deserialize_message(trajectory, JointTrajectory)
    rows = [
        ('JointState to bytes', lambda: encode_state(1.0, q, q, q),
         lambda: serialize_message(typed_state)),
        ('JointState from bytes, to arrays',
         lambda: joint_state_arrays(decode_state(state), names),
         lambda: deserialize_message(state, JointState)),
        ('JointTrajectory to bytes', lambda: command_to_cdr(command, names),
         lambda: serialize_message(typed_trajectory)),
        ('JointTrajectory from bytes, to a checked command',
         lambda: trajectory_to_command(trajectory, names),
         lambda: deserialize_message(trajectory, JointTrajectory))]
    print(header())
    print(f'per message, {args.repeats} repeats; peer: rclpy (de)serialisation of the same '
          'message object alone')
    for label, ours, theirs in rows:
        mine, peer = measure(ours, args.repeats), measure(theirs, args.repeats)
        print(f'{label:50s} cdr: median {1e3 * mine.median_ms:7.1f} us p95 '
              f'{1e3 * mine.p95_ms:7.1f} us   rclpy: median {1e3 * peer.median_ms:7.1f} us '
              f'p95 {1e3 * peer.p95_ms:7.1f} us   {ratio(peer, mine):5.1f}x', flush=True)
