"""
Watch the running cell from outside: send goals, measure errors and clearance.

An rclpy node in its own context (spun on a background thread) that listens to
/clock, /storm/ee_pose, /storm/command and /diagnostics and publishes
/goal_pose. Used by scripts/demo, the closed-loop cell tests and the loop
benchmark, so it keeps its own load small (it shares the cores with the cell
it measures): rclpy's EventsExecutor, and commands and poses kept as their
CDR bytes until asked for (clearance too is computed then). Without
``motion`` it hears neither the clock nor poses nor commands (the loop
benchmark reads the controller's own status instead). Clearance is the
smallest signed distance between the robot's collision spheres (all links but
the fixed base) and the scene's obstacles, evaluated at every commanded
state (moving obstacles where they were at its stamp: their script restarts at
each ``reset_arm``, whose sim time /storm/resets gives).
"""

import atexit
import contextlib
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rcl_interfaces.srv import SetParameters
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header
from std_srvs.srv import Trigger
from storm_ros import status_keys, topics
from storm_ros.bag.reaching_metrics import goal_errors
from storm_ros.collision.clearance import Clearance
from storm_ros.control.torque_law import ACCEPTED
from storm_ros.nodes.diagnostics import SILENT_KEY
from storm_ros.nodes.launch import SPIN_TIMEOUT
from storm_ros.nodes.messages import (
    arrays_to_pose, pose_to_arrays, seconds_to_stamp, stamp_to_seconds,
    trajectory_to_command)
from storm_ros.nodes.qos import LATCHED, RELIABLE, SENSOR
from storm_ros.robot.model import RobotModel
from storm_ros.world.scene import Scene
from trajectory_msgs.msg import JointTrajectory


GOAL_LEAD = 0.1
"""Sim time (s) after a reset at which a trial's goal is stamped to take effect. In lockstep
10 control ticks take 10 plans, far longer than the goal's message, so it arrives before
its tick and acts at the same tick in every run (storm_ros.mpc.goal.GoalSchedule)."""


