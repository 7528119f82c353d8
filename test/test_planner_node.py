"""mppi_planner node alone in a subprocess, talked to over DDS."""

import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np
from ros_harness import fresh_domain_id, TestPeer as Peer
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from storm_ros import topics
from storm_ros.nodes.messages import (
    arrays_to_pose, make_joint_state, seconds_to_stamp, stamp_to_seconds)
from storm_ros.nodes.qos import RELIABLE, SENSOR
from storm_ros.tooling.cell_launcher import NodeProcess
from storm_ros.tooling.demo import load_goals
from trajectory_msgs.msg import JointTrajectory


def test_states_from_another_time_base_are_named_once_and_not_commanded(robot):
    domain = fresh_domain_id()
    process = NodeProcess('mppi_planner', domain)  # use_sim_time forgotten
    peer = Peer(domain)
    try:
        states = peer.node.create_publisher(JointState, topics.FILTERED_JOINT_STATES, SENSOR)
        commands = []
        peer.node.create_subscription(JointTrajectory, topics.COMMAND, commands.append, 10)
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

    def publish_until(q, status: str) -> bool:
        """Publish states at q until the planner reports ``status`` (a gap may read stale)."""
        end = time.monotonic() + 10.0
        while controller_status().get('status') != status and time.monotonic() < end:
            publish_states(q, 0.1)
        return controller_status().get('status') == status

    try:
        states = peer.node.create_publisher(JointState, topics.FILTERED_JOINT_STATES, SENSOR)
        goals = peer.node.create_publisher(PoseStamped, topics.GOAL, 10)
        peer.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, on_diagnostics, 10)
        peer.wait_for(lambda: 'mppi_planner ready' in process.output(), 120.0, 'ready')
        peer.wait_for(lambda: goals.get_subscription_count() > 0, 30.0, 'the goal subscriber')
        publish_states(robot.ready, 0.5)
        goal = load_goals()[0]
        msg = PoseStamped()
        msg.header.frame_id = 'panda_link0'
        msg.pose = arrays_to_pose(goal['position'], goal['orientation'])
        goals.publish(msg)
        publish_states(robot.ready, 1.5)
        assert publish_until(robot.ready, 'tracking goal'), statuses
        moved = robot.ready + 0.6 * np.eye(robot.dof)[3]
        publish_states(moved, 1.5)
        assert publish_until(moved, 'holding (no goal)'), statuses
        lines = [line for line in process.output().splitlines() if 'optimiser restarted' in line]
        assert len(lines) == 1 and 'holding the pose until the next goal' in lines[0], lines
        assert next(v for k, v in statuses.items() if k.endswith('mppi_planner'))[
            'new episodes'] == '1'
        assert process.alive()
    finally:
        peer.close()
        process.stop()


def test_a_fresh_state_after_a_gap_is_commanded_while_the_clock_stands(robot):
    """
    Lockstep after an input gap: the clock stands until a command comes.

    The gap makes the planner stale. The state that ends it comes while the
    simulator's clock stands (it waits for the command of that state and
    re-sends it); the planner must command it without waiting for the clock.
    """
    domain = fresh_domain_id()
    process = NodeProcess('mppi_planner', domain, {'use_sim_time': True})
    peer = Peer(domain)
    commands = []
    try:
        clock = peer.node.create_publisher(Clock, topics.CLOCK, RELIABLE)
        states = peer.node.create_publisher(JointState, topics.FILTERED_JOINT_STATES, SENSOR)
        peer.node.create_subscription(
            JointTrajectory, topics.COMMAND,
            lambda msg: commands.append(stamp_to_seconds(msg.header.stamp)), RELIABLE)
        peer.wait_for(lambda: 'mppi_planner ready' in process.output(), 120.0, 'ready')
        peer.wait_for(lambda: states.get_subscription_count() > 0, 30.0, 'the planner')

        def tick(t: float, with_state: bool) -> None:
            clock.publish(Clock(clock=seconds_to_stamp(t)))
            if with_state:
                states.publish(make_joint_state(robot.joint_names, seconds_to_stamp(t),
                                                robot.ready, np.zeros(robot.dof)))
            peer.spin_for(0.05)

        for k in range(20):
            tick(1.0 + 0.01 * k, True)
        peer.wait_for(lambda: commands, 30.0, 'commands')
        for k in range(21):  # the input stops, the clock runs on to 1.4 s
            tick(1.2 + 0.01 * k, False)
        peer.wait_for(lambda: 'commands stopped' in process.output(), 30.0, 'staleness')
        peer.spin_for(0.5)  # every timer due by 1.4 s has fired
        for _ in range(40):  # the clock stands; the state of its tick is re-sent
            tick(1.4, True)
        assert any(abs(stamp - 1.4) < 1e-6 for stamp in commands), (commands[-5:],
                                                                    process.output())
        assert process.alive()
    finally:
        peer.close()
        process.stop()


