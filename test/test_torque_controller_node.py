"""torque_controller node in a subprocess, in lockstep, driven over DDS by a test planner."""

import math
import time

from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
import pytest
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from ros_harness import fresh_domain_id, TestPeer as Peer
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import Header
from std_srvs.srv import Trigger
from storm_ros import topics
from storm_ros.camera_settings import load_camera_settings
from storm_ros.nodes.diagnostics import LogThrottle
from storm_ros.nodes.messages import cloud_to_xyz, seconds_to_stamp, stamp_to_seconds
from storm_ros.nodes.qos import LATCHED, RELIABLE, SENSOR
from storm_ros.settings import parameter_file_values
from storm_ros.tooling.cell_launcher import NodeProcess
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

NODE = 'torque_controller'
PERIOD = parameter_file_values('config/torque_controller.yaml',
                               'torque_controller')['control_period']
TICK_NS = round(PERIOD * 1e9)


def command_message(names, stamp, position, velocity, acceleration) -> JointTrajectory:
    """Return a one-point JointTrajectory with the joints in reversed order."""
    order = list(reversed(range(len(names))))
    msg = JointTrajectory(joint_names=[names[i] for i in order])
    msg.header.stamp = seconds_to_stamp(stamp)
    msg.points = [JointTrajectoryPoint(
        positions=[float(position[i]) for i in order],
        velocities=[float(velocity[i]) for i in order],
        accelerations=[float(acceleration[i]) for i in order])]
    return msg


class LockstepPlanner(Peer):
    """
    A stand-in planner: answers every tick's joint state with a command stamped at the tick.

    ``reference(t)`` -> (q, qd, qdd) (n,) gives the command at sim time t; with
    reference None it stays silent; ``corrupt(msg)`` may spoil each command.
    """

    def __init__(self, domain_id, names):
        super().__init__(domain_id, 'lockstep_planner')
        self.names = names
        self.reference = None
        self.corrupt = None
        self.states: list[JointState] = []
        self.clock = None
        self.diagnostics = None
        self.cloud = None
        self.resets: list[float] = []  # stamps (s) heard on /storm/resets
        node = self.node
        self.publisher = node.create_publisher(JointTrajectory, topics.COMMAND, RELIABLE)
        node.create_subscription(JointState, topics.JOINT_STATES, self._on_state, SENSOR)
        node.create_subscription(Clock, topics.CLOCK, self._on_clock, RELIABLE)
        node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diagnostics,
                                 RELIABLE)
        node.create_subscription(PointCloud2, topics.CAMERA_POINTS, self._on_cloud, SENSOR)
        node.create_subscription(Header, topics.RESETS,
                                 lambda msg: self.resets.append(stamp_to_seconds(msg.stamp)),
                                 LATCHED)
        self.parameters = AsyncParameterClient(node, 'torque_controller')
        self.reset_client = node.create_client(Trigger, topics.RESET_SERVICE)

    def _on_state(self, msg: JointState) -> None:
        self.states.append(msg)
        stamp = msg.header.stamp
        if self.reference is None or (stamp.sec * 10**9 + stamp.nanosec) % TICK_NS:
            return
        t = stamp_to_seconds(stamp)
        command = command_message(self.names, t, *self.reference(t))
        if self.corrupt is not None:
            self.corrupt(command)
        self.publisher.publish(command)

    def _on_clock(self, msg: Clock) -> None:
        self.clock = stamp_to_seconds(msg.clock)

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        # The node also publishes its inputs' status (e.g. /storm/command lost): not this one.
        for status in msg.status:
            if status.name.endswith(': simulator'):
                self.diagnostics = {kv.key: kv.value for kv in status.values}

    def _on_cloud(self, msg: PointCloud2) -> None:
        self.cloud = msg

    @property
    def time(self) -> float:
        """Return the stamp (s) of the newest joint state."""
        return stamp_to_seconds(self.states[-1].header.stamp)

    def set_parameter(self, name, value, expect_success=True):
        """Set one parameter of the node; assert the outcome, return the refusal reason."""
        future = self.parameters.set_parameters([Parameter(name, value=value)])
        self.wait_for(future.done, 10.0, f'set {name}')
        result = future.result().results[0]
        assert result.successful == expect_success, result.reason
        return result.reason

    def ramp_first_joint(self, seconds: float) -> None:
        """Hold briefly, then move joint 1 at 0.5 rad/s (away from its limit) for ``seconds``."""
        self.hold_here()
        self.run_until(self.time + 0.02)
        start, q0 = self.time, np.array(self.states[-1].position)
        speed = np.zeros(len(q0))
        speed[0] = 0.5 if q0[0] < 1.0 else -0.5
        self.reference = lambda t: (q0 + speed * (t - start), speed, np.zeros(len(q0)))
        self.run_until(start + seconds)

    def wait_for_standstill(self, quiet: float = 0.5, timeout: float = 30.0) -> float:
        """
        Spin until /clock has not moved for ``quiet`` s of wall time; return it (s).

        /clock is reliable, so its newest value always arrives; the best-effort
        joint states may lag behind it or lose their last stamps.
        """
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            seen = self.clock
            self.spin_for(quiet)
            if seen is not None and self.clock == seen:
                return seen
        raise TimeoutError(f'the clock did not stand still within {timeout} s')

    def hold_here(self) -> None:
        """Command holding the newest measured position from now on."""
        q = np.array(self.states[-1].position)
        zero = np.zeros(len(q))
        self.reference = lambda t: (q, zero, zero)

    def run_until(self, sim_time: float, timeout: float = 30.0) -> None:
        """Spin until the newest joint state is stamped at or after sim_time (s)."""
        self.wait_for(lambda: self.states and self.time >= sim_time - 1e-9, timeout,
                      f'sim time {sim_time}')

    def stamps(self, since: float = -math.inf) -> np.ndarray:
        """Return the stamps of the states stamped at or after since: (m,) s."""
        times = np.array([stamp_to_seconds(msg.header.stamp) for msg in self.states])
        return times[times >= since]

    def arrays(self, since: float, field: str = 'position') -> np.ndarray:
        """Return one field (m, n) of the states stamped at or after since (s), in names order."""
        rows = []
        for msg in self.states:
            if stamp_to_seconds(msg.header.stamp) >= since:
                index = [list(msg.name).index(name) for name in self.names]
                rows.append(np.array(getattr(msg, field))[index])
        return np.array(rows)


