"""bag_recorder in a subprocess: what is published over DDS comes back from the bag."""

from geometry_msgs.msg import PoseStamped
import numpy as np
import pytest
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from ros_harness import fresh_domain_id, TestPeer as Peer
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from storm_ros.cell import NodeProcess
from storm_ros.nodes.qos import LATCHED
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
import yaml

TIMEOUT = 30.0
EVERY = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE)
"""Publisher QoS that loses nothing, so the bag must hold every message."""

STATES, COMMANDS, GOALS, LATE = 1000, 100, 3, 20
TOPICS = ['/joint_states', '/storm/command', '/goal_pose', '/late']


def publish_all(peer: Peer) -> None:
    """Publish the test's messages on every topic; /late only after the recorder runs."""
    node = peer.node
    states = node.create_publisher(JointState, '/joint_states', EVERY)
    commands = node.create_publisher(JointTrajectory, '/storm/command', EVERY)
    goals = node.create_publisher(PoseStamped, '/goal_pose', LATCHED)
    for publisher in (states, commands, goals):
        peer.wait_for(lambda p=publisher: p.get_subscription_count() > 0, TIMEOUT,
                      f'the recorder to subscribe {publisher.topic_name}')
    for i in range(STATES):
        states.publish(JointState(name=['a', 'b'], position=[i * 1e-3, -i * 1e-3]))
        if i % (STATES // COMMANDS) == 0:
            commands.publish(JointTrajectory(joint_names=['a', 'b'], points=[
                JointTrajectoryPoint(positions=[float(i), 0.0])]))
        if i % 10 == 0:
            peer.spin_for(0.002)
    for i in range(GOALS):
        msg = PoseStamped()
        msg.header.frame_id = 'panda_link0'
        msg.pose.position.x = 0.1 * (i + 1)
        goals.publish(msg)
    late = node.create_publisher(String, '/late', EVERY)
    peer.wait_for(lambda: late.get_subscription_count() > 0, TIMEOUT,
                  'the recorder to find a topic that appeared after it started')
    for i in range(LATE):
        late.publish(String(data=f'late {i}'))
    peer.spin_for(1.5)


def read_bag(path):
    """Return {topic: [messages]} and {topic: connection} read back with rosbags' Reader."""
    typestore = get_typestore(Stores.ROS2_JAZZY)
    messages, connections = {}, {}
    with Reader(path) as reader:
        for connection in reader.connections:
            connections[connection.topic] = connection
        for connection, _, raw in reader.messages():
            messages.setdefault(connection.topic, []).append(
                typestore.deserialize_cdr(raw, connection.msgtype))
    info = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    return messages, connections, info['storage_identifier'], info['version']


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_recorded_bag_holds_every_published_message(tmp_path, storage):
    domain = fresh_domain_id()
    bag = tmp_path / 'bag'
    recorder = NodeProcess('bag_recorder', domain, {
        'output': str(bag), 'storage': storage, 'topics': TOPICS}, tmp_path)
    peer = Peer(domain)
    try:
        publish_all(peer)
    finally:
        peer.close()
        code = recorder.stop()
    assert code == 0, recorder.output()
    messages, connections, stored_as, version = read_bag(bag)
    assert (stored_as, version) == (storage, 9)
    assert {t: len(m) for t, m in messages.items()} == {
        '/joint_states': STATES, '/storm/command': COMMANDS, '/goal_pose': GOALS,
        '/late': LATE}
    positions = np.array([m.position for m in messages['/joint_states']])
    np.testing.assert_allclose(positions[:, 0], np.arange(STATES) * 1e-3)
    assert [m.points[0].positions[0] for m in messages['/storm/command']] == [
        float(i) for i in range(0, STATES, STATES // COMMANDS)]
    assert [m.pose.position.x for m in messages['/goal_pose']] == pytest.approx([0.1, 0.2, 0.3])
    assert [m.data for m in messages['/late']] == [f'late {i}' for i in range(LATE)]
    assert connections['/joint_states'].msgtype == 'sensor_msgs/msg/JointState'
    goal_qos = connections['/goal_pose'].ext.offered_qos_profiles[0]
    assert goal_qos.durability.name == 'TRANSIENT_LOCAL'
    assert goal_qos.reliability.name == 'RELIABLE'


def test_an_existing_bag_is_never_overwritten(tmp_path):
    bag = tmp_path / 'bag'
    bag.mkdir()
    (bag / 'keep.txt').write_text('earlier recording')
    recorder = NodeProcess('bag_recorder', fresh_domain_id(), {'output': str(bag)}, tmp_path)
    recorder.process.wait(timeout=TIMEOUT)
    assert recorder.stop() == 1
    assert 'exists already' in recorder.output()
    assert [p.name for p in bag.iterdir()] == ['keep.txt']
    assert (bag / 'keep.txt').read_text() == 'earlier recording'
