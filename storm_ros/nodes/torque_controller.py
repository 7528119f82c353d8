"""
``torque_controller``: the MuJoCo cell behind the 1 kHz Eq 8 torque controller.

Subscribes /storm/command (trajectory_msgs/JointTrajectory, joints matched by
name, point i due at the header stamp + its time_from_start; the torque law
follows it by time, storm_ros.control.torque_law). Publishes every physics
step /joint_states (measured q, qd with noise, effort = applied torque), at
every control tick /clock, the depth camera on /camera/depth/points (organised
PointCloud2 in the camera optical frame, NaN where no return; not rendered
while nobody subscribes), and /diagnostics (the simulator's status, and the
node's own, which names /storm/command once it falls silent). Service
~/reset (std_srvs/Trigger) puts the arm back at ``sim.initial_configuration``
and restarts the script of the scene's moving obstacles and the periods of the
camera and ball streams; before it replies, it publishes the reset's sim time
as the stamp of a latched std_msgs/Header on /storm/resets (base frame).
With a ball in the scene (balancing task) it also publishes, at ``ball_rate``
of sim time, /ball/position (geometry_msgs/PointStamped in the base frame, with
``sim.ball_position_noise``: the paper's blob tracker) and /ball/ground_truth
(the true centre in the tray frame ``tray``, for evaluations), and ~/reset puts
the ball at a new random offset on the tray.

The node owns time: every stamp it writes is simulation time. Its own ROS
clock is never read, so ``use_sim_time`` stays false (set true, the node
would subscribe to its own 1 kHz /clock: measured 21 % -> 45 % of a core).
``mode: realtime`` paces the physics at 1 kHz against the wall clock;
``mode: lockstep`` publishes the state of each control tick t_k and waits for
a valid command stamped at or after t_k (at most ``lockstep_timeout`` of wall
time; ``lockstep_startup_timeout`` for the very first command, while the
planner starts) before simulating on to t_k+1. After each streamed camera frame
it also waits (at most ``lockstep_frame_timeout``, re-sending the frame) until
/storm/frame_settled (std_msgs/Header) reports the frame's stamp: the planner
holds its scene grid, or the filter needs none from it
(storm_ros.sim.frame_gate). After a timeout the planner
counts as absent: the cell runs at wall-clock pace (the watchdog brakes and holds) until
the next well-formed command, then waits at every tick again
(storm_ros.sim.command_gate). A dead planner thus never freezes the cell, and a
restarted one picks lockstep up by itself.

Physics runs in its own thread; ROS callbacks (commands, reset, parameter
changes, the steady diagnostics timer) hand closures to it through a queue,
run between physics steps, so only that thread touches the simulation. The
timer also wakes the executor regularly, which lets rclpy's signal handling
run even when no message arrives.
"""

from collections import deque
from dataclasses import dataclass
import math
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, PointStamped
import numpy as np
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.clock import Clock as RclpyClock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import Header
from std_srvs.srv import Trigger
from storm_ros import status_keys, topics
from storm_ros.camera_settings import CameraSettings, load_camera_settings
from storm_ros.control.torque_law import (
    ACCEPTED, BRAKING, ControllerSettings, HOLDING, STALE, TRACKING)
from storm_ros.nodes.cdr import JointStateEncoder
from storm_ros.nodes.diagnostics import (
    FaultReporter, INPUT_TIMEOUT, LogThrottle, median_and_p95)
from storm_ros.nodes.launch import run_node
from storm_ros.nodes.messages import (
    seconds_to_stamp, stamp_to_seconds, trajectory_to_command, xyz_to_cloud)
from storm_ros.nodes.parameters import SettingsParameters
from storm_ros.nodes.qos import LATCHED, RELIABLE, SENSOR
from storm_ros.robot.model import RobotModel
from storm_ros.settings import setting
from storm_ros.sim.command_gate import CommandGate
from storm_ros.sim.depth_camera import DepthFrame, DepthNoiseSettings
from storm_ros.sim.frame_gate import FrameGate
from storm_ros.sim.mujoco_model import TRAY_BODY
from storm_ros.sim.pacing import ActionQueue, Periodic, RateMeter, RealtimePacer
from storm_ros.sim.simulated_cell import (
    file_settings, NODE_NAME, physics_steps, SimulatedCell, STEP_COUNTERS)