@pytest.fixture(scope='module')
def cell(robot):
    """Start the node in lockstep (and the test planner); stop both afterwards."""
    domain = fresh_domain_id()
    node = NodeProcess(NODE, domain, parameters={
        'use_sim_time': True, 'mode': 'lockstep', 'lockstep_timeout': 0.2,
        'lockstep_startup_timeout': 0.2, 'diagnostics_period': 0.1})
    planner = LockstepPlanner(domain, robot.joint_names)
    try:
        planner.wait_for(lambda: planner.states, 30.0, 'first joint state')
        yield node, planner
    finally:
        planner.close()
        node.stop()


def test_joint_states_clock_and_camera(cell, robot):
    node, planner = cell
    planner.wait_for(lambda: planner.cloud is not None and planner.clock is not None, 20.0,
                     'a cloud and the clock')
    msg = planner.states[-1]
    assert list(msg.name) == robot.joint_names
    assert np.abs(np.array(msg.position) - robot.ready).max() < 1e-3
    effort = np.array(msg.effort)
    assert np.all(np.abs(effort) <= robot.limits.effort) and abs(effort[1]) > 1.0
    assert len(msg.velocity) == robot.dof and np.abs(msg.velocity).max() < 0.2
    assert round(planner.clock * 1e3) == pytest.approx(planner.clock * 1e3, abs=1e-6)
    camera = load_camera_settings()
    cloud = planner.cloud
    assert cloud.header.frame_id == camera.frame_id
    assert (cloud.height, cloud.width) == tuple(camera.ray_directions().shape[:2])
    assert not cloud.is_dense
    points = cloud_to_xyz(cloud)
    assert 1000 < len(points) < cloud.height * cloud.width
    assert np.all(points[:, 2] >= camera.min_range - 0.02)
    assert node.alive()


def test_clock_advances_only_when_commanded(cell, robot):
    node, planner = cell
    planner.set_parameter('lockstep_timeout', 60.0)
    planner.hold_here()  # an accepted command ends any planner-absent phase
    planner.run_until(planner.time + 0.05)
    planner.reference = None
    waiting = planner.wait_for_standstill()
    planner.spin_for(1.0)
    assert planner.clock == waiting, 'no command: time stands still'
    assert round(waiting / PERIOD) == pytest.approx(waiting / PERIOD, abs=1e-6), 'at a tick'
    q = np.array(planner.states[-1].position)
    zero = np.zeros(robot.dof)
    planner.publisher.publish(command_message(robot.joint_names, waiting, q, zero, zero))
    planner.wait_for(lambda: planner.clock > waiting, 10.0, 'the clock to move')
    planner.spin_for(1.0)
    assert planner.clock == pytest.approx(waiting + PERIOD, abs=1e-9), 'one control period'
    assert any(waiting < s < waiting + PERIOD for s in planner.stamps()), 'a state every 1 ms step'
    planner.hold_here()
    planner.set_parameter('lockstep_timeout', 0.2)
    planner.run_until(waiting + 0.05)


