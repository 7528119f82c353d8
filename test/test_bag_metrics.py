"""The bag reader and the paper's metrics on a bag with a known, hand-computable motion."""

import math

import numpy as np
import pytest
from storm_ros import topics
from storm_ros.bag.reaching_metrics import MetricSettings, overshoot, ReachingMetrics
from storm_ros.bag.reader import read_cell_bag
from storm_ros.bag.recorder import BagRecorder
from storm_ros.collision.clearance import Clearance
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.world.scene import Scene

SPEED = 0.5
"""rad/s of joint 1 for the first MOVE seconds; all other joints rest."""
MOVE, REST, RATE = 1.0, 1.0, 1000
ACCELERATION_STEP = 0.02
"""The commanded acceleration of joint 2 grows by this much per 10 ms command (rad/s^2)."""


def stamp(typestore, seconds: float):
    header_type = typestore.types['std_msgs/msg/Header']
    time_type = typestore.types['builtin_interfaces/msg/Time']
    sec = math.floor(seconds)
    return header_type(stamp=time_type(sec=sec, nanosec=round((seconds - sec) * 1e9)),
                       frame_id='panda_link0')


def write_bag(path, robot, goals, goal_stamps=(0.0, 0.0)):
    """Joint 1 turns at SPEED for MOVE s, then rests; goals sent at 1 ms and MOVE + REST / 2."""
    bag = BagRecorder(path)
    store = bag.typestore
    types = store.types
    for topic, msgtype in ((topics.FILTERED_JOINT_STATES, 'sensor_msgs/msg/JointState'),
                           (topics.COMMAND, 'trajectory_msgs/msg/JointTrajectory'),
                           (topics.GOAL, 'geometry_msgs/msg/PoseStamped'),
                           (topics.DIAGNOSTICS, 'diagnostic_msgs/msg/DiagnosticArray')):
        bag.add_topic(topic, msgtype, [])
    names = robot.joint_names
    goal_times = [1 / RATE, MOVE + REST / 2]
    for k in range(int((MOVE + REST) * RATE)):
        t = (k + 1) / RATE
        q, qd = robot.ready.copy(), np.zeros(robot.dof)
        q[0] += SPEED * min(t, MOVE)
        qd[0] = SPEED if t <= MOVE else 0.0
        receive = int(1e9 * t)
        msg = types['sensor_msgs/msg/JointState'](
            header=stamp(store, t), name=names, position=q, velocity=qd,
            effort=np.zeros(robot.dof))
        bag.write(topics.FILTERED_JOINT_STATES, receive,
                  store.serialize_cdr(msg, 'sensor_msgs/msg/JointState'))
        if k % 10 == 0:
            qdd = np.zeros(robot.dof)
            qdd[1] = ACCELERATION_STEP * (k // 10)
            point = types['trajectory_msgs/msg/JointTrajectoryPoint'](
                positions=q, velocities=qd, accelerations=qdd, effort=np.zeros(0),
                time_from_start=types['builtin_interfaces/msg/Duration'](sec=0, nanosec=0))
            command = types['trajectory_msgs/msg/JointTrajectory'](
                header=stamp(store, t), joint_names=names, points=[point])
            bag.write(topics.COMMAND, receive + 1,
                      store.serialize_cdr(command, 'trajectory_msgs/msg/JointTrajectory'))
        for goal_time, goal_stamp, (position, quaternion) in zip(goal_times, goal_stamps, goals):
            if abs(t - goal_time) < 0.5 / RATE:
                pose = types['geometry_msgs/msg/Pose'](
                    position=types['geometry_msgs/msg/Point'](*position),
                    orientation=types['geometry_msgs/msg/Quaternion'](*quaternion))
                goal = types['geometry_msgs/msg/PoseStamped'](
                    header=stamp(store, goal_stamp), pose=pose)
                bag.write(topics.GOAL, receive + 2,
                          store.serialize_cdr(goal, 'geometry_msgs/msg/PoseStamped'))
    value = types['diagnostic_msgs/msg/KeyValue']
    status = types['diagnostic_msgs/msg/DiagnosticStatus'](
        level=0, name='/mppi_planner/controller', message='', hardware_id='',
        values=[value(key='latencies_ms', value='10.0 20.0 30.0')])
    diagnostics = types['diagnostic_msgs/msg/DiagnosticArray'](header=stamp(store, 0.5),
                                                               status=[status])
    bag.write(topics.DIAGNOSTICS, int(0.5e9),
              store.serialize_cdr(diagnostics, 'diagnostic_msgs/msg/DiagnosticArray'))
    bag.close()


@pytest.fixture(scope='module')
def measured(robot, tmp_path_factory):
    metrics = ReachingMetrics(Clearance(robot, Scene.load()),
                              MetricSettings.for_planner(MPPISettings.defaults()))
    moved = robot.ready.copy()
    moved[0] += SPEED * MOVE
    positions, quaternions = metrics.ee_poses(np.stack([moved, robot.ready]))
    path = tmp_path_factory.mktemp('bag') / 'bag'
    write_bag(path, robot, list(zip(positions, quaternions)))
    record = read_cell_bag(path, robot.joint_names)
    return record, metrics.segments(record), metrics


def test_reader_recovers_the_streams(measured, robot):
    record, _, _ = measured
    assert len(record.state_time) == (MOVE + REST) * RATE
    assert record.counts[topics.FILTERED_JOINT_STATES] == (MOVE + REST) * RATE
    assert [round(g.time, 3) for g in record.goals] == [0.001, MOVE + REST / 2]
    np.testing.assert_allclose(record.latency_ms, [10.0, 20.0, 30.0])


def test_a_part_of_the_record_holds_only_what_was_stamped_in_it(measured):
    record, _, _ = measured
    second_goal = record.goals[1].time
    part = record.between(second_goal, np.inf)
    assert part.state_time.min() >= second_goal and len(part.state_time) == pytest.approx(
        REST / 2 * RATE, abs=1)
    assert len(part.position) == len(part.velocity) == len(part.state_time)
    assert [g.time for g in part.goals] == [second_goal]
    assert (part.command_time >= second_goal).all() and len(part.command_time) > 0
    assert len(record.between(0.0, second_goal).goals) == 1


def test_a_goal_stamped_ahead_is_timed_at_its_stamp(robot, tmp_path):
    # As the planner applies it: a stamp behind the clock or from another clock counts
    # from the goal's arrival.
    goals = [(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))] * 2
    write_bag(tmp_path / 'bag', robot, goals, goal_stamps=(1.8e9, MOVE + REST / 2 + 0.25))
    record = read_cell_bag(tmp_path / 'bag', robot.joint_names)
    assert [round(g.time, 3) for g in record.goals] == [0.001, MOVE + REST / 2 + 0.25]


