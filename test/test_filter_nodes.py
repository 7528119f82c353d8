"""joint_state_filter and pointcloud_filter nodes in subprocesses, talked to over DDS."""

from builtin_interfaces.msg import Time
from clouds import BOX_TOP, synthetic_frame
from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
import pytest
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.serialization import serialize_message
from ros_harness import fresh_domain_id, TestPeer as Peer
from sensor_msgs.msg import JointState, PointCloud2, PointField
from storm_ros import topics
from storm_ros.camera_settings import load_camera_settings
from storm_ros.estimation.predictive_ema import JointStateFilterSettings, PredictiveEmaFilter
from storm_ros.nodes.messages import cloud_to_xyz, make_joint_state, xyz_to_cloud
from storm_ros.nodes.qos import LATCHED, RELIABLE, SENSOR
from storm_ros.tooling.cell_launcher import NodeProcess
import torch
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

TIMEOUT = 30.0
QUIET = 0.5
"""Seconds to wait for a message that must not come."""


def stamp(ms: int) -> Time:
    """Return the stamp ``ms`` milliseconds after t = 100 s."""
    return Time(sec=100 + ms // 1000, nanosec=(ms % 1000) * 1_000_000)


class Recorder:
    """Keep every message of a subscription."""

    def __init__(self, peer: Peer, msg_type, topic: str, qos):
        self.messages = []
        self.subscription = peer.node.create_subscription(msg_type, topic,
                                                          self.messages.append, qos)

    def matched(self) -> bool:
        """Whether a publisher of the topic is matched."""
        return self.subscription.get_publisher_count() > 0


def log_lines(process: NodeProcess, text: str) -> int:
    """Return how many lines of the node's log contain ``text``."""
    return sum(text in line for line in process.output().splitlines())


def fault_lines(process: NodeProcess, kind: str) -> int:
    """Return how many log lines report a fault of ``kind`` (not e.g. 'lost /storm/command')."""
    return log_lines(process, f']: {kind}: ')


def diagnostics_values(messages: list, node_name: str) -> dict:
    """Return the key/values of the newest /diagnostics status of ``node_name``."""
    for msg in reversed(messages):
        for status in msg.status:
            if status.name.endswith(node_name):
                return {kv.key: kv.value for kv in status.values}
    return {}


# joint_state_filter ------------------------------------------------------------------------


@pytest.fixture(scope='module')
def joint_filter(robot):
    """Start joint_state_filter and a peer with its topics; yield (process, peer, outputs)."""
    domain = fresh_domain_id()
    process = NodeProcess('joint_state_filter', domain, parameters={'publish_period': 0.0})
    peer = Peer(domain)
    peer.states = peer.node.create_publisher(JointState, topics.JOINT_STATES, SENSOR)
    peer.commands = peer.node.create_publisher(JointTrajectory, topics.COMMAND, RELIABLE)
    outputs = Recorder(peer, JointState, topics.FILTERED_JOINT_STATES, SENSOR)
    peer.diagnostics = Recorder(peer, DiagnosticArray, topics.DIAGNOSTICS, RELIABLE)
    try:
        peer.wait_for(lambda: peer.states.get_subscription_count() > 0
                      and peer.commands.get_subscription_count() > 0 and outputs.matched(),
                      TIMEOUT, 'joint_state_filter discovery')
        prime(robot, peer, outputs)
        yield process, peer, outputs
    finally:
        peer.close()
        process.stop()


def distinct(robot) -> np.ndarray:
    """Return a configuration (n,) rad with a different value for every joint."""
    return robot.ready + 0.01 * np.arange(robot.dof)


def prime(robot, peer, outputs) -> None:
    """Send states stamped before t = 100 s until one is answered (best effort may drop one)."""
    for ms in range(-1000, 0, 100):
        peer.states.publish(make_joint_state(robot.joint_names, stamp(ms), distinct(robot),
                                             np.zeros(robot.dof)))
        peer.spin_for(0.2)
        if outputs.messages:
            outputs.messages.clear()
            return
    raise TimeoutError('joint_state_filter never answered')


def reversed_state(robot, ms: int, q, qd) -> JointState:
    """Return a JointState stamped ``ms`` with the joints in reversed order."""
    order = list(reversed(range(robot.dof)))
    return make_joint_state([robot.joint_names[i] for i in order], stamp(ms),
                            np.asarray(q)[order], np.asarray(qd)[order])


def exchange(peer, outputs, msg, expect: bool = True):
    """Publish a JointState; return the new filtered output with its stamp, or None."""
    seen = len(outputs.messages)
    peer.states.publish(msg)

    def answer():
        return next((out for out in outputs.messages[seen:]
                     if out.header.stamp == msg.header.stamp), None)
    if not expect:
        peer.spin_for(QUIET)
        return answer()
    return peer.wait_for(answer, TIMEOUT, f'filtered state stamped {msg.header.stamp}')


def test_every_state_is_filtered_with_its_stamp_and_names_in_model_order(robot, joint_filter):
    process, peer, outputs = joint_filter
    q = distinct(robot)
    first = exchange(peer, outputs, reversed_state(robot, 0, q, np.zeros(robot.dof)))
    assert list(first.name) == robot.joint_names
    np.testing.assert_allclose(first.position, q)
    for ms in range(1, 20):
        out = exchange(peer, outputs, reversed_state(robot, ms, q, np.zeros(robot.dof)))
        assert list(out.name) == robot.joint_names
    stamps = [(m.header.stamp.sec, m.header.stamp.nanosec) for m in outputs.messages]
    assert stamps == [(100, ms * 1_000_000) for ms in range(20)]


def test_command_acceleration_drives_the_prediction(robot, joint_filter):
    _, peer, outputs = joint_filter
    q = distinct(robot)
    acceleration = np.arange(1.0, robot.dof + 1.0)
    order = list(reversed(range(robot.dof)))
    command = JointTrajectory(joint_names=[robot.joint_names[i] for i in order])
    command.header.stamp = stamp(19)
    command.points = [JointTrajectoryPoint(positions=list(q[order]),
                                           velocities=[0.0] * robot.dof,
                                           accelerations=list(acceleration[order]))]
    peer.commands.publish(command)
    peer.spin_for(QUIET)
    out = exchange(peer, outputs, reversed_state(robot, 20, q, np.zeros(robot.dof)))
    a_qd = JointStateFilterSettings.defaults().velocity_coefficient
    np.testing.assert_allclose(out.velocity, (1 - a_qd) * acceleration * 1e-3, rtol=1e-6)


BAD_STATES = {
    'joint names': lambda msg: (msg.name.pop(), msg.position.pop(), msg.velocity.pop()),
    'joint values': lambda msg: msg.position.__setitem__(2, float('nan')),
    'stamp': lambda msg: setattr(msg.header, 'stamp', stamp(5)),
}


def test_bad_states_are_rejected_logged_once_and_counted(robot, joint_filter):
    process, peer, outputs = joint_filter
    q = robot.ready
    unknown = reversed_state(robot, 30, q, np.zeros(robot.dof))
    unknown.name[0] = 'panda_joint9'
    assert exchange(peer, outputs, unknown, expect=False) is None
    seen = len(outputs.messages)
    for spoil in BAD_STATES.values():
        for ms in (31, 32, 33):  # a burst: well within the one-second log throttle
            msg = reversed_state(robot, ms, q, np.zeros(robot.dof))
            spoil(msg)
            peer.states.publish(msg)
            peer.spin_for(0.01)
    peer.spin_for(QUIET)
    assert len(outputs.messages) == seen, 'a bad state was filtered'
    assert process.alive()
    assert exchange(peer, outputs, reversed_state(robot, 40, q, np.zeros(robot.dof)))
    for kind in BAD_STATES:
        assert fault_lines(process, kind) == 1, process.output()
    values = peer.wait_for(lambda: diagnostics_values(peer.diagnostics.messages,
                                                      'joint_state_filter').get(
        'rejected: stamp') == '3' and diagnostics_values(peer.diagnostics.messages,
                                                         'joint_state_filter'),
        TIMEOUT, 'diagnostics with the rejected stamps')
    assert values['rejected: joint names'] == '4'
    assert values['rejected: joint values'] == '3'


def test_bytes_that_are_no_joint_state_are_refused_and_the_filter_goes_on(robot, joint_filter):
    process, peer, outputs = joint_filter
    whole = serialize_message(reversed_state(robot, 45, robot.ready, np.zeros(robot.dof)))
    seen = len(outputs.messages)
    for data in (whole[:40], b'\x00\x07' + whole[2:], whole[:4]):  # cut short, foreign CDR
        peer.states.publish(data)  # rclpy sends any bytes raw: nothing checks them
        peer.spin_for(0.01)
    peer.spin_for(QUIET)
    assert len(outputs.messages) == seen and process.alive()
    assert fault_lines(process, 'joint state bytes') == 1, process.output()
    assert exchange(peer, outputs, reversed_state(robot, 46, robot.ready, np.zeros(robot.dof)))


def test_far_measurement_resets_once_and_bad_command_is_refused(robot, joint_filter):
    process, peer, outputs = joint_filter
    far = robot.ready + 0.5
    out = exchange(peer, outputs, reversed_state(robot, 50, far, np.ones(robot.dof)))
    np.testing.assert_allclose(out.position, far)
    np.testing.assert_allclose(out.velocity, np.ones(robot.dof))
    exchange(peer, outputs, reversed_state(robot, 51, far, np.ones(robot.dof)))
    assert log_lines(process, 'filter reset to the measurement') == 1
    command = JointTrajectory(joint_names=robot.joint_names)
    command.points = [JointTrajectoryPoint(accelerations=[float('nan')] * robot.dof)]
    peer.commands.publish(command)
    peer.wait_for(lambda: fault_lines(process, 'command') == 1, TIMEOUT, 'command log line')
    assert exchange(peer, outputs, reversed_state(robot, 52, far, np.ones(robot.dof)))


def test_coefficients_are_live_tunable(robot, joint_filter):
    _, peer, outputs = joint_filter
    client = AsyncParameterClient(peer.node, 'joint_state_filter')
    assert client.wait_for_services(TIMEOUT)
    future = client.set_parameters([Parameter('velocity_coefficient', Parameter.Type.DOUBLE,
                                              1.0)])
    peer.wait_for(future.done, TIMEOUT, 'parameter answer')
    assert future.result().results[0].successful
    refused = client.set_parameters([Parameter('velocity_coefficient', Parameter.Type.DOUBLE,
                                               1.5)])
    peer.wait_for(refused.done, TIMEOUT, 'parameter answer')
    assert not refused.result().results[0].successful
    velocity = np.linspace(-1.0, 1.0, robot.dof)
    out = exchange(peer, outputs, reversed_state(robot, 60, robot.ready + 0.5, velocity))
    np.testing.assert_allclose(out.velocity, velocity)


def set_filter_parameters(peer, values: dict) -> None:
    """Set joint_state_filter parameters (float values), as ``ros2 param set`` would."""
    client = AsyncParameterClient(peer.node, 'joint_state_filter')
    assert client.wait_for_services(TIMEOUT)
    future = client.set_parameters([Parameter(name, Parameter.Type.DOUBLE, value)
                                    for name, value in values.items()])
    peer.wait_for(future.done, TIMEOUT, 'parameter answer')
    assert all(result.successful for result in future.result().results)


def test_publish_period_passes_one_state_per_control_period(robot, joint_filter):
    _, peer, outputs = joint_filter
    period = JointStateFilterSettings.defaults().publish_period
    set_filter_parameters(peer, {'publish_period': period})
    seen = len(outputs.messages)
    q = robot.ready
    for ms in range(70, 100):  # 1 kHz input over three control periods
        peer.states.publish(reversed_state(robot, ms, q, np.zeros(robot.dof)))
        peer.spin_for(0.01)
    peer.spin_for(QUIET)
    periods = [round(m.header.stamp.nanosec * 1e-9 // period) for m in outputs.messages[seen:]]
    assert 1 <= len(periods) <= 3 and len(set(periods)) == len(periods), 'one per period'


def test_pausing_between_ticks_still_folds_in_every_state(robot, joint_filter):
    """1 kHz states in real time: the outputs are the core filter's on all of them."""
    _, peer, outputs = joint_filter
    settings = JointStateFilterSettings.defaults()
    assert settings.pause_between_ticks and settings.lockstep_wait == 0
    set_filter_parameters(peer, {name: getattr(settings, name) for name in (
        'publish_period', 'position_coefficient', 'velocity_coefficient')})
    rng = np.random.default_rng(5)
    count = 300
    stamps = [stamp(ms) for ms in range(200_000, 200_000 + count)]  # after every earlier state
    # The first state is far from the estimate, so both filters start from it (a reset).
    sent = {(t.sec, t.nanosec): (robot.ready + 0.5 + 1e-3 * rng.normal(size=robot.dof),
                                 1e-2 * rng.normal(size=robot.dof)) for t in stamps}
    peer.spin_for(1.2)  # a diagnostics status after the earlier tests' states

    def received() -> int:
        values = diagnostics_values(peer.diagnostics.messages, 'joint_state_filter')
        return int(values.get('received', 0))
    before, seen = received(), len(outputs.messages)
    for t in stamps:
        peer.states.publish(make_joint_state(robot.joint_names, t, *sent[t.sec, t.nanosec]))
        peer.spin_for(0.001)
    peer.spin_for(2.0)  # the outputs, and a status after the last state
    assert received() - before == count, 'every state reached the filter'
    core = PredictiveEmaFilter(settings, robot.dof)
    expected = {key: core.update(key[0] + key[1] * 1e-9, q, qd) for key, (q, qd) in sent.items()}
    published = [m for m in outputs.messages[seen:]
                 if (m.header.stamp.sec, m.header.stamp.nanosec) in expected]
    assert len(published) == count // 10  # one per 10 ms period
    for msg in published:
        state = expected[msg.header.stamp.sec, msg.header.stamp.nanosec]
        np.testing.assert_array_equal(msg.position, state.position)
        np.testing.assert_array_equal(msg.velocity, state.velocity)


# pointcloud_filter -------------------------------------------------------------------------


@pytest.fixture(scope='module')
def cloud_filter():
    """Start the point-cloud filter node (static, one frame) and a peer; yield both."""
    domain = fresh_domain_id()
    process = NodeProcess('pointcloud_filter', domain,
                          parameters={'static_frames': 1})
    peer = Peer(domain)
    peer.states = peer.node.create_publisher(JointState, topics.FILTERED_JOINT_STATES,
                                             SENSOR)
    peer.clouds = peer.node.create_publisher(PointCloud2, topics.CAMERA_POINTS, SENSOR)
    peer.scenes = Recorder(peer, PointCloud2, topics.SCENE_POINTS, LATCHED)
    peer.robots = Recorder(peer, PointCloud2, topics.ROBOT_POINTS, RELIABLE)
    try:
        peer.wait_for(lambda: peer.states.get_subscription_count() > 0
                      and peer.clouds.get_subscription_count() > 0 and peer.scenes.matched()
                      and peer.robots.matched(), TIMEOUT, 'pointcloud_filter discovery')
        peer.spin_for(QUIET)  # let the node match our best-effort writers too
        yield process, peer
    finally:
        peer.close()
        process.stop()


def late_scene(domain_peer: Peer) -> PointCloud2:
    """Subscribe anew (transient-local) and return the latched scene it is handed."""
    late = Recorder(domain_peer, PointCloud2, topics.SCENE_POINTS, LATCHED)
    return domain_peer.wait_for(lambda: late.messages and late.messages[-1], TIMEOUT,
                                'latched scene for a late subscriber')


def spheres_at(robot, q):
    """Return sphere centres (S, 3) and radii (S,) of the robot at q (n,)."""
    kinematics = robot.kinematics(dtype=torch.float64)
    centers = kinematics(torch.tensor(q[None]), jacobian=False).sphere_centers[0].numpy()
    return centers, robot.spheres.radius


def test_static_scene_is_masked_latched_and_the_camera_let_go(robot, cloud_filter):
    process, peer = cloud_filter
    frame = load_camera_settings().frame_id
    points = synthetic_frame(robot, robot.ready, 0.01)
    bad = xyz_to_cloud(points, frame, stamp(900))
    bad.fields = [PointField(name=name, offset=4 * i, datatype=PointField.FLOAT64, count=1)
                  for i, name in enumerate('xyz')]
    peer.clouds.publish(bad)
    peer.clouds.publish(xyz_to_cloud(points, 'elsewhere', stamp(901)))
    peer.wait_for(lambda: fault_lines(process, 'cloud fields') == 1
                  and fault_lines(process, 'cloud frame') == 1, TIMEOUT, 'cloud fault logs')
    assert process.alive()
    cloud = xyz_to_cloud(points, frame, stamp(1000))
    peer.clouds.publish(cloud)
    peer.spin_for(QUIET)
    assert not peer.scenes.messages, 'masked before any joint state'
    for ms in range(1001, 1040, 2):  # resent (same stamp: used once) in case best effort drops
        peer.states.publish(make_joint_state(robot.joint_names, stamp(ms), robot.ready,
                                             np.zeros(robot.dof)))
        peer.clouds.publish(cloud)
        peer.spin_for(0.2)
        if peer.scenes.messages:
            break
    scene_msg = peer.wait_for(lambda: peer.scenes.messages and peer.scenes.messages[-1],
                              TIMEOUT, 'scene cloud')
    assert scene_msg.header.frame_id == robot.base_link
    assert scene_msg.header.stamp == stamp(1000)
    scene = cloud_to_xyz(scene_msg)
    centers, radius = spheres_at(robot, robot.ready)
    distance = np.linalg.norm(scene[:, None] - centers[None], axis=-1)
    assert np.all(distance >= radius), 'scene points inside the robot spheres'
    box = np.linalg.norm(scene - np.array(BOX_TOP, np.float32), axis=1) < 0.06
    table = np.abs(scene[:, 2]) < 0.01
    assert np.count_nonzero(box) > 10 and np.count_nonzero(table) > 1000
    robot_msg = peer.wait_for(lambda: peer.robots.messages and peer.robots.messages[-1],
                              TIMEOUT, 'robot points')
    assert robot_msg.header.frame_id == robot.base_link
    robot_points = cloud_to_xyz(robot_msg)
    assert len(robot_points) > 1000
    distance = np.linalg.norm(robot_points[:, None] - centers[None], axis=-1) - radius
    assert np.percentile(distance.min(axis=1), 99) < 0.07  # on the body, near its spheres

    peer.wait_for(lambda: peer.clouds.get_subscription_count() == 0, TIMEOUT,
                  'the camera subscriptions to end once the static scene is kept')
    assert late_scene(peer).header.stamp == stamp(1000)
    assert len(peer.scenes.messages) == 1


def test_streaming_mode_set_live_gives_a_scene_per_frame(robot, cloud_filter):
    process, peer = cloud_filter
    client = AsyncParameterClient(peer.node, 'pointcloud_filter')
    assert client.wait_for_services(TIMEOUT)
    refused = client.set_parameters([Parameter('workspace_min', Parameter.Type.DOUBLE_ARRAY,
                                               [0.0, 0.0, 5.0])])
    peer.wait_for(refused.done, TIMEOUT, 'parameter answer')
    assert not refused.result().results[0].successful
    future = client.set_parameters([Parameter('mode', Parameter.Type.STRING, 'streaming')])
    peer.wait_for(future.done, TIMEOUT, 'parameter answer')
    assert future.result().results[0].successful
    peer.wait_for(lambda: peer.clouds.get_subscription_count() > 0, TIMEOUT,
                  'the camera subscribed again')
    frame = load_camera_settings().frame_id
    moved = robot.ready + np.array([0.6, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0])
    for ms in (2000, 2100):
        peer.states.publish(make_joint_state(robot.joint_names, stamp(ms), moved,
                                             np.zeros(robot.dof)))
        peer.spin_for(0.1)
        peer.clouds.publish(xyz_to_cloud(synthetic_frame(robot, moved, 0.01), frame, stamp(ms)))
        msg = peer.wait_for(lambda: peer.scenes.messages[-1].header.stamp == stamp(ms)
                            and peer.scenes.messages[-1], TIMEOUT, f'scene at {ms} ms')
        centers, radius = spheres_at(robot, moved)
        distance = np.linalg.norm(cloud_to_xyz(msg)[:, None] - centers[None], axis=-1)
        assert np.all(distance >= radius)
    assert process.alive()
