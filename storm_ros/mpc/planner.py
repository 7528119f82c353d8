"""
The planner the MPPI worker process runs: controller + collision terms + hold + ball.

``Planner.step`` plans from a joint state; with no goal yet it holds the
current end-effector pose. The self-collision term gets the model its
settings name (storm_ros.collision), the scene term each new distance grid;
CollisionSettings say whether the cost terms' kernels are compiled. The
balance terms get the tray of ``balance_scene_file``; each step moves the
latest ball estimate (base frame) on to the state's stamp at constant
velocity and expresses it in the tray frame of the state, the start of the
ball rollouts (storm_ros.mpc.costs.ball); an estimate older than
``cost.ball.timeout`` pauses the ball term.

Delay compensation (released STORM's ``predict_next_state``): asked to plan
for ``delay`` s after the state's stamp (0 included), the step starts from
the state that the trajectories being executed (its own recent plans, each
taking over at its first point, as the torque controller follows them)
command for that moment, so the new plan takes over without a jump and the
measurement noise stays out of the commands (the torque law closes the loop
on the tracking error); a measured state far from the commanded one is moved
on to that moment with their accelerations instead. Without compensation
(delay None) the plan starts from the measured state.
"""

from collections import deque

import numpy as np
from storm_ros.collision.factory import make_self_collision
from storm_ros.collision.scene_grid import DistanceGrid
from storm_ros.control.reference import followed, integrate_followed
from storm_ros.mpc.mppi_controller import MPPIController, Plan, RobotState
from storm_ros.mpc.mppi_settings import CollisionSettings, MPPISettings
from storm_ros.robot.model import RobotModel
from storm_ros.world.scene import Scene

SENT_PLANS = 128
"""Plans kept for the prediction: more than a 1 s delay at 100 Hz."""