def test_segment_metrics_match_the_hand_computed_motion(measured, robot):
    _, (first, second), metrics = measured
    turned = SPEED * (MOVE - 1 / RATE)  # from the first state after the goal
    assert first.joint_path_length_rad == pytest.approx(turned, rel=1e-6)
    assert first.max_joint_velocity_rad_s == pytest.approx(SPEED)
    # Joint 1 turns about the base z axis: the EE moves on a circle of its horizontal radius.
    radius = np.linalg.norm(metrics.ee_poses(robot.ready[None])[0][0, :2])
    assert first.ee_path_length_m == pytest.approx(radius * turned, rel=1e-4)
    assert first.position_error_mm == pytest.approx(0.0, abs=1e-6)
    assert first.quaternion_error_pct == pytest.approx(0.0, abs=1e-6)
    # Inside 1 mm once the remaining arc is shorter than 1 mm.
    assert first.time_to_reach_s == pytest.approx(MOVE - 1e-3 / (radius * SPEED), abs=0.011)
    assert first.overshoot_mm == pytest.approx(0.0, abs=1e-9)  # it stops on the goal
    assert first.jerk_rad_s3 == pytest.approx(ACCELERATION_STEP / 0.01)
    assert (first.latency_median_ms, first.self_collision_steps) == (20.0, 0)
    assert first.min_clearance_mm > 0
    # The second goal is the ready pose: never reached, its error is the whole arc's chord.
    assert second.joint_path_length_rad == pytest.approx(0.0, abs=1e-9)
    assert math.isnan(second.time_to_reach_s)
    chord = 2 * radius * math.sin(SPEED * MOVE / 2)
    assert second.position_error_mm == pytest.approx(1e3 * chord, rel=1e-6)


def test_overshoot_is_the_distance_regained_after_the_closest_approach():
    assert overshoot([5.0, 3.0, 1.0, 2.5, 0.5, 0.8]) == pytest.approx(1.5)
    assert overshoot([3.0, 2.0, 2.0, 0.0]) == 0.0