from storm_ros.sim.simulator import parse_configuration, SimulatorSettings
from storm_ros.world.scene import Scene
from trajectory_msgs.msg import JointTrajectory

QUEUE_POLL = 0.1
"""Longest wall time (s) the physics thread blocks without checking for shutdown."""

RESEND_PERIOD = INPUT_TIMEOUT / 2
"""Lockstep: wall time (s) between re-sends of the state of a tick still waiting for its
command (the first may have gone out before every subscriber matched). Shorter than
INPUT_TIMEOUT, so a slow planner never makes /joint_states count as lost."""


@dataclass(frozen=True)
class TorqueControllerSettings:
    """Time mode, camera stream and diagnostics of the node."""

    mode: str = setting('realtime: 1 kHz against the wall clock; lockstep: wait at every '
                        'control tick for its command', choices=('realtime', 'lockstep'),
                        read_only=True)
    control_period: float = setting('control tick period of the lockstep protocol (s)',
                                    0.001, 1.0, read_only=True)
    realtime_burst: int = setting('realtime: 1 ms physics steps run back to back per wake-up '
                                  'of the physics thread, a divisor of the steps of a control '
                                  'period (each tick ends a burst); 1: a wake-up per step',
                                  1, 100, read_only=True)
    lockstep_timeout: float = setting('lockstep: longest wall-clock wait for the command of a '
                                      'tick (s)', 0.001, 3600.0)
    lockstep_startup_timeout: float = setting('lockstep: longest wall-clock wait for the very '
                                              'first command, while the planner starts (s)',
                                              0.001, 3600.0)
    lockstep_frame_timeout: float = setting('lockstep: longest wall-clock wait after a '
                                            'streamed camera frame for its scene to be settled '
                                            '(s; 0: no wait)', 0.0, 3600.0)
    lockstep_latency: float = setting('lockstep: a command reaches the controller this long '
                                      'after it came in, an emulated planner latency (s, '
                                      'whole 1 ms physics steps)', 0.0, 1.0)
    camera_mode: str = setting('stream: clouds at camera_rate; latched: one transient-local '
                               'cloud after start-up and each reset; disabled',
                               choices=('stream', 'latched', 'disabled'), read_only=True)
    camera_rate: float = setting('stream: clouds per second of simulation time (Hz)',
                                 0.1, 100.0)
    diagnostics_period: float = setting('period of /diagnostics (s of steady wall time)',
                                        0.01, 10.0, read_only=True)
    ball_rate: float = setting('ball positions per second of simulation time (Hz; scenes '
                               'with a ball)', 0.1, 1000.0)