class Planner:
    """MPPIController with its self-collision model, scene grid, tray and ball."""

    def __init__(self, settings: MPPISettings, collision: CollisionSettings,
                 robot: RobotModel | None = None, logger=None):
        self.robot = robot or RobotModel.load()
        self.controller = MPPIController(self.robot, settings)
        costs, kinematics = self.controller.costs, self.controller.kinematics
        self_settings = settings.cost.self_collision
        if self_settings.model != 'none':
            costs['self_collision'].model = make_self_collision(
                self_settings.model, self.robot, kinematics.device, kinematics.dtype,
                self_settings.margin, fallback_to_analytic=self_settings.fallback,
                logger=logger, compile_kernel=collision.compile_kernels)
        if collision.compile_kernels:
            costs.compile_kernels(logger)
        costs.warm_up()
        tray = Scene.load(settings.balance_scene_file).tray
        if tray is None and settings.task == 'balance':
            raise ValueError(f'task balance: {settings.balance_scene_file} has no tray')
        if tray is not None:
            costs['tray_tilt'].set_tray(tray)
            costs['ball'].set_tray(tray)
        self.ball = None
        self.sent = deque(maxlen=SENT_PLANS)  # recent plans as JointCommands, oldest first
        self.holding = True  # no goal since the start or the last restart: hold the pose
        self._new_goal = None  # (position, quaternion) of a goal given since the last step

    def update(self, settings: MPPISettings) -> None:
        """Apply new settings between steps (the optimiser keeps its state)."""
        if settings.task == 'balance' and self.controller.costs['ball'].tray is None:
            raise ValueError(f'task balance: {settings.balance_scene_file} has no tray')
        self.controller.update_settings(settings)

    def set_scene(self, distances: np.ndarray, lower, resolution: float,
                  occupied: int) -> None:
        """Use a new scene distance grid (see storm_ros.collision.scene_grid)."""
        self.controller.costs['scene_collision'].set_grid(
            DistanceGrid(distances, np.asarray(lower, float), resolution, occupied))

    def set_ball(self, stamp: float, position, velocity) -> None:
        """Use a ball estimate at ``stamp`` (s): position (3,) m, velocity (3,) m/s, base."""
        self.ball = (float(stamp), np.asarray(position, float), np.asarray(velocity, float))

    def _start_ball(self, stamp: float, q) -> None:
        """Set the ball rollouts' start: the estimate at ``stamp`` in the tray frame at q."""
        ball = self.controller.costs['ball']
        if self.ball is None or ball.tray is None:
            return
        measured_at, position, velocity = self.ball
        if abs(stamp - measured_at) > ball.settings.timeout:
            ball.clear()
            return
        rotation, origin = ball.tray.pose(*self.robot.ee_frame(q))
        position = position + velocity * (stamp - measured_at)
        ball.set_state(rotation.T @ (position - origin), rotation.T @ velocity)

    def set_goal(self, position, quaternion_xyzw) -> None:
        """
        Plan for an end-effector goal from the next step: position (3,) m, (x, y, z, w).

        The first goal after a hold starts the optimiser afresh (no warm start,
        initial noise), as after a restart: the hold's adapted noise says
        nothing about the move to come.
        """
        if self.holding:
            self.controller.reset()
        self.controller.set_goal(position, quaternion_xyzw)
        self.holding = False
        self._new_goal = (position, quaternion_xyzw)

    def restart(self) -> None:
        """Start a new episode: forget the plans sent, the warm start, the ball and the goal."""
        self.controller.reset()
        self.controller.clear_goal()
        self.holding = True
        self.sent.clear()
        self.ball = None

    def off_plan(self, stamp: float, q) -> float:
        """Return how far (rad, largest joint) q (n,) is from what the sent plans command."""
        if not self.sent:
            return 0.0
        return float(np.abs(followed(self.sent, stamp).desired(stamp)[0] - q).max())

    def predict(self, stamp: float, q, qd, qdd, delay: float | None) -> RobotState:
        """
        Return the start state (n,) each for stamp + delay (s) from the one at ``stamp``.

        The state the plans sent so far command at stamp + delay, as the
        controller follows them, while the measured q is within
        ``start_tolerance`` of what they command at ``stamp``; else the
        measured (q, qd) moved on with their accelerations. With no plan yet,
        or with delay None (compensation off), the state itself.
        """
        return self._predict(stamp, q, qd, qdd, delay, self.off_plan(stamp, q))

    def _predict(self, stamp: float, q, qd, qdd, delay: float | None,
                 off_plan: float) -> RobotState:
        """``predict``, given ``off_plan(stamp, q)``."""
        if delay is None or not self.sent:
            return RobotState(np.asarray(q, float), np.asarray(qd, float), np.asarray(qdd, float))
        start = stamp + delay
        commanded = followed(self.sent, start).desired(start)
        if off_plan <= self.controller.settings.start_tolerance:
            return RobotState(*commanded)
        q, qd = integrate_followed(self.sent, q, qd, stamp, start)
        return RobotState(q, qd, commanded[2])

    def step(self, stamp: float, q, qd, qdd, delay: float | None = 0.0) -> Plan:
        """
        Plan from the joint state at ``stamp`` (s) for ``delay`` s later; hold the pose if no goal.

        The plan starts at stamp + delay, from the predicted state (``predict``);
        a state off the plan starts a new episode first (``restart``; the plan's
        ``restarted``).
        """
        off_plan = self.off_plan(stamp, q)
        restarted = off_plan > self.controller.settings.restart_threshold
        if restarted:
            self.restart()
            qdd = np.zeros_like(qdd)
            if self._new_goal is not None:
                self.set_goal(*self._new_goal)
        self._new_goal = None
        state = self._predict(stamp, q, qd, qdd, delay, off_plan)
        if self.controller.goal_position is None:
            self.controller.set_goal(*self.robot.ee_pose(state.q))
        start = stamp + (delay or 0.0)
        self._start_ball(start, state.q)
        plan = self.controller.step(state, start)
        plan.restarted, plan.holding = restarted, self.holding
        self.sent.append(plan.command(stamp))
        return plan
