"""
``mppi_planner``: STORM's MPPI at 100 Hz, the controller in a worker process.

Every filtered joint state whose stamp reaches the next control tick (a
multiple of control_period on the ROS clock, so sim time works) is sent to the
worker (the state is subscribed raw and read from its CDR bytes); its plan is
published as /storm/command (CDR bytes) stamped with that state's stamp (the
lockstep simulator waits for exactly that; storm_ros.mpc.tick_schedule, which
also names a simulator waiting between this node's ticks: a control_period
that differs from the torque_controller's). Goals arrive on /goal_pose
(validated; a bad goal is refused and the last good one stays); a goal stamped
later than the newest state takes effect with the first state stamped at or
after it (storm_ros.mpc.goal.GoalSchedule: reproducible lockstep runs), any
other at once; until the first goal the arm holds its pose. Without a filtered
state for stale_state_timeout the node stops commanding (the controller's watchdog
brakes) and says so; it resumes with the first fresh state
(storm_ros.mpc.stale_state). When the clock goes back (the
simulator restarted) the node forgets the ticks, latencies and plans of the old
run, drops a plan still in flight, and the worker starts a new episode: its
optimiser afresh, the pose held until the next goal. A joint state more than
restart_threshold from the plan (the arm reset or moved) starts a new episode
as well (storm_ros.mpc.planner), logged once.

Ball positions on /ball/position (geometry_msgs/PointStamped, base frame, the
balance task's 30 Hz perception) feed a constant-velocity Kalman filter
(storm_ros.estimation.ball_tracker); each estimate, position and velocity, goes
to the worker. A NaN, an unknown frame or an old stamp is refused and the last
good estimate stays; a jump past ball_gate restarts the track (a warning).

Every /storm/scene_points cloud becomes a distance grid, which the worker uses
from the first state stamped after the cloud (storm_ros.mpc.scene_schedule);
/storm/frame_settled (std_msgs/Header, the cloud's stamp) says the grid is held,
so the lockstep simulator steps on (storm_ros.sim.frame_gate). The diagnostics
give the age of the clouds when their grid was handed over (``scene_age_*_ms``:
the stamp of the state planned with it minus the cloud's, sim time), the
latency from the camera to the planner's grid.
"""

from collections import deque
import dataclasses
from dataclasses import dataclass
import math
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, PointStamped, PoseStamped
import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import ColorRGBA, Header
from storm_ros import status_keys, topics
from storm_ros.collision.scene_grid import DistanceGrid
from storm_ros.estimation.ball_tracker import BallTracker
from storm_ros.mpc.delay import DelayEstimator, parse_delay
from storm_ros.mpc.goal import (
    CLOCK_MISMATCH, GOAL_FOREIGN_STAMP, GOAL_WAITS, GoalSchedule, validate_goal)
from storm_ros.mpc.governor import ParticleGovernor
from storm_ros.mpc.mppi_settings import (
    CollisionSettings, MPPISettings, PLANNER_FILE, PLANNER_NODE)
from storm_ros.mpc.scene_schedule import SceneSchedule
from storm_ros.mpc.stale_state import StaleStateWatch
from storm_ros.mpc.tick_schedule import OFF_TICK_WAIT, PLAN, RESEND, TickSchedule
from storm_ros.mpc.worker import PlannerWorker
from storm_ros.nodes.cdr import encode_pose_stamped, encode_trajectory, JointStateDecoder
from storm_ros.nodes.clock_reset import on_clock_reset
from storm_ros.nodes.diagnostics import FaultReporter, median_and_p95
from storm_ros.nodes.launch import run_node
from storm_ros.nodes.messages import (
    arrays_to_pose, cloud_to_xyz, joint_state_arrays, pose_to_arrays, seconds_to_stamp,
    stamp_to_seconds)
