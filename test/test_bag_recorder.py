"""bag_recorder in a subprocess: what is published over DDS comes back from the bag."""

import shutil
import subprocess

from geometry_msgs.msg import PoseStamped
from mcap.reader import make_reader
import numpy as np
import pytest
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from ros_harness import fresh_domain_id, TestPeer as Peer
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from storm_ros import topics
from storm_ros.bag.reader import read_cell_bag
from storm_ros.bag.recorder import BagRecorder
from storm_ros.bag.repair import repair
from storm_ros.nodes.qos import LATCHED
from storm_ros.tooling.cell_launcher import NodeProcess
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
import yaml

TIMEOUT = 30.0
EVERY = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE)
"""Publisher QoS that loses nothing, so the bag must hold every message."""

STATES, COMMANDS, GOALS, LATE = 1000, 100, 3, 20
TOPICS = [topics.JOINT_STATES, topics.COMMAND, topics.GOAL, '/late']


def publish_all(peer: Peer) -> None:
    """Publish the test's messages on every topic; /late only after the recorder runs."""
    node = peer.node
    states = node.create_publisher(JointState, topics.JOINT_STATES, EVERY)
    commands = node.create_publisher(JointTrajectory, topics.COMMAND, EVERY)
    goals = node.create_publisher(PoseStamped, topics.GOAL, LATCHED)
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
        topics.JOINT_STATES: STATES, topics.COMMAND: COMMANDS, topics.GOAL: GOALS,
        '/late': LATE}
    positions = np.array([m.position for m in messages[topics.JOINT_STATES]])
    np.testing.assert_allclose(positions[:, 0], np.arange(STATES) * 1e-3)
    assert [m.points[0].positions[0] for m in messages[topics.COMMAND]] == [
        float(i) for i in range(0, STATES, STATES // COMMANDS)]
    assert [m.pose.position.x for m in messages[topics.GOAL]] == pytest.approx([0.1, 0.2, 0.3])
    assert [m.data for m in messages['/late']] == [f'late {i}' for i in range(LATE)]
    assert connections[topics.JOINT_STATES].msgtype == 'sensor_msgs/msg/JointState'
    goal_qos = connections[topics.GOAL].ext.offered_qos_profiles[0]
    assert goal_qos.durability.name == 'TRANSIENT_LOCAL'
    assert goal_qos.reliability.name == 'RELIABLE'
    before = {p.name: p.read_bytes() for p in bag.iterdir()}
    assert repair(bag) is None, 'a closed bag is complete'
    assert {p.name: p.read_bytes() for p in bag.iterdir()} == before


def test_an_existing_bag_is_never_overwritten(tmp_path):
    bag = tmp_path / 'bag'
    bag.mkdir()
    (bag / 'keep.txt').write_text('earlier recording')
    recorder = NodeProcess('bag_recorder', fresh_domain_id(), {'output': str(bag)}, tmp_path)
    recorder.process.wait(timeout=TIMEOUT)
    assert recorder.stop() == 1
    assert 'exists already' in one_error_line(recorder.output())
    assert [p.name for p in bag.iterdir()] == ['keep.txt']
    assert (bag / 'keep.txt').read_text() == 'earlier recording'


def one_error_line(output: str) -> str:
    """Return the only line of a node's output that is not an [INFO] log line."""
    others = [line for line in output.splitlines() if line and not line.startswith('[INFO]')]
    assert len(others) == 1, output
    return others[0]


def test_an_output_folder_that_cannot_be_created_is_one_error_line(tmp_path):
    (tmp_path / 'file').write_text('not a folder')
    recorder = NodeProcess('bag_recorder', fresh_domain_id(),
                           {'output': str(tmp_path / 'file' / 'bag')}, tmp_path)
    recorder.process.wait(timeout=TIMEOUT)
    assert recorder.stop() == 1
    assert 'Not a directory' in one_error_line(recorder.output())


FLUSH = 0.2
"""flush_period (s) of the crash tests: what a kill -9 may lose."""
SETTLE = 5 * FLUSH
"""Wait (s) after which every message received before it must be in the file."""
KEPT, NEWEST = 300, 100
"""Messages published SETTLE before the kill, and just before it."""


def publish_states(peer: Peer, publisher, first: int, count: int) -> None:
    """Publish ``count`` JointStates of joint 'a' at positions first, first + 1, ..."""
    peer.wait_for(lambda: publisher.get_subscription_count() > 0, TIMEOUT,
                  f'the recorder to subscribe {publisher.topic_name}')
    for i in range(first, first + count):
        publisher.publish(JointState(name=['a'], position=[float(i)], velocity=[0.0]))
        if i % 10 == 0:
            peer.spin_for(0.002)


def read_mcap(path) -> tuple[int, list[tuple[int, bytes]]]:
    """Read an MCAP file with the mcap library: summary message count, (log time ns, CDR)."""
    with path.open('rb') as file:
        reader = make_reader(file)
        count = reader.get_summary().statistics.message_count
        messages = [(message.log_time, message.data) for _, _, message in reader.iter_messages()]
    return count, messages


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_kill_9_loses_only_the_newest_flush_period_after_repair(tmp_path, storage):
    domain = fresh_domain_id()
    bag = tmp_path / 'bag'
    recorder = NodeProcess('bag_recorder', domain, {
        'output': str(bag), 'storage': storage, 'topics': [topics.FILTERED_JOINT_STATES],
        'flush_period': FLUSH}, tmp_path)
    peer = Peer(domain)
    try:
        publisher = peer.node.create_publisher(JointState, topics.FILTERED_JOINT_STATES, EVERY)
        publish_states(peer, publisher, 0, KEPT)
        peer.spin_for(SETTLE)
        publish_states(peer, publisher, KEPT, NEWEST)
        recorder.process.kill()
    finally:
        peer.close()
        recorder.stop()
    assert not (bag / 'metadata.yaml').exists()
    counts = repair(bag)
    recovered = counts[topics.FILTERED_JOINT_STATES]
    assert KEPT <= recovered <= KEPT + NEWEST
    record = read_cell_bag(bag, ['a'])
    np.testing.assert_array_equal(record.position[:, 0], np.arange(recovered))
    assert record.counts == counts
    if storage == 'mcap':
        count, messages = read_mcap(bag / 'bag.mcap')
        typestore = get_typestore(Stores.ROS2_JAZZY)
        assert count == recovered
        assert [typestore.deserialize_cdr(data, 'sensor_msgs/msg/JointState').position[0]
                for _, data in messages] == list(range(recovered))


DISK_SIZE = 2**20
"""Size (bytes) of the tmpfs that fills during the full-disk test."""
BIG = 10000
"""Characters of each message that fills it."""
FILL = 2 * DISK_SIZE // BIG
"""Messages published: twice what the disk holds."""
FULL_DISK_ERRORS = {'mcap': 'No space left on device', 'sqlite3': 'database or disk is full'}


@pytest.fixture
def small_disk(tmp_path):
    """Mount a DISK_SIZE tmpfs at tmp_path / 'disk' (needs root: skipped otherwise)."""
    disk = tmp_path / 'disk'
    disk.mkdir()
    if shutil.which('mount') is None:
        pytest.skip('no mount command to make a small disk')
    mounted = subprocess.run(['mount', '-t', 'tmpfs', '-o', f'size={DISK_SIZE}', 'tmpfs',
                              str(disk)], capture_output=True, text=True)
    if mounted.returncode:
        pytest.skip(f'cannot mount a small tmpfs (needs root): {mounted.stderr.strip()}')
    yield disk
    subprocess.run(['umount', str(disk)], check=True)


@pytest.mark.parametrize('storage', FULL_DISK_ERRORS)
def test_a_full_disk_is_one_error_line_and_the_bag_stays_repairable(
        tmp_path, small_disk, storage):
    domain = fresh_domain_id()
    recorder = NodeProcess('bag_recorder', domain, {
        'output': str(small_disk / 'bag'), 'storage': storage, 'topics': ['/big'],
        'flush_period': FLUSH}, tmp_path)
    peer = Peer(domain)
    try:
        publisher = peer.node.create_publisher(String, '/big', EVERY)
        peer.wait_for(lambda: publisher.get_subscription_count() > 0, TIMEOUT,
                      'the recorder to subscribe /big')
        for i in range(FILL):
            publisher.publish(String(data=f'{i} ' + 'x' * BIG))
            peer.spin_for(0.005)
        recorder.process.wait(timeout=TIMEOUT)
    finally:
        peer.close()
        code = recorder.stop()
    assert code == 1
    assert FULL_DISK_ERRORS[storage] in one_error_line(recorder.output())
    bag = tmp_path / 'bag'
    shutil.copytree(small_disk / 'bag', bag)  # where the repair has room
    counts = repair(bag)
    typestore = get_typestore(Stores.ROS2_JAZZY)
    with Reader(bag) as reader:
        indices = [int(typestore.deserialize_cdr(raw, c.msgtype).data.split()[0])
                   for c, _, raw in reader.messages()]
    assert indices == list(range(counts['/big']))
    assert 0 < len(indices) < FILL


def test_repair_drops_a_partial_last_record(tmp_path):
    bag = tmp_path / 'bag'
    msgtype = 'std_msgs/msg/String'
    recorder = BagRecorder(bag)
    recorder.add_topic('/chatter', msgtype, [])
    for first in (0, KEPT):
        for i in range(first, first + KEPT):
            recorder.write('/chatter', i, recorder.typestore.serialize_cdr(
                recorder.typestore.types[msgtype](data=f'{i} ' + 'x' * 100), msgtype))
        recorder.flush()
        if first == 0:
            second_chunk = (bag / 'bag.mcap').stat().st_size
    written = (bag / 'bag.mcap').read_bytes()  # what a kill -9 would leave now
    recorder.close()
    # cut in the second chunk's record header, its fields, its messages
    for cut in (second_chunk + 5, second_chunk + 20, (second_chunk + len(written)) // 2):
        folder = tmp_path / f'cut{cut}'
        folder.mkdir()
        (folder / 'bag.mcap').write_bytes(written[:cut])
        assert repair(folder) == {'/chatter': KEPT}
        assert sorted(p.name for p in folder.iterdir()) == [f'{folder.name}.mcap',
                                                            'metadata.yaml']
        with Reader(folder) as reader:
            assert [t for _, t, _ in reader.messages()] == list(range(KEPT))
        count, messages = read_mcap(folder / f'{folder.name}.mcap')
        assert (count, [t for t, _ in messages]) == (KEPT, list(range(KEPT)))
