"""mppi_planner node alone in a subprocess, talked to over DDS."""

import numpy as np
from ros_harness import fresh_domain_id, TestPeer as Peer
from sensor_msgs.msg import JointState
from storm_ros.cell import NodeProcess
from storm_ros.nodes.messages import make_joint_state, seconds_to_stamp, stamp_to_seconds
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