def test_a_streamed_frame_holds_the_clock_until_it_is_settled(cell):
    # Nobody answered on /storm/frame_settled since start-up, so frames stopped holding
    # the physics after the first wait ran out; a settled stamp brings the hold back.
    node, planner = cell
    settled = planner.node.create_publisher(Header, topics.FRAME_SETTLED, RELIABLE)
    planner.set_parameter('lockstep_frame_timeout', 30.0)
    try:
        planner.hold_here()
        planner.wait_for(lambda: settled.get_subscription_count(), 10.0, 'the node to subscribe')
        settled.publish(Header(stamp=seconds_to_stamp(planner.time)))
        held = planner.wait_for_standstill()
        planner.spin_for(1.0)  # the held frame is re-sent meanwhile
        frame = stamp_to_seconds(planner.cloud.header.stamp)
        assert planner.clock == held and frame - PERIOD < held <= frame, (
            f'commanded at every tick, the clock stands at {held} s after the frame of {frame} s')
        settled.publish(Header(stamp=planner.cloud.header.stamp))
        planner.run_until(frame + 0.05)
        assert int(planner.diagnostics['lockstep_frames_held']) >= 1
    finally:
        planner.set_parameter('lockstep_frame_timeout', 0.0)


def test_a_silent_planner_stops_blocking_the_clock_until_it_commands_again(cell):
    node, planner = cell
    planner.set_parameter('lockstep_timeout', 0.2)
    planner.reference = None
    planner.spin_for(0.5)
    # A command sent before the silence may still arrive (a reliable repair comes up to a
    # heartbeat period late on a loaded machine) and make the node wait one timeout more.
    deadline = time.monotonic() + 10.0
    while True:
        start, wall = planner.clock, time.monotonic()
        planner.spin_for(1.0)
        pace = (planner.clock - start) / (time.monotonic() - wall)
        if pace > 0.3 or time.monotonic() > deadline:
            break
    assert 0.3 < pace < 1.5, 'wall-clock pace without a planner'
    assert 'running at wall-clock pace' in node.output()
    planner.set_parameter('lockstep_timeout', 60.0)
    planner.hold_here()
    planner.run_until(planner.time + 0.05)
    planner.reference = None
    stopped = planner.wait_for_standstill()
    planner.spin_for(0.5)
    assert planner.clock == stopped, 'commanding again brings lockstep back'
    planner.hold_here()
    planner.set_parameter('lockstep_timeout', 0.2)
    planner.run_until(stopped + 0.05)


def test_bad_parameters_are_refused(cell):
    node, planner = cell
    reason = planner.set_parameter('sim.initial_configuration', 'nowhere', expect_success=False)
    assert 'nowhere' in reason
    assert 'camera_mode' in planner.set_parameter('camera_mode', 'latched', expect_success=False)
    planner.set_parameter('sim.initial_configuration', 'ready')
    assert "parameter change refused: configuration 'nowhere'" in node.output()


def test_follows_a_commanded_trajectory(cell, robot):
    node, planner = cell
    # A test-process stall longer than the fixture's 0.2 s would start watchdog braking.
    planner.set_parameter('lockstep_timeout', 60.0)
    try:
        planner.hold_here()
        planner.run_until(planner.time + 0.02)
        start, q0 = planner.time, np.array(planner.states[-1].position)
        amplitude = np.zeros(robot.dof)
        amplitude[[0, 3]] = 0.2, -0.15
        omega = math.pi

        def reference(t):
            s = t - start
            return (q0 + amplitude * (1 - math.cos(omega * s)),
                    amplitude * omega * math.sin(omega * s),
                    amplitude * omega ** 2 * math.cos(omega * s))

        planner.reference = reference
        planner.run_until(start + 1.0)
        since = start + 0.1
        measured = planner.arrays(since)
        desired = np.array([reference(t)[0] for t in planner.stamps(since)])
        assert len(measured) > 100
        assert np.abs(measured - desired).max() < 2e-3
        assert np.abs(measured[-1] - q0)[0] > 0.3, 'the arm moved'
        planner.wait_for(lambda: planner.diagnostics and float(planner.diagnostics['sim_time'])
                         > start + 0.5, 10.0, 'diagnostics')
        assert planner.diagnostics['watchdog_state'] == 'tracking'
        assert planner.diagnostics['obstacle_contacts'] == '0'
        assert int(planner.diagnostics['commands_accepted']) > 50
    finally:
        planner.hold_here()
        planner.set_parameter('lockstep_timeout', 0.2)


def brake_lines(node) -> list[str]:
    """Return the node's log lines that report braking for an invalid command."""
    return [line for line in node.output().splitlines()
            if 'watchdog braking: invalid command' in line]