def test_a_simulator_waiting_between_the_planner_s_ticks_is_named(robot):
    """A lockstep simulator at 0.01 s waits at 1.11 s; a planner at 0.02 s never plans it."""
    domain = fresh_domain_id()
    process = NodeProcess('mppi_planner', domain, {'use_sim_time': True,
                                                   'control_period': 0.02})
    peer = Peer(domain)
    try:
        clock = peer.node.create_publisher(Clock, topics.CLOCK, RELIABLE)
        states = peer.node.create_publisher(JointState, topics.FILTERED_JOINT_STATES, SENSOR)
        peer.wait_for(lambda: 'mppi_planner ready' in process.output(), 120.0, 'ready')
        peer.wait_for(lambda: states.get_subscription_count() > 0, 30.0, 'the planner')

        def tick(t: float) -> None:
            clock.publish(Clock(clock=seconds_to_stamp(t)))
            states.publish(make_joint_state(robot.joint_names, seconds_to_stamp(t),
                                            robot.ready, np.zeros(robot.dof)))
            peer.spin_for(0.05)

        for k in range(11):
            tick(1.0 + 0.01 * k)
        for _ in range(10):  # waiting at 1.10 s, a tick of both: no mismatch
            tick(1.1)
        assert 'control_period' not in process.output()
        for _ in range(10):
            tick(1.11)
        lines = [line for line in process.output().splitlines() if 'control_period' in line]
        assert len(lines) == 1 and 'waits at t = 1.110 s' in lines[0], process.output()
        assert process.alive()
    finally:
        peer.close()
        process.stop()


def test_a_goal_between_a_restarted_clock_s_first_states_and_its_clock_is_kept(robot):
    """
    A restarted simulator's states can reach the planner seconds before its /clock.

    A goal that comes in between was sent for the new run: the clock's jump
    back must not forget it, as it forgets the old run's goal.
    """
    domain = fresh_domain_id()
    process = NodeProcess('mppi_planner', domain, {'use_sim_time': True})
    peer = Peer(domain)
    statuses = {}

    def on_diagnostics(msg):
        for status in msg.status:
            statuses[status.name] = {v.key: v.value for v in status.values}

    def controller_status() -> str:
        return next((v for k, v in statuses.items() if k.endswith('/controller')), {}).get(
            'status')

    try:
        clock = peer.node.create_publisher(Clock, topics.CLOCK, RELIABLE)
        states = peer.node.create_publisher(JointState, topics.FILTERED_JOINT_STATES, SENSOR)
        goals = peer.node.create_publisher(PoseStamped, topics.GOAL, RELIABLE)
        peer.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, on_diagnostics, 10)
        peer.wait_for(lambda: 'mppi_planner ready' in process.output(), 120.0, 'ready')
        peer.wait_for(lambda: goals.get_subscription_count() > 0, 30.0, 'the goal subscriber')

        def tick(t: float, with_clock: bool = True) -> None:
            if with_clock:
                clock.publish(Clock(clock=seconds_to_stamp(t)))
            states.publish(make_joint_state(robot.joint_names, seconds_to_stamp(t),
                                            robot.ready, np.zeros(robot.dof)))
            peer.spin_for(0.02)

        for k in range(50):  # the old run of the clock
            tick(20.0 + 0.01 * k)
        for _ in range(10):  # the new run's first state; its /clock not heard yet
            tick(0.0, with_clock=False)
        goal = load_goals()[0]
        msg = PoseStamped(pose=arrays_to_pose(goal['position'], goal['orientation']))
        msg.header.frame_id = 'panda_link0'
        goals.publish(msg)
        peer.wait_for(lambda: 'new goal from 0.000 s' in process.output(), 30.0, 'the goal')
        for k in range(150):  # the new clock arrives and runs
            tick(0.01 * k)
        assert 'the clock went back' in process.output()
        peer.wait_for(lambda: controller_status() == 'tracking goal', 30.0,
                      f'a goal after the clock reset (status {controller_status()})')
        assert process.alive()
    finally:
        peer.close()
        process.stop()