class CellMonitor:
    """An observer and goal sender for a cell in ROS domain ``domain_id``."""

    def __init__(self, domain_id: int, scene: Scene | None = None, motion: bool = True):
        """
        Join ROS domain ``domain_id``; ``scene``: the obstacles of the clearance.

        motion: subscribe to /clock, /storm/ee_pose and /storm/command
        (``ee_pose``, ``commands``, the clearance and the goal errors need
        them). Without, the monitor takes a few points of a core less
        (docs/realtime.md), its sim time comes from the controller's status
        (once per second) and it is ready once the controller has accepted a
        command.
        """
        self.motion = motion
        self.robot = RobotModel.load()
        self.scene = scene or Scene.load()
        self._clearance_model = Clearance(self.robot, self.scene)
        self.motion_origin = 0.0  # sim time (s) of the last reset: moving obstacles start
        self._lock = threading.Lock()
        self._time = 0.0
        self._ee = None
        self._ee_bytes = None  # the newest /storm/ee_pose, decoded when asked for
        self._commands: list[tuple[float, np.ndarray]] = []
        self._command_bytes: list[bytes] = []  # received, not decoded yet
        self.diagnostics: dict[str, dict[str, str]] = {}
        self._loss_reports: list[tuple[float, str, str]] = []
        self._resets: list[float] = []  # sim times (s) of the resets heard on /storm/resets
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node('cell_monitor', context=self.context)
        if motion:  # /clock with SENSOR, as rclpy's TimeSource
            self.node.create_subscription(Clock, topics.CLOCK, self._on_clock, SENSOR)
            self.node.create_subscription(PoseStamped, topics.EE_POSE, self._on_ee, RELIABLE,
                                          raw=True)
            self.node.create_subscription(JointTrajectory, topics.COMMAND, self._on_command,
                                          RELIABLE, raw=True)
        self.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diagnostics,
                                      RELIABLE)
        self.node.create_subscription(Header, topics.RESETS, self._on_reset, LATCHED)
        self.goal_publisher = self.node.create_publisher(PoseStamped, topics.GOAL, RELIABLE)
        self.executor = EventsExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._closed = threading.Event()
        self._spinner = threading.Thread(target=self._spin, daemon=True)
        self._spinner.start()
        atexit.register(self.close)  # a C++ executor still spinning at exit aborts Python

    def _spin(self) -> None:
        try:
            while not self._closed.is_set() and self.context.ok():
                self.executor.spin_once(timeout_sec=SPIN_TIMEOUT)
        except (ExternalShutdownException, rclpy.executors.ShutdownException):
            pass

    def _on_clock(self, msg: Clock) -> None:
        with self._lock:
            self._time = stamp_to_seconds(msg.clock)

    def _on_reset(self, msg: Header) -> None:
        with self._lock:
            self._resets.append(stamp_to_seconds(msg.stamp))

    def _on_ee(self, data: bytes) -> None:
        with self._lock:
            self._ee_bytes = data

    def _on_command(self, data: bytes) -> None:
        with self._lock:
            self._command_bytes.append(data)

    def _decode_commands(self) -> list[tuple[float, np.ndarray]]:
        """Decode the commands received since the last call; return all (caller holds the lock)."""
        for data in self._command_bytes:
            try:
                command = trajectory_to_command(data, self.robot.joint_names)
            except ValueError:
                continue  # the controller refuses it too; tests inject such commands
            self._commands.append((command.stamp, command.position[0].copy()))
        self._command_bytes.clear()
        return self._commands

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        now = time.monotonic()
        with self._lock:
            for status in msg.status:
                self.diagnostics[status.name] = {kv.key: kv.value for kv in status.values}
                self._loss_reports += [(now, status.name, kv.key[len(SILENT_KEY):])
                                       for kv in status.values if kv.key.startswith(SILENT_KEY)]

    def sim_time(self) -> float:
        """Return the newest /clock time (s); without ``motion``, the controller's status's."""
        if not self.motion:
            return float(self.status_values(status_keys.SIMULATOR).get(status_keys.SIM_TIME, 0))
        with self._lock:
            return self._time

    def ee_pose(self):
        """Return the latest (stamp, position (3,), quaternion (4,)) or None."""
        with self._lock:
            data, self._ee_bytes = self._ee_bytes, None
            if data is not None:
                msg = deserialize_message(data, PoseStamped)
                with contextlib.suppress(ValueError):  # non-finite: keep the last good one
                    self._ee = (stamp_to_seconds(msg.header.stamp), *pose_to_arrays(msg.pose))
            return self._ee

    def commands(self) -> list[tuple[float, np.ndarray]]:
        """Return (stamp, q (n,)) of every command received so far."""
        with self._lock:
            return list(self._decode_commands())

    def wait_for(self, predicate, wall_timeout: float, what: str):
        """Wait until predicate() is truthy (checked every 20 ms); raise TimeoutError."""
        end = time.monotonic() + wall_timeout
        while time.monotonic() < end:
            value = predicate()
            if value:
                return value
            time.sleep(0.02)
        raise TimeoutError(f'timed out after {wall_timeout} s waiting for {what}')

    def wait_until_ready(self, timeout: float, cell=None) -> None:
        """
        Wait until the planner publishes end-effector poses (and every node lives).

        Without ``motion``: until the controller reports an accepted command.
        With a bag_recorder in the cell, also until it has subscribed to the goals.
        """
        goal_subscribers = 2 if cell is not None and 'bag_recorder' in cell.processes else 1

        def planning() -> bool:
            if self.motion:
                return self.ee_pose() is not None
            return self.accepted_commands(-float('inf')) is not None

        def ready():
            if cell is not None and cell.dead():
                raise RuntimeError(f'cell nodes exited: {cell.dead()} (logs: {cell.log_dir})')
            return planning() and self.subscribers(topics.GOAL) >= goal_subscribers
        self.wait_for(ready, timeout, 'the planner to start')

    def accepted_commands(self, after: float) -> tuple[float, int] | None:
        """
        Return (sim time s, commands accepted so far) of the controller's newest status.

        None unless that status is from sim time ``after`` or later and counts
        an accepted command.
        """
        values = self.status_values(status_keys.SIMULATOR)
        stamp = float(values.get(status_keys.SIM_TIME, '-inf'))
        count = int(values.get(status_keys.COMMANDS % ACCEPTED, 0))
        return (stamp, count) if stamp >= after and count > 0 else None

    def scene_clouds(self) -> int:
        """Return how many scene clouds the planner has built a grid from (its diagnostics)."""
        planner = self.status_values(status_keys.PLANNER_REPORTER)
        return int(planner.get(status_keys.SCENE_CLOUDS, 0))

    def wait_for_scene(self, timeout: float, after: int = 0) -> None:
        """Wait (wall s) until the planner has built a grid from more than ``after`` clouds."""
        self.wait_for(lambda: self.scene_clouds() > after, timeout, "the planner's scene grid")

    def send_goal(self, position, orientation, frame_id: str = 'panda_link0',
                  stamp: float = 0.0) -> None:
        """Publish a goal; one stamped ahead of the clock takes effect at its stamp (s)."""
        msg = PoseStamped()
        msg.header.frame_id = frame_id
        msg.header.stamp = seconds_to_stamp(stamp)
        msg.pose = arrays_to_pose(position, orientation)
        self.goal_publisher.publish(msg)

    def send_goal_until_accepted(self, position, orientation, wall_timeout: float = 60.0):
        """
        Send a goal every second until the planner counts one more accepted goal.

        /goal_pose is volatile: a goal sent before a just (re)started planner
        has matched this publisher is lost. Raises TimeoutError.
        """
        def accepted() -> int:
            return int(self.status_values(status_keys.PLANNER_REPORTER).get(
                status_keys.GOALS_ACCEPTED, 0))
        before = accepted()
        end = time.monotonic() + wall_timeout
        while time.monotonic() < end:
            self.send_goal(position, orientation)
            resend = time.monotonic() + 1.0
            while time.monotonic() < resend:
                if accepted() > before:
                    return
                time.sleep(0.02)
        raise TimeoutError(f'no goal accepted by the planner within {wall_timeout} s')

    def goal_errors(self, goal) -> tuple[float, float]:
        """Return (position error m, quaternion error %) of the latest EE pose to a goal."""
        _, position, quaternion = self.ee_pose()
        distance, percent = goal_errors(position, quaternion, np.asarray(goal['position']),
                                        goal['orientation'])
        return float(distance), float(percent)

    def wait_until_reached(self, goal, timeout: float, position_tolerance: float,
                           quaternion_tolerance: float, hold: float = 0.2,
                           wall_per_sim_second: float = 60.0) -> float | None:
        """
        Return the sim time the goal was first reached and then held for ``hold`` s.

        None if not reached within ``timeout`` s of sim time (or the wall-clock
        cap of wall_per_sim_second per sim second, for a stalled cell).
        """
        start = self.sim_time()
        wall_end = time.monotonic() + 30.0 + wall_per_sim_second * timeout
        since = None
        while self.sim_time() - start < timeout and time.monotonic() < wall_end:
            pose = self.ee_pose()
            if pose is not None and pose[0] >= start:
                p_error, q_error = self.goal_errors(goal)
                inside = p_error < position_tolerance and q_error < quaternion_tolerance
                since = (since if since is not None else pose[0]) if inside else None
                if since is not None and pose[0] - since >= hold:
                    return since
            time.sleep(0.01)
        return None

    def min_clearance_since(self, start: float) -> float:
        """Return the smallest sphere-obstacle clearance (m) of commands stamped >= start."""
        with self._lock:
            commands = [(t, q) for t, q in self._decode_commands() if t >= start]
        if not commands:
            return float('inf')
        stamps, q = (np.array(values) for values in zip(*commands))
        return float(self._clearance_model.obstacles(q, stamps - self.motion_origin).min())

    def status_values(self, name_suffix: str) -> dict[str, str]:
        """Return the latest values of the diagnostic status whose name ends so ({} if none)."""
        with self._lock:
            return next((dict(values) for name, values in self.diagnostics.items()
                         if name.endswith(name_suffix)), {})

    def losses_reported(self, since: float) -> dict[tuple[str, str], float]:
        """
        Return the inputs reported lost after ``since`` (monotonic s) and when, first.

        Keys: (diagnostic status name, e.g. '/mppi_planner', topic); values:
        monotonic time (s) of the first status naming the topic silent.
        """
        first = {}
        with self._lock:
            for stamp, name, topic in self._loss_reports:
                if stamp >= since:
                    first.setdefault((name, topic), stamp)
        return first

    def planner_latency(self) -> str:
        """Return the planner's reported latency 'median / p95 ms'."""
        values = self.status_values(status_keys.PLANNER)
        median, p95 = status_keys.reported_median_and_p95(values, status_keys.WORKER_STEP)
        return 'n/a' if median == 'n/a' else f'{median} / {p95} ms'

    def call(self, service_type, name: str, request, timeout: float = 30.0):
        """Call a service of the cell and return its response (TimeoutError if none)."""
        client = self.node.create_client(service_type, name)
        try:
            if not client.wait_for_service(timeout_sec=timeout):
                raise TimeoutError(f'service {name} is not available')
            future = client.call_async(request)
            self.wait_for(future.done, timeout, name)
            return future.result()
        finally:
            self.node.destroy_client(client)

    def set_parameters(self, node: str, values: dict) -> list[SetParametersResult]:
        """Set parameters of a cell node, as ``ros2 param set``; return the node's answers."""
        request = SetParameters.Request(
            parameters=[Parameter(name, value=value).to_parameter_msg()
                        for name, value in values.items()])
        return self.call(SetParameters, f'/{node}/set_parameters', request).results

    def reset_arm(self, timeout: float = 30.0) -> float:
        """
        Put the simulated arm back at its initial configuration; return the reset's sim time.

        The time comes from /storm/resets: the first stamp heard after the call
        that is not older than the clock before it (a latched earlier reset
        arriving late is not this one).
        """
        with self._lock:
            heard, before = len(self._resets), self._time
        response = self.call(Trigger, topics.RESET_SERVICE, Trigger.Request(), timeout)
        if not response.success:
            raise RuntimeError(f'reset failed: {response.message}')

        def this_reset():
            with self._lock:
                return next((t for t in self._resets[heard:] if t >= before), None)

        # A reset moves time on to the next tick: its time is > 0, so truthy.
        self.motion_origin = self.wait_for(this_reset, timeout, f'the reset on {topics.RESETS}')
        return self.motion_origin

    def subscribers(self, topic: str) -> int:
        """Return how many subscriptions match ``topic`` in the graph."""
        return self.node.count_subscribers(topic)

    def close(self) -> None:
        """Stop spinning, then destroy the node and the context (again: nothing)."""
        if self._closed.is_set():
            return
        self._closed.set()
        self._spinner.join(timeout=2 * SPIN_TIMEOUT + 1.0)
        atexit.unregister(self.close)
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