from storm_ros.nodes.parameters import SettingsParameters
from storm_ros.nodes.qos import LATCHED, RELIABLE, SENSOR
from storm_ros.robot.kinematics import LinkPose
from storm_ros.robot.model import RobotModel
from storm_ros.robot.transforms import quaternion_error_percent
from storm_ros.settings import load_settings, setting
from trajectory_msgs.msg import JointTrajectory
from visualization_msgs.msg import Marker, MarkerArray

SCENE_AGES = 50
"""Scene clouds whose age (planned state stamp - cloud stamp, sim s) the diagnostics keep."""


@dataclass(frozen=True)
class PlannerNodeSettings:
    """Node-level settings of mppi_planner (the controller's are MPPISettings)."""

    base_frame: str = setting('frame of goals, commands and markers', read_only=True)
    stale_state_timeout: float = setting('stop commanding after this long without a '
                                         'filtered state (s)', 0.001, 10.0)
    shoulder_link: str = setting('link whose origin is the centre of the reachable sphere',
                                 read_only=True)
    max_reach: float = setting('goals farther than this from the shoulder are refused (m)',
                               0.1, 5.0)
    markers_period: float = setting('period of /storm/rollouts (s)', 0.01, 10.0)
    diagnostics_period: float = setting('period of the controller diagnostics (s)',
                                        0.01, 10.0)
    worker_threads: int = setting('torch threads of the worker process (0: torch default)',
                                  0, 64, read_only=True)
    worker_cpu: int = setting('CPU the worker process is pinned to (-1: any); with the '
                              'other nodes kept off that CPU the planner runs undisturbed '
                              '(README, "Time modes")', -1, 1023, read_only=True)
    ball_measurement_noise: float = setting('ball tracker: standard deviation of the measured '
                                            'ball position per axis (m)', 1e-5, 0.1,
                                            read_only=True)
    ball_acceleration_noise: float = setting('ball tracker: standard deviation of the white-'
                                             'noise ball acceleration (m/s^2)', 1e-3, 100.0,
                                             read_only=True)
    ball_gate: float = setting('ball tracker: a measurement this far from the prediction '
                               'restarts the track (m)', 1e-3, 10.0, read_only=True)
    delay_compensation: str = setting("plan for this long after the state's stamp: 'auto' (a "
                                      'high percentile of the measured latency), '
                                      "'off', or seconds")
    adaptive_particles: bool = setting('rate governor: lower num_particles (not below '
                                       'min_particles) while a plan takes longer than the '
                                       'control period, raise it back when there is time')
    min_particles: int = setting('rate governor: the fewest particles it goes down to',
                                 8, 20000)

    def check(self) -> None:
        """Raise ValueError for an unusable delay_compensation."""
        parse_delay(self.delay_compensation)

    @classmethod
    def defaults(cls) -> 'PlannerNodeSettings':
        """Read the defaults from config/planner.yaml."""
        return load_settings(cls, PLANNER_FILE, PLANNER_NODE)