@pytest.mark.parametrize('fault', ['nan', 'names'])
def test_bad_command_brakes_with_one_log_line(cell, robot, fault):
    node, planner = cell
    # The brake line of the previous case has the same kind: wait out its throttle period.
    time.sleep(LogThrottle().period)
    before = len(brake_lines(node))
    planner.ramp_first_joint(0.2)

    def spoil(msg):
        if fault == 'nan':
            msg.points[0].positions[3] = math.nan
        else:
            msg.joint_names[0] = 'panda_joint9'

    planner.corrupt = spoil
    try:
        stop = planner.time
        planner.run_until(stop + 0.6)
        # Mean velocity from the positions: on a loaded machine the braking phase may publish
        # only a few states, and one velocity sample has 0.02 rad/s of noise.
        times, positions = planner.stamps(stop + 0.3), planner.arrays(stop + 0.3)
        assert times[-1] - times[0] > 0.1, times
        speed = np.abs(positions[-1] - positions[0]) / (times[-1] - times[0])
        assert speed.max() < 0.02, f'braked to rest: {speed.max():.3f} rad/s'
        planner.wait_for(lambda: float(planner.diagnostics['sim_time']) > stop + 0.5, 10.0,
                         'diagnostics')
        assert planner.diagnostics['watchdog_state'] == 'holding'
        assert 'invalid command' in planner.diagnostics['watchdog_cause']
        lines = brake_lines(node)
        assert len(lines) == before + 1, lines
        assert ('NaN' if fault == 'nan' else 'panda_joint9') in lines[-1]
    finally:  # the later tests need valid commands again
        planner.corrupt = None
        planner.hold_here()
        planner.run_until(planner.time + 0.05)
    assert planner.diagnostics is not None and node.alive()


def test_reset_service_puts_the_arm_back(cell, robot):
    node, planner = cell
    # Long timeout first: a test-process stall over 0.2 s during the ramp would start a
    # planner-absent phase, in which the clock never stands still without commands.
    planner.set_parameter('lockstep_timeout', 60.0)
    planner.ramp_first_joint(0.3)
    assert np.abs(np.array(planner.states[-1].position) - robot.ready).max() > 0.1
    planner.reference = None
    # The tick the cell waits at: from /clock, since the newest received joint state may
    # be older (best effort), and a late pre-reset state would then pass for the reset's.
    before = planner.wait_for_standstill()
    future = planner.reset_client.call_async(Trigger.Request())
    planner.wait_for(future.done, 15.0, 'reset')
    assert future.result().success, future.result().message
    planner.wait_for(lambda: planner.time > before, 5.0, 'the state after the reset')
    reset_time = planner.time
    assert reset_time == pytest.approx(before + PERIOD, abs=1e-9), 'on to the next tick'
    planner.wait_for(lambda: planner.resets, 5.0, f'a stamp on {topics.RESETS}')
    assert planner.resets == [pytest.approx(reset_time, abs=1e-9)], 'the reset time as data'
    planner.set_parameter('lockstep_timeout', 0.2)
    planner.hold_here()
    planner.run_until(reset_time + 0.1)
    after = planner.arrays(reset_time + 0.01)
    assert np.abs(after - robot.ready).max() < 1e-3


def test_latched_cloud_for_a_late_subscriber(robot):
    domain = fresh_domain_id()
    node = NodeProcess(NODE, domain, parameters={
        'mode': 'realtime', 'camera_mode': 'latched'})
    peer = Peer(domain, 'late_subscriber')
    try:
        clock = []
        peer.node.create_subscription(Clock, topics.CLOCK, clock.append, RELIABLE)
        peer.wait_for(lambda: clock and stamp_to_seconds(clock[-1].clock) > 0.5, 30.0,
                      'the node to run')
        clouds = []
        peer.node.create_subscription(PointCloud2, topics.CAMERA_POINTS, clouds.append,
                                      LATCHED)
        peer.wait_for(lambda: clouds, 10.0, 'the latched cloud')
        peer.spin_for(0.5)
        assert len(clouds) == 1 and stamp_to_seconds(clouds[0].header.stamp) == 0.0
        assert len(cloud_to_xyz(clouds[0])) > 1000
    finally:
        peer.close()
        node.stop()


def test_lockstep_waits_for_the_first_command_and_resends_the_state(robot):
    domain = fresh_domain_id()
    node = NodeProcess(NODE, domain, parameters={
        'mode': 'lockstep', 'lockstep_timeout': 0.2, 'lockstep_startup_timeout': 60.0,
        'camera_mode': 'disabled'})
    peer = Peer(domain, 'late_planner')
    try:
        states = []
        peer.node.create_subscription(JointState, topics.JOINT_STATES, states.append, SENSOR)
        peer.wait_for(lambda: len(states) >= 2, 30.0, 're-sent states of the first tick')
        peer.spin_for(1.0)  # five lockstep_timeouts: only the start-up wait applies
        assert {stamp_to_seconds(s.header.stamp) for s in states} == {0.0}
        assert node.alive()
    finally:
        peer.close()
        node.stop()
