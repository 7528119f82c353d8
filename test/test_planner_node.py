"""mppi_planner node alone in a subprocess, talked to over DDS."""

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np
from ros_harness import fresh_domain_id, TestPeer as Peer
from sensor_msgs.msg import JointState
from storm_ros.cell import NodeProcess
from storm_ros.demo import load_goals
from storm_ros.nodes.diagnostics import DIAGNOSTICS_TOPIC
from storm_ros.nodes.messages import (
    arrays_to_pose, make_joint_state, seconds_to_stamp, stamp_to_seconds)
from storm_ros.nodes.qos import SENSOR
from trajectory_msgs.msg import JointTrajectory


def test_states_from_another_time_base_are_named_once_and_not_commanded(robot):
    domain = fresh_domain_id()
    process = NodeProcess('mppi_planner', domain)  # use_sim_time forgotten
    peer = Peer(domain)
    try:
        states = peer.node.create_publisher(JointState, '/storm/joint_states_filtered', SENSOR)
        commands = []
        peer.node.create_subscription(JointTrajectory, '/storm/command', commands.append, 10)
        peer.wait_for(lambda: states.get_subscription_count() > 0, 120.0, 'the planner')
        peer.wait_for(lambda: 'mppi_planner ready' in process.output(), 120.0, 'ready')
        for k in range(100):  # sim-time stamps, as the simulated cell's
            states.publish(make_joint_state(robot.joint_names, seconds_to_stamp(5.0 + 0.01 * k),
                                            robot.ready, np.zeros(robot.dof)))
            peer.spin_for(0.02)
        peer.spin_for(0.5)
        lines = [line for line in process.output().splitlines() if 'use_sim_time is false' in line]
        assert len(lines) == 1, process.output()
        assert 'set use_sim_time:=true' in lines[0]
        late = [c for c in commands if stamp_to_seconds(c.header.stamp) > 5.3]
        assert not late, 'commanding stops once the stamps are seen to be off the clock'
        assert process.alive()
    finally:
        peer.close()
        process.stop()


def test_a_state_far_off_the_plan_starts_a_new_episode_that_holds(robot):
    domain = fresh_domain_id()
    process = NodeProcess('mppi_planner', domain)  # wall clock: stamps from the peer's
    peer = Peer(domain)
    statuses = {}

    def on_diagnostics(msg):
        for status in msg.status:
            statuses[status.name] = {v.key: v.value for v in status.values}

    def publish_states(q, seconds: float) -> None:
        for _ in range(round(seconds / 0.01)):
            states.publish(make_joint_state(robot.joint_names,
                                            peer.node.get_clock().now().to_msg(), q,
                                            np.zeros(robot.dof)))
            peer.spin_for(0.01)

    def controller_status():
        return next((v for k, v in statuses.items() if k.endswith('/controller')), {})

    try:
        states = peer.node.create_publisher(JointState, '/storm/joint_states_filtered', SENSOR)
        goals = peer.node.create_publisher(PoseStamped, '/goal_pose', 10)
        peer.node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, on_diagnostics, 10)
        peer.wait_for(lambda: 'mppi_planner ready' in process.output(), 120.0, 'ready')
        peer.wait_for(lambda: goals.get_subscription_count() > 0, 30.0, 'the goal subscriber')
        publish_states(robot.ready, 0.5)
        goal = load_goals()[0]
        msg = PoseStamped()
        msg.header.frame_id = 'panda_link0'
        msg.pose = arrays_to_pose(goal['position'], goal['orientation'])
        goals.publish(msg)
        publish_states(robot.ready, 1.5)
        assert controller_status().get('status') == 'tracking goal', statuses
        publish_states(robot.ready + 0.6 * np.eye(robot.dof)[3], 1.5)
        lines = [line for line in process.output().splitlines() if 'optimiser restarted' in line]
        assert len(lines) == 1 and 'holding the pose until the next goal' in lines[0], lines
        assert controller_status().get('status') == 'holding (no goal)', statuses
        assert next(v for k, v in statuses.items() if k.endswith('mppi_planner'))[
            'new episodes'] == '1'
        assert process.alive()
    finally:
        peer.close()
        process.stop()