class TorqueControllerNode(Node):
    """Thin rclpy wrapper around one SimulatedCell, stepped by a physics thread."""

    def __init__(self):
        super().__init__(NODE_NAME, parameter_overrides=[Parameter('use_sim_time', value=False)])
        self.add_on_set_parameters_callback(self._refuse_sim_time)
        self.robot = RobotModel.load()
        self._actions = ActionQueue()
        self._stop = threading.Event()
        self._transition_logs = LogThrottle()
        self._brakes = 0
        self._declare_parameters()
        self.settings = self._node_params.current
        simulator_settings = self._sim_params.current
        self.cell = SimulatedCell(
            self.robot, Scene.load(simulator_settings.scene_file), simulator_settings,
            self._controller_params.current, self._camera_params.current,
            self._depth_params.current, self.settings.control_period, self._on_transition)
        self._encode_state = JointStateEncoder(self.robot.joint_names)
        self._joint_state = b''  # the CDR bytes of the last /joint_states
        self._clock_msg = Clock()
        self._state_pub = self.create_publisher(JointState, topics.JOINT_STATES, SENSOR)
        self._clock_pub = self.create_publisher(Clock, topics.CLOCK, RELIABLE)
        self._diagnostics_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                                      RELIABLE)
        camera_mode = self.settings.camera_mode
        self._cloud_pub = None if camera_mode == 'disabled' else self.create_publisher(
            PointCloud2, topics.CAMERA_POINTS, LATCHED if camera_mode == 'latched' else SENSOR)
        self._has_ball = self.cell.simulator.scene.ball is not None
        if self._has_ball:
            self._ball_pub = self.create_publisher(PointStamped, topics.BALL_POSITION, SENSOR)
            self._ball_truth_pub = self.create_publisher(PointStamped, topics.BALL_GROUND_TRUTH,
                                                         RELIABLE)
            self._ball_due = Periodic()
        self.create_subscription(JointTrajectory, topics.COMMAND, self._on_command, RELIABLE,
                                 raw=True)
        self._frame_gate = FrameGate(self.settings.lockstep_frame_timeout)
        self._command_gate = CommandGate(self.settings.lockstep_timeout,
                                         self.settings.lockstep_startup_timeout)
        self._apply_lockstep_settings(self.settings)
        self._last_cloud = None  # the last streamed PointCloud2, re-sent while held for
        if self.settings.mode == 'lockstep':
            self.create_subscription(Header, topics.FRAME_SETTLED, self._on_frame_settled,
                                     RELIABLE)
        self._inputs = FaultReporter(self)
        self._resets_pub = self.create_publisher(Header, topics.RESETS, LATCHED)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self._meter = RateMeter()
        self._physics_steps = 0
        self._last_publish = -math.inf
        self._last_cloud_publish = -math.inf
        self._staged = []  # (publisher, message) made on the physics thread, not yet sent
        self._command_latency = deque(maxlen=200)  # sim time at receipt - command stamp, s
        self._camera_ms = float('nan')
        self._pacer = RealtimePacer(self.cell.simulator.timestep,
                                    burst=self.settings.realtime_burst)
        self._camera_due = Periodic()
        self.create_timer(self.settings.diagnostics_period,
                          lambda: self._queue(self._publish_diagnostics),
                          clock=RclpyClock(clock_type=ClockType.STEADY_TIME))
        self._thread = threading.Thread(target=self._run, name='physics', daemon=True)
        self._thread.start()
        self.get_logger().info(
            f'{self.settings.mode} simulation, control period {self.settings.control_period} s, '
            f'camera {self.settings.camera_mode} ({self.cell.camera.rows}x'
            f'{self.cell.camera.cols} rays), watchdog {self.cell.controller.state}')

    def _declare_parameters(self) -> None:
        def check_simulator(settings: SimulatorSettings):
            parse_configuration(settings.initial_configuration, self.robot)

        def check_controller(settings: ControllerSettings):
            if len(settings.kp) != self.robot.dof:
                raise ValueError(f'kp and kd need {self.robot.dof} values')

        def check_node(settings: TorqueControllerSettings):
            physics_steps(settings.lockstep_latency, 'lockstep_latency')
            if physics_steps(settings.control_period, 'control_period') % settings.realtime_burst:
                raise ValueError('realtime_burst must divide the physics steps of a control '
                                 'period')

        self._node_params = SettingsParameters(
            self, file_settings(TorqueControllerSettings, ''), on_change=self._on_node_settings,
            validate=check_node)
        self._sim_params = SettingsParameters(
            self, file_settings(SimulatorSettings, 'sim.'), 'sim.',
            lambda s: self._queue(self.cell.simulator.configure, s), check_simulator)
        self._controller_params = SettingsParameters(
            self, file_settings(ControllerSettings, 'controller.'), 'controller.',
            lambda s: self._queue(self.cell.controller.configure, s), check_controller)
        self._camera_params = SettingsParameters(
            self, load_camera_settings(), 'camera.', self._on_camera_settings)
        self._depth_params = SettingsParameters(
            self, file_settings(DepthNoiseSettings, 'depth.'), 'depth.', self._on_camera_settings)

    def _refuse_sim_time(self, params: list[Parameter]) -> SetParametersResult:
        if any(p.name == 'use_sim_time' and p.value for p in params):
            reason = 'use_sim_time stays false: this node is the clock source'
            self.get_logger().error(f'parameter change refused: {reason}')
            return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def _queue(self, function, *args) -> None:
        self._actions.put(lambda: function(*args))

    def _on_node_settings(self, settings: TorqueControllerSettings) -> None:
        self.settings = settings
        self._queue(self._apply_lockstep_settings, settings)

    def _on_frame_settled(self, msg: Header) -> None:
        self._queue(self._frame_gate.settled, stamp_to_seconds(msg.stamp))

    def _apply_lockstep_settings(self, settings: TorqueControllerSettings) -> None:
        """Apply the emulated latency and the gates' timeouts (physics thread, or start-up)."""
        self.cell.latency = settings.lockstep_latency if settings.mode == 'lockstep' else 0.0
        self._frame_gate.timeout = settings.lockstep_frame_timeout
        self._command_gate.timeout = settings.lockstep_timeout
        self._command_gate.startup_timeout = settings.lockstep_startup_timeout

    def _on_camera_settings(self, _) -> None:
        self._queue(self.cell.camera.configure, self._camera_params.current,
                    self._depth_params.current)

    def _on_transition(self, state: str, message: str) -> None:
        """Count brakes; log a transition, at most once per second of each state and cause."""
        self._brakes += state == BRAKING
        suffix = self._transition_logs.admit(f'{state} {message.split(":")[0]}')
        if suffix is None:
            return
        text = f'watchdog {state}: {message}{suffix}'
        if state == TRACKING:
            self.get_logger().info(text)
        else:
            self.get_logger().warning(text)

    def _on_command(self, data: bytes) -> None:
        self._inputs.heard(topics.COMMAND)
        try:
            command = trajectory_to_command(data, self.robot.joint_names)
        except ValueError as exc:
            self._queue(self.cell.reject, str(exc))
            return
        if self.settings.mode == 'realtime':  # it takes effect at the step the clock is at
            received = self._pacer.now()
            self._actions.put(lambda: self.cell.submit(command), received)
        else:
            received = self.cell.time
            self._queue(self.cell.submit, command)
        self._command_latency.append(received - command.stamp)

    def _on_reset(self, request: Trigger.Request, response: Trigger.Response):
        done = threading.Event()

        def reset():
            self.cell.reset()
            # Frames and ball positions keep their phase to the reset, as the obstacles do.
            self._camera_due.restart(self.cell.time)
            if self._has_ball:
                self._ball_due.restart(self.cell.time)
            self._send_start()
            self._resets_pub.publish(Header(stamp=seconds_to_stamp(self.cell.time),
                                            frame_id=self.robot.base_link))
            done.set()

        self._actions.put(reset)
        response.success = done.wait(10.0)
        configuration = self._sim_params.current.initial_configuration
        response.message = (f'reset to {configuration} at {self.cell.time:.3f} s'
                            if response.success else 'reset not done within 10 s')
        return response

    def close(self) -> None:
        """Stop the physics thread (called by run_node before the node is destroyed)."""
        self._stop.set()
        self._actions.put(lambda: None)
        self._thread.join(5.0)

    def _run(self) -> None:
        try:
            self._send_start()
            self._meter.restart(self._physics_steps, self.cell.time)
            self._pacer.start(self.cell.time)
            loop = self._lockstep if self.settings.mode == 'lockstep' else self._realtime
            while not self._stop.is_set():
                loop()
        except Exception as exc:  # noqa: B902 - log, then end the process, never hang
            if self._stop.is_set() or not rclpy.ok(context=self.context):
                return
            self.get_logger().fatal(f'physics thread failed: {exc!r}; shutting down')
            self.context.try_shutdown()
            raise

    def _lockstep(self) -> None:
        cell, gate = self.cell, self._command_gate
        self._actions.run()
        gate.commands(self._well_formed_commands())
        if gate.planner_absent:
            self._realtime()  # no planner: run on at wall-clock pace, the watchdog rules
            return
        if self._held_for_frame():
            return
        if cell.at_tick() and not cell.command_ready():
            started = cell.counters[ACCEPTED] > 0
            remaining = gate.remaining(cell.time, started, self._well_formed_commands())
            if remaining > 0:
                if time.monotonic() - self._last_publish > RESEND_PERIOD:
                    self._stage_state(resend=True)
                    self._send_staged()
                self._actions.run(timeout=min(remaining, QUEUE_POLL))
                return
            self._pacer.start(cell.time)
            suffix = self._transition_logs.admit('lockstep timeout')
            if suffix is not None:
                self.get_logger().warning(
                    f'lockstep: no command for t = {cell.time:.3f} s within '
                    f'{gate.wait_limit(started)} s: running at wall-clock pace until one '
                    f'arrives{suffix}')
        self._advance()
        self._send_staged()

    def _held_for_frame(self) -> bool:
        """Wait a while for the last streamed frame to be settled; return whether it waits."""
        gate = self._frame_gate
        stamp, timeouts = gate.waiting_for, gate.timeouts
        remaining = gate.remaining()
        if remaining > 0.0:
            if time.monotonic() - self._last_cloud_publish > RESEND_PERIOD:
                self._cloud_pub.publish(self._last_cloud)  # best effort: it may have been lost
                self._last_cloud_publish = time.monotonic()
            self._actions.run(timeout=min(remaining, QUEUE_POLL))
            return True
        if gate.timeouts != timeouts:
            suffix = self._transition_logs.admit('frame timeout')
            if suffix is not None:
                self.get_logger().warning(
                    f'lockstep: the camera frame of t = {stamp:.3f} s not settled within '
                    f'{gate.timeout} s (is anyone answering on {topics.FRAME_SETTLED}?): '
                    f'frames hold the physics again once one is settled{suffix}')
        return False

    def _well_formed_commands(self) -> int:
        """
        Count the commands received so far that were accepted or merely stale.

        A stale one ends planner-absent mode too: at wall-clock pace a planner
        slower than trajectory_timeout only ever delivers stale commands.
        """
        return self.cell.counters[ACCEPTED] + self.cell.counters[STALE]

    def _realtime(self) -> None:
        """
        Run the physics steps due, then wait for the next burst or command.

        One step at a time, the step from t runs when the wall clock is at
        t + timestep and applies the commands received by then. A burst keeps
        that: a command that comes in during the wait wakes the thread, which
        runs the steps due before it, then hands it over. The messages of the
        steps run go out together after the last: sending each between two
        steps cost 10 % more per step (docs/realtime.md).
        """
        step = self._pacer.timestep
        for _ in range(self._pacer.due(self.cell.time)):
            self._actions.run(until=self.cell.time + step)
            self._advance()
        self._send_staged()
        self._actions.run(until=self.cell.time + step,
                          timeout=min(self._pacer.wait(self.cell.time), QUEUE_POLL))

    def _advance(self) -> None:
        cell = self.cell
        cell.step()
        self._physics_steps += 1
        if self._has_ball and self._ball_due.due(cell.time, 1.0 / self.settings.ball_rate):
            self._stage_ball()  # before the state: the planner's tick then sees it
        self._stage_state()
        if (self.settings.camera_mode == 'stream'
                and self._camera_due.due(cell.time, 1.0 / self.settings.camera_rate)
                and self._cloud_pub.get_subscription_count()):
            self._last_cloud = self._stage_cloud(self._render())
            self._last_cloud_publish = time.monotonic()
            if self.settings.mode == 'lockstep' and not self._command_gate.planner_absent:
                self._frame_gate.published(cell.time)

    def _send_start(self) -> None:
        """Send what is staged, then the state and a latched cloud (the start or a reset)."""
        self._stage_state()
        self._stage_latched_cloud()
        self._send_staged()

    def _send_staged(self) -> None:
        """Publish the messages staged on the physics thread, in the order made."""
        for publisher, msg in self._staged:
            publisher.publish(msg)
        self._staged.clear()

    def _stage_state(self, resend: bool = False) -> None:
        """
        Stage /joint_states for the current time, and /clock at a tick (resend: the same).

        /clock goes out once per control tick, not per physics step: every node
        with use_sim_time subscribes it, and 1 kHz costs each of them a quarter
        of a core here.
        """
        cell = self.cell
        if not resend:
            position, velocity = cell.simulator.measure()
            self._joint_state = self._encode_state(cell.time, position, velocity,
                                                   cell.simulator.torque)
            if cell.at_tick():
                # a new message: the one queued last may not have been sent yet
                self._clock_msg = Clock(clock=seconds_to_stamp(cell.time))
        self._staged.append((self._state_pub, self._joint_state))
        if resend or cell.at_tick():
            self._staged.append((self._clock_pub, self._clock_msg))
        self._last_publish = time.monotonic()

    def _stage_ball(self) -> None:
        """Stage the measured ball (base frame) and the true one (tray frame)."""
        sim = self.cell.simulator
        stamp = seconds_to_stamp(self.cell.time)
        for publisher, frame, point in (
                (self._ball_pub, self.robot.base_link, sim.measure_ball()),
                (self._ball_truth_pub, TRAY_BODY, sim.ball_in_tray())):
            msg = PointStamped(point=Point(x=float(point[0]), y=float(point[1]),
                                           z=float(point[2])))
            msg.header.stamp, msg.header.frame_id = stamp, frame
            self._staged.append((publisher, msg))

    def _render(self) -> DepthFrame:
        start = time.perf_counter()
        frame = self.cell.render()
        self._camera_ms = (time.perf_counter() - start) * 1e3
        return frame

    def _stage_latched_cloud(self) -> None:
        if self.settings.camera_mode == 'latched':
            self._stage_cloud(self._render())

    def _stage_cloud(self, frame: DepthFrame) -> PointCloud2:
        camera: CameraSettings = self._camera_params.current
        msg = xyz_to_cloud(frame.points, camera.frame_id, seconds_to_stamp(self.cell.time))
        msg.height, msg.width = frame.rows, frame.cols
        msg.row_step = msg.point_step * frame.cols
        msg.is_dense = False
        self._staged.append((self._cloud_pub, msg))
        return msg

    def _latency_values(self) -> dict:
        """
        Return median/p95 of the command latency and of the start error.

        Latency: state stamp -> command received (sim time; wall in realtime).
        Start error: end effector at a trajectory's first point against the
        arm's when it takes over (SimulatedCell.start_errors).
        """
        latency = np.array(self._command_latency) * 1e3
        start_error = self.cell.start_errors() * 1e3
        return {**median_and_p95(status_keys.COMMAND_LATENCY, latency),
                **median_and_p95(status_keys.START_ERROR, start_error)}

    def _ball_values(self) -> dict:
        if not self._has_ball:
            return {}
        return {'ball_on_tray': str(self.cell.simulator.ball_on_tray()).lower(),
                'ball_off_tray_steps': self.cell.ball_off_tray_steps}

    def _publish_diagnostics(self) -> None:
        cell = self.cell
        rate, factor = self._meter.read(self._physics_steps, cell.time)
        controller, contacts = cell.controller, cell.contacts
        values = {
            'mode': self.settings.mode, status_keys.SIM_TIME: f'{cell.time:.3f}',
            status_keys.PHYSICS_RATE: f'{rate:.1f}',
            status_keys.REAL_TIME_FACTOR: f'{factor:.3f}',
            status_keys.WATCHDOG_STATE: controller.state, 'watchdog_cause': controller.cause,
            status_keys.WATCHDOG_BRAKES: self._brakes,
            'obstacle_contacts': contacts.obstacle, 'self_contacts': contacts.self_collision,
            'lockstep_timeouts': self._command_gate.timeouts,
            'lockstep_frames_held': self._frame_gate.held,
            'lockstep_frame_timeouts': self._frame_gate.timeouts,
            'realtime_dropped_s': f'{self._pacer.dropped:.3f}',
            'camera_render_ms': f'{self._camera_ms:.2f}',
            **self._ball_values(),
            **self._latency_values(),
            **{(status_keys.STEPS if key in STEP_COUNTERS else status_keys.COMMANDS) % key: value
               for key, value in sorted(cell.counters.items())}}
        fault = contacts.total > 0 or (controller.state != TRACKING and not (
            controller.state == HOLDING and controller.cause == 'reset'))
        status = DiagnosticStatus(
            level=DiagnosticStatus.WARN if fault else DiagnosticStatus.OK,
            name=f'{self.get_fully_qualified_name()}: {status_keys.SIMULATOR}',
            hardware_id='mujoco',
            message=f'watchdog {controller.state}: {controller.cause}',
            values=[KeyValue(key=key, value=str(value)) for key, value in values.items()])
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = seconds_to_stamp(cell.time)
        self._diagnostics_pub.publish(msg)


def main(args=None) -> None:
    """Run the torque_controller node until shutdown."""
    run_node(TorqueControllerNode, args)


if __name__ == '__main__':
    main()