class MPPIPlannerNode(Node):
    """Thin rclpy wrapper around one PlannerWorker (the MPPI controller's process)."""

    def __init__(self):
        super().__init__(PLANNER_NODE)
        self.robot = RobotModel.load()
        self.names = self.robot.joint_names
        self.reporter = FaultReporter(self)
        self._decode_state = JointStateDecoder()
        self.options = SettingsParameters(self, PlannerNodeSettings.defaults(),
                                          on_change=self._on_mppi_settings)
        self.mppi = SettingsParameters(self, MPPISettings.defaults(),
                                       on_change=self._on_mppi_settings)
        self.collision = SettingsParameters(self, CollisionSettings.defaults())
        self._shoulder = LinkPose(self.robot.tree, self.options.current.shoulder_link)(
            np.zeros(self.robot.dof))[1]

        options = self.options.current
        self.ball_tracker = BallTracker(options.ball_measurement_noise,
                                        options.ball_acceleration_noise, options.ball_gate)
        mppi = self.mppi.current
        self.governor = ParticleGovernor(options.min_particles, mppi.num_particles,
                                         mppi.control_period)
        self.worker = PlannerWorker(self._worker_settings(), self.collision.current,
                                    threads=options.worker_threads, cpu=options.worker_cpu)
        self.get_logger().info('starting the MPPI worker process')
        self.worker.start()
        self._lock = threading.Lock()
        self._goal = None
        self._goal_applied_at = None  # stamp (s) of the first state planned for self._goal
        self._goal_of_next_run = False  # self._goal came with the states of a restarted clock
        self._goal_after = 0  # seq of the last plan asked for before self._goal was sent
        self._goals = GoalSchedule()
        self._last_q = None
        self._compute_times = deque(maxlen=200)
        self._unreported_times = []
        self._plan_stamps = deque(maxlen=200)
        self._scene_ages = deque(maxlen=SCENE_AGES)  # planned state stamp - cloud stamp, s
        self._scenes = SceneSchedule()
        self._ticks = TickSchedule(mppi.control_period)
        self._settings_accepted_at = {}
        self._settings_applied_at = {}
        self._clock_mismatch_told = False
        self._running = True
        self._discard_through = 0  # plans up to this seq were asked for on an old clock run
        self._state_watch = StaleStateWatch(lambda: self.get_clock().now().nanoseconds * 1e-9)
        self._forget_clock_run()
        self._clock_reset = on_clock_reset(self, self._on_clock_reset)

        self.command_publisher = self.create_publisher(JointTrajectory, topics.COMMAND,
                                                       RELIABLE)
        self.ee_publisher = self.create_publisher(PoseStamped, topics.EE_POSE, RELIABLE)
        self.marker_publisher = self.create_publisher(MarkerArray, topics.ROLLOUTS, RELIABLE)
        self.diagnostics_publisher = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                                           RELIABLE)
        self.settled_publisher = self.create_publisher(Header, topics.FRAME_SETTLED, RELIABLE)
        self.create_subscription(JointState, topics.FILTERED_JOINT_STATES, self._on_state,
                                 SENSOR, raw=True)
        self.create_subscription(PoseStamped, topics.GOAL, self._on_goal, RELIABLE)
        self.create_subscription(PointCloud2, topics.SCENE_POINTS, self._on_scene, LATCHED)
        self.create_subscription(PointStamped, topics.BALL_POSITION, self._on_ball, SENSOR)
        self.create_timer(self.options.current.stale_state_timeout / 2, self._check_stale)
        self.create_timer(self.options.current.diagnostics_period, self._publish_diagnostics)
        self._receiver = threading.Thread(target=self._receive_plans, daemon=True)
        self._receiver.start()
        self.get_logger().info('mppi_planner ready')

    def _forget_clock_run(self) -> None:
        """Reset what is stamped on the ROS clock (caller holds the lock, or in __init__)."""
        self._ticks.clear()
        self._state_watch.clear()
        self._waiting_state = None  # the newest state of a tick the busy worker could not take
        self._last_qdd = np.zeros(self.robot.dof)
        self._plan_stamps.clear()
        self._scene_ages.clear()
        self._delays = DelayEstimator()
        self._delay = 0.0
        self._last_plan = None
        self._last_markers = -math.inf
        self._goals.waiting = None  # its stamp was on the old run's clock

    def _on_clock_reset(self, _before: float, _after: float) -> None:
        """
        Forget the old run of the clock, and its goal (the worker's restart drops it too).

        A goal that came after the new run's first states but before its
        /clock (discovery of the restarted clock source can lag its states
        by seconds) belongs to the new run: it is planned for again.
        """
        with self._lock:
            kept = None
            if self._goal is not None and self._goal_of_next_run:
                kept = self._goal, self._goal_applied_at
            self._forget_clock_run()
            self._goal = self._goal_applied_at = None
            self._discard_through = self.worker.last_request
            scene = self._scenes.flush()
        self.ball_tracker.reset()
        self.worker.restart()
        if scene is not None:
            self.worker.set_scene(scene[1])
        if kept is not None:
            self._apply_goal(*kept)

    # Inputs.
    def _worker_settings(self) -> MPPISettings:
        """Return the MPPI settings with the governor's particle count when it is on."""
        settings = self.mppi.current
        if not self.options.current.adaptive_particles:
            return settings
        return dataclasses.replace(settings, num_particles=self.governor.count)

    def _on_mppi_settings(self, _settings=None) -> None:
        """Send the MPPI settings to the worker (also after a governor option changed)."""
        settings = self.mppi.current
        with self._lock:
            self._ticks.period = settings.control_period
        self.governor.configure(self.options.current.min_particles, settings.num_particles,
                                settings.control_period)
        self._accepted(self.worker.update_settings(self._worker_settings()))

    def _accepted(self, version: int) -> None:
        """Note the stamp of the latest state (s) when settings ``version`` was accepted."""
        with self._lock:
            self._settings_accepted_at[version] = self._state_watch.last or 0.0

    def _on_goal(self, msg: PoseStamped) -> None:
        options = self.options.current
        stamp = stamp_to_seconds(msg.header.stamp)
        try:
            position, quaternion = pose_to_arrays(msg.pose)
            goal = validate_goal(position, quaternion, msg.header.frame_id,
                                 options.base_frame, self._shoulder, options.max_reach)
        except ValueError as exc:  # GoalError included
            kind = getattr(exc, 'kind', 'values')
            self.reporter.fault(f'goal {kind}', f'goal refused, keeping the previous one: {exc}')
            return
        with self._lock:
            newest = self._state_watch.last
            when = self._goals.offer(stamp, goal, newest)
        self.reporter.count(status_keys.GOALS_ACCEPTED)
        if when == GOAL_WAITS:
            self.reporter.log('goal waits', f'goal waits for its stamp, {stamp:.3f} s')
            return
        if when == GOAL_FOREIGN_STAMP:
            self.reporter.fault('goal stamp', f'goal stamped {stamp:.3f} s, far from the newest '
                                f'joint state ({newest:.3f} s): taken at once (does the sender '
                                'use use_sim_time like this node?)', rejected=False)
        self._apply_goal(goal, newest or 0.0)

    def _apply_goal(self, goal, stamp: float) -> None:
        """Plan for ``goal`` (position (3,), quaternion (4,)) from the state stamped ``stamp``."""
        position, quaternion = goal
        clock = self.get_clock().now().nanoseconds * 1e-9
        with self._lock:
            self._goal, self._goal_applied_at = goal, stamp
            self._goal_of_next_run = stamp < clock - self.options.current.stale_state_timeout
            self._goal_after = self.worker.last_request
        self.worker.set_goal(position, quaternion)
        self.reporter.log('new goal', f'new goal from {stamp:.3f} s: position '
                          f'{np.round(position, 4).tolist()}, orientation '
                          f'{np.round(quaternion, 4).tolist()}')

    def _on_state(self, data: bytes) -> None:
        self.reporter.heard(topics.FILTERED_JOINT_STATES)
        self._plan_from(data)

    def _plan_from(self, data: bytes) -> None:
        """Plan from the first state of each control tick."""
        try:
            msg = self._decode_state(data)
        except ValueError as exc:
            self.reporter.fault('joint state', str(exc))
            return
        stamp = msg.stamp
        with self._lock:
            back = self._state_watch.heard(stamp, self.options.current.stale_state_timeout)
            stale = self._state_watch.stale
            plan, tick = self._last_plan, self._ticks.next_tick
            action = self._ticks.classify(stamp, None if plan is None else plan.state_stamp)
        if back:
            self._log_fresh()
        if action == RESEND and not stale:
            self.command_publisher.publish(self._command(plan))  # the first may have been lost
        elif action == OFF_TICK_WAIT:
            self.reporter.fault('control period', f'the simulator waits at t = {stamp:.3f} s, '
                                f'between two ticks of this planner (control_period '
                                f'{self._ticks.period} s): in lockstep '
                                'torque_controller.control_period must be the same')
        if action != PLAN:
            return
        if self.worker.busy_with is not None:
            self._overrun(tick, data)
            return
        try:
            q, qd, _ = joint_state_arrays(msg, self.names)
            if qd is None:
                raise ValueError('no velocities')
        except ValueError as exc:
            self.reporter.fault('joint state', str(exc))
            return
        with self._lock:
            self._last_q = q
            self._ticks.started(stamp)
            qdd = self._last_qdd
            self._delay = self._delays.delay(self.options.current.delay_compensation)
            delay = self._delay
            goal = self._goals.due(stamp)
            scene = self._scenes.due(stamp)
            if scene is not None and math.isfinite(scene[0]):
                self._scene_ages.append(stamp - scene[0])
        if goal is not None:
            self._apply_goal(goal, stamp)
        if scene is not None:
            self.worker.set_scene(scene[1])
        if self.worker.request(stamp, q, qd, qdd, delay) is None:
            with self._lock:
                self._ticks.refused(tick)
            self._overrun(tick, data)

    def _overrun(self, tick: float, data: bytes) -> None:
        """
        Count a tick the busy worker could not take once, and keep its newest state.

        The worker takes that state as soon as its plan is in (``_on_plan``),
        instead of waiting for the next state: with a plan a little longer than
        the control period, that is what keeps the rate above half the tick rate.
        """
        with self._lock:
            self._waiting_state = data
            first = self._ticks.first_overrun(tick)
        if first:
            self.reporter.fault('overrun', 'planner still busy at a control tick: tick delayed',
                                rejected=False)

    def _on_ball(self, msg: PointStamped) -> None:
        frame = msg.header.frame_id
        if frame not in ('', self.options.current.base_frame):
            self.reporter.fault('ball frame', f'ball position in frame {frame!r} refused '
                                f'(expected {self.options.current.base_frame!r})')
            return
        stamp = stamp_to_seconds(msg.header.stamp)
        tracker = self.ball_tracker
        try:
            restarted = tracker.update(stamp, [msg.point.x, msg.point.y, msg.point.z])
        except ValueError as exc:
            self.reporter.fault('ball position', f'{exc}; keeping the last estimate')
            return
        self.reporter.count('ball positions')
        if restarted:
            self.reporter.fault('ball track', 'ball track (re)started at '
                                f'{np.round(tracker.position, 3).tolist()}', rejected=False)
        self.worker.set_ball(tracker.stamp, tracker.position, tracker.velocity)

    def _on_scene(self, msg: PointCloud2) -> None:
        try:
            points = cloud_to_xyz(msg)
        except ValueError as exc:
            self.reporter.fault('scene cloud', f'{exc}; keeping the previous scene')
            return
        settings = self.collision.current
        start = time.perf_counter()
        grid = DistanceGrid.from_points(points, settings.scene_grid_lower,
                                        settings.scene_grid_upper,
                                        settings.scene_grid_resolution)
        with self._lock:
            self._scenes.offer(stamp_to_seconds(msg.header.stamp), grid, self._state_watch.last)
        self.settled_publisher.publish(msg.header)
        self.reporter.count(status_keys.SCENE_CLOUDS)
        self.reporter.log('scene grid', f'scene grid from {len(points)} points: {grid.occupied} '
                          f'occupied voxels of {grid.distances.size}, built in '
                          f'{1e3 * (time.perf_counter() - start):.0f} ms')

    # Outputs.
    def _receive_plans(self) -> None:
        while self._running and self.context.ok():  # Ctrl-C shuts the context down first
            result = self.worker.receive(timeout=0.1)
            if result is None:
                if not self.worker.alive():
                    self.reporter.fault('worker', 'the MPPI worker process died')
                    time.sleep(1.0)
                continue
            if isinstance(result, str):
                self.reporter.fault('worker', result)
                continue
            try:
                self._on_plan(result)
            except Exception:  # noqa: B902 - rclpy raises RCLError once the context is gone
                if self.context.ok():
                    raise
                return  # Ctrl-C shut the context down while this plan went out

    def _on_plan(self, plan) -> None:
        with self._lock:
            if plan.seq <= self._discard_through:
                return
        if self.options.current.adaptive_particles and self.governor.update(plan.compute_time):
            self.worker.update_settings(self._worker_settings())
        if plan.restarted:
            self.reporter.count('new episodes')
            self.reporter.log('new episode', 'joint state more than restart_threshold from the '
                              'plan (arm reset or moved): optimiser restarted, '
                              + ('holding the pose until the next goal' if plan.holding
                                 else 'planning for the goal given since'))
        with self._lock:
            if plan.holding and plan.seq > self._goal_after:
                self._goal = self._goal_applied_at = None
            self._last_qdd = plan.qdd
            self._last_plan = plan
            self._compute_times.append(plan.compute_time)
            self._unreported_times.append(plan.compute_time)
            self._plan_stamps.append(plan.time)
            self._settings_applied_at.setdefault(plan.settings_version, plan.time)
            stale = self._state_watch.stale
            waiting, self._waiting_state = self._waiting_state, None
        if waiting is not None:
            self._plan_from(waiting)
        if stale:
            return
        # The clock is read before publishing: in lockstep the simulator may step on to
        # the next tick as soon as the command is out, and a late read would count that.
        latency = self.get_clock().now().nanoseconds * 1e-9 - plan.state_stamp
        self.command_publisher.publish(self._command(plan))
        with self._lock:
            self._delays.add(latency)
        self.reporter.count('commands')
        self.ee_publisher.publish(encode_pose_stamped(
            plan.time, self.options.current.base_frame, plan.ee_position, plan.ee_quaternion))
        if plan.time - self._last_markers >= self.options.current.markers_period:
            self._last_markers = plan.time
            self.marker_publisher.publish(self._markers(plan, seconds_to_stamp(plan.time)))

    def _command(self, plan) -> bytes:
        """
        Return the CDR bytes of the plan's JointTrajectory.

        Encoded from the trajectory the worker sent (``plan.sent``): it checked
        it as a JointCommand already, and the receivers check it again.
        """
        return encode_trajectory(plan.state_stamp, self.names, *plan.sent,
                                 frame_id=self.options.current.base_frame)

    def _markers(self, plan, stamp) -> MarkerArray:
        frame = self.options.current.base_frame
        markers = []
        for i, path in enumerate(plan.best_ee_positions):
            if np.isnan(path).any():
                continue
            marker = Marker(type=Marker.LINE_STRIP, action=Marker.ADD, id=i, ns='rollouts')
            marker.header.stamp, marker.header.frame_id = stamp, frame
            marker.scale.x = 0.004
            marker.color = ColorRGBA(r=0.1, g=0.6, b=1.0, a=1.0 if i == 0 else 0.4)
            marker.pose.orientation.w = 1.0
            marker.points = [Point(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in path]
            markers.append(marker)
        with self._lock:
            goal = self._goal
        if goal is not None:
            marker = Marker(type=Marker.ARROW, action=Marker.ADD, id=0, ns='goal')
            marker.header.stamp, marker.header.frame_id = stamp, frame
            marker.pose = arrays_to_pose(*goal)
            marker.scale.x, marker.scale.y, marker.scale.z = 0.1, 0.01, 0.01
            marker.color = ColorRGBA(r=1.0, g=0.3, b=0.1, a=1.0)
            markers.append(marker)
        return MarkerArray(markers=markers)

    def _check_stale(self) -> None:
        now = self.get_clock().now().nanoseconds * 1e-9
        with self._lock:
            changed = self._state_watch.check(self.options.current.stale_state_timeout)
            last, stale = self._state_watch.last, self._state_watch.stale
        if last is not None and abs(now - last) > CLOCK_MISMATCH:
            self.reporter.count('clock mismatches')
            if not self._clock_mismatch_told:
                self._clock_mismatch_told = True
                use_sim_time = str(self.get_parameter('use_sim_time').value).lower()
                self.get_logger().error(
                    f'filtered joint states are stamped {last:.3f} s but the clock of this '
                    f'node reads {now:.3f} s (use_sim_time is {use_sim_time}): not commanding; '
                    'with the simulated cell set use_sim_time:=true, with a real arm false')
            return
        if changed and stale:
            self.reporter.log('stale', f'no filtered joint state for {now - last:.3f} s: '
                              'commands stopped', warning=True)
        elif changed:
            self._log_fresh()

    def _log_fresh(self) -> None:
        self.reporter.log('not stale', 'filtered joint states are back: commanding again')

    def _publish_diagnostics(self) -> None:
        with self._lock:
            plan, goal, stale = self._last_plan, self._goal, self._state_watch.stale
            applied_at, waiting = self._goal_applied_at, self._goals.waiting
            times = np.array(self._compute_times) * 1e3
            unreported, self._unreported_times = self._unreported_times, []
            stamps = np.array(self._plan_stamps)
            accepted = dict(self._settings_accepted_at)
            applied = dict(self._settings_applied_at)
            q = self._last_q
            scene_ages = np.array(self._scene_ages) * 1e3
        status = 'holding (no goal)' if goal is None else 'tracking goal'
        level = DiagnosticStatus.OK
        if stale:
            status, level = 'stale joint state: not commanding', DiagnosticStatus.WARN
        if not self.worker.alive():
            status, level = 'worker process died', DiagnosticStatus.ERROR
        values = {'status': status}
        values.update(median_and_p95(status_keys.WORKER_STEP, times))
        values[status_keys.WORKER_STEPS] = ' '.join(f'{1e3 * t:.2f}' for t in unreported)
        values.update(median_and_p95(status_keys.SCENE_AGE, scene_ages, digits=1))
        if len(stamps) > 1 and stamps[-1] > stamps[0]:
            values['rate_hz'] = f'{(len(stamps) - 1) / (stamps[-1] - stamps[0]):.1f}'
        if plan is not None:
            values.update({f'cost_{name}': f'{value:.4g}' for name, value in plan.costs.items()})
            version = plan.settings_version
            values['settings_version'] = str(version)
            values['settings_accepted_at'] = f'{accepted.get(version, 0.0):.3f}'
            values['settings_applied_at'] = f'{applied.get(version, 0.0):.3f}'
        values['cost.pose.position_weight'] = str(self.mppi.current.cost.pose.position_weight)
        delay = 'off' if self._delay is None else f'{1e3 * self._delay:.1f}'
        values[status_keys.START_DELAY] = delay
        values[status_keys.PARTICLES_IN_USE] = str(self._worker_settings().num_particles)
        if applied_at is not None:
            values[status_keys.GOAL_APPLIED_AT] = f'{applied_at:.3f}'
        if waiting is not None:
            values['goal_waits_until'] = f'{waiting[0]:.3f}'

        tracker = self.ball_tracker
        if tracker.stamp is not None:
            values['ball_position_m'] = ' '.join(f'{v:.4f}' for v in tracker.position)
            values['ball_velocity_m_s'] = ' '.join(f'{v:.4f}' for v in tracker.velocity)
        if goal is not None and q is not None:
            position, quaternion = self.robot.ee_pose(q)
            values['position_error_m'] = f'{np.linalg.norm(position - goal[0]):.5f}'
            values['quaternion_error_percent'] = (
                f'{quaternion_error_percent(quaternion, goal[1]):.4f}')
        msg = DiagnosticArray(status=[DiagnosticStatus(
            level=level, name=f'{self.get_fully_qualified_name()}/{status_keys.CONTROLLER}',
            message=status,
            values=[KeyValue(key=k, value=v) for k, v in values.items()])])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.diagnostics_publisher.publish(msg)

    def close(self) -> None:
        """Stop the plan receiver and the worker process."""
        self._running = False
        self._receiver.join(timeout=2.0)
        self.worker.close()


def main(args=None) -> None:
    run_node(MPPIPlannerNode, args)


if __name__ == '__main__':
    main()
