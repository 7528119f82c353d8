"""
The running cost of paper Eq 7, batched over rollouts x steps.

    c = alpha_p c_pose + alpha_s c_stop + alpha_j c_joint + alpha_m c_manip
        + alpha_c (c_self + c_scene) + alpha_v c_velocity
        [+ alpha_b c_ball + alpha_t c_tilt]            (task balance, paper section 4.1)

(alpha_p is split into the pose cost's position and orientation weights.) The
collision terms are pluggable: any callable ``term(rollout) -> (K, H)``. The
balance terms need ``ball`` (a BallCost, storm_ros.mpc.costs.ball): the tilt
term applies whenever the task is balance, the ball term once a ball state is set.
"""

from typing import Callable

from storm_ros.mpc.costs.ball import BallCost
from storm_ros.mpc.costs.collision_steps import CheckedRollout, CollisionSteps
from storm_ros.mpc.costs.joint_limits import joint_limit_cost
from storm_ros.mpc.costs.manipulability import manipulability_cost
from storm_ros.mpc.costs.pose import PoseCost
from storm_ros.mpc.costs.stop import stop_cost
from storm_ros.mpc.costs.velocity import velocity_cost
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.mpc.rollout import Rollout
from storm_ros.robot.model import RobotKinematics
import torch

CollisionTerm = Callable[[CheckedRollout], torch.Tensor]
TERM_NAMES = ('pose', 'stop', 'velocity', 'joint_limits', 'manipulability',
              'self_collision', 'scene_collision', 'tray_tilt', 'ball')
"""Every weighted term a CostStack can report, in the order it reports them."""


class CostStack:
    """Weighted sum of the cost terms; also reports each weighted term."""

    def __init__(self, kinematics: RobotKinematics,
                 self_collision: CollisionTerm | None = None,
                 scene_collision: CollisionTerm | None = None):
        self.kinematics = kinematics
        model = kinematics.model
        tensor = kinematics.chain.tensor
        self.pose = PoseCost(kinematics.device, kinematics.dtype)
        self._lower, self._upper = tensor(model.limits.lower), tensor(model.limits.upper)
        self._velocity = tensor(model.limits.velocity)
        self._acceleration = tensor(model.limits.acceleration)
        self.self_collision = self_collision
        self.scene_collision = scene_collision
        self.collision_steps = CollisionSteps(kinematics)
        self.ball: BallCost | None = None

    def needs_spheres(self, settings: MPPISettings) -> bool:
        """Whether the rollout's kinematics should hold the sphere centres of every step."""
        active = self.self_collision is not None or self.scene_collision is not None
        checked, _ = self.collision_steps.layout(settings.horizon, settings.collision_first_steps,
                                                 settings.collision_step_stride)
        every_step = len(checked) == settings.horizon
        return active and every_step and settings.collision_weight > 0

    def __call__(self, rollout: Rollout, settings: MPPISettings):
        """Return the total cost (K, H) and the weighted terms {name: (K, H)}."""
        terms = {name: term() for name, term in self.deferred(rollout, settings).items()}
        return sum(terms.values()), terms

    def deferred(self, rollout: Rollout,
                 settings: MPPISettings) -> dict[str, Callable[[], torch.Tensor]]:
        """
        Return the active weighted terms as calls {name: () -> (K, H)}, in order.

        The names are a subsequence of ``TERM_NAMES``. The checked steps of the
        collision terms are built here, once for both (``scripts/bench mppi``
        times each call and that step apart).
        """
        k, h = rollout.shape
        s = settings
        kin = rollout.kinematics
        terms = {
            'pose': lambda: self.pose(kin.ee_pose12, s).view(k, h),
        }
        if s.stop_weight > 0:
            terms['stop'] = lambda: s.stop_weight * stop_cost(
                rollout.qd, rollout.time_left, s.stop_acceleration_fraction * self._acceleration)
        if s.velocity_weight > 0:
            terms['velocity'] = lambda: s.velocity_weight * velocity_cost(rollout.qd)
        if s.joint_limit_weight > 0:
            terms['joint_limits'] = lambda: s.joint_limit_weight * joint_limit_cost(
                rollout.q, rollout.qd, self._lower, self._upper, self._velocity,
                s.joint_limit_margin)
        if s.manipulability_weight > 0 and kin.jacobian is not None:
            terms['manipulability'] = lambda: s.manipulability_weight * manipulability_cost(
                kin.jacobian.permute(1, 2, 0), s.manipulability_threshold).view(k, h)
        collision = [(name, term) for name, term in (('self_collision', self.self_collision),
                                                     ('scene_collision', self.scene_collision))
                     if term is not None]
        if s.collision_weight > 0 and collision:
            checked, owner = self.collision_steps(rollout, s.collision_first_steps,
                                                  s.collision_step_stride)
            for name, term in collision:
                terms[name] = lambda term=term: s.collision_weight * term(checked)[:, owner]
        if s.task == 'balance' and self.ball is not None:
            terms['tray_tilt'] = lambda: s.tray_tilt_weight * self.ball.tilt_excess(
                kin.ee_pose12, s.tray_tilt_limit).view(k, h)
            if self.ball.active:
                terms['ball'] = lambda: s.ball_weight * self.ball.distance(kin.ee_pose12,
                                                                           rollout.dt)
        return terms
