"""
Goal-pose cost (paper Eq 1).

With E = I - R_g^T R_ee and e = R_g^T (d_ee - d_g) (position error in the goal frame):

    rotation term  c_R = sum_k alpha1_k ||E_k,:||^2
    position term  c_d = sum_k alpha2_k e_k^2
    cost = w_d * c_d + w_R * c_R                 (norm 'squared', Eq 1 as written)
    cost = w_d * sqrt(c_d) + w_R * sqrt(c_R)     (norm 'linear', released STORM)
    cost = w_d * sqrt(c_d) + w_R * sqrt(c_phi)   (norm 'axis_angle')

with c_phi = sum_k alpha1_k phi_k^2, phi_k = 2 asin(||E_k,:|| / 2) the angle (rad)
between the tool's axis k and the goal's. Near the goal ||E_k,:|| = phi_k, so
'axis_angle' equals 'linear' there; far from it the chord ||E_k,:|| flattens
(its slope in phi_k is cos(phi_k / 2), 0 at a half turn) while the angle keeps
its slope, so a tool turned nearly upside down is still pulled back.

alpha1 weighs the rows of E: row k is zero when the end effector's axes project
onto goal axis k as the goal's do, so a large alpha1_2 keeps the tool z axis on
the goal's z axis ("keep the tool vertical"); alpha2 weighs position error per
goal axis (partial-position goals).
"""

from dataclasses import dataclass

import numpy as np
from storm_ros.mpc.costs.term import CostTerm
from storm_ros.settings import setting
import torch

NORMS = ('squared', 'linear', 'axis_angle')


@dataclass(frozen=True)
class PoseSettings:
    """Weights and norm of the pose cost (parameters cost.pose.*)."""

    position_weight: float = setting('alpha_p position weight (w_d)', 0.0, 1e6)
    orientation_weight: float = setting('alpha_p orientation weight (w_R)', 0.0, 1e6)
    position_axis_weights: list[float] = setting('alpha2: position error weight per goal '
                                                 'axis x, y, z', 0.0, 1e6)
    orientation_axis_weights: list[float] = setting('alpha1: orientation error weight per '
                                                    'goal axis x, y, z', 0.0, 1e6)
    norm: str = setting('squared (Eq 1), linear (released STORM) or axis_angle (linear in '
                        'the angles of the tool axes)', choices=NORMS)

    def check(self) -> None:
        """Raise ValueError unless both axis weights have 3 values."""
        for name in ('position_axis_weights', 'orientation_axis_weights'):
            if len(getattr(self, name)) != 3:
                raise ValueError(f'cost.pose.{name} needs 3 values')


class PoseCost(CostTerm):
    """Eq 1 on end-effector poses (B, 12) = [row-major R, p], base frame."""

    name = 'pose'
    Settings = PoseSettings

    def __init__(self, settings: PoseSettings, kinematics):
        super().__init__(settings, kinematics)
        self.goal_rotation = None

    @property
    def active(self) -> bool:
        """Return True: the goal is what the planner optimises for."""
        return True

    def set_goal(self, position, rotation) -> None:
        """Set the goal: position (3,) m and rotation matrix (3, 3), base frame."""
        rotation = np.asarray(rotation, float)
        # D = R_g^T R_ee as a linear map of the 9 row-major entries of R_ee.
        to_goal_frame = np.zeros((9, 9))
        for k in range(3):
            for j in range(3):
                for i in range(3):
                    to_goal_frame[3 * k + j, 3 * i + j] = rotation[i, k]
        self.goal_position = torch.as_tensor(position, dtype=self.dtype,
                                             device=self.device)[:, None]
        self.goal_rotation = torch.as_tensor(rotation, dtype=self.dtype, device=self.device)
        self._to_goal_frame = torch.as_tensor(to_goal_frame, dtype=self.dtype,
                                              device=self.device)
        self._identity = torch.eye(3, dtype=self.dtype, device=self.device).reshape(9, 1)

    def errors(self, ee_pose12: torch.Tensor, orientation_axis_weights,
               position_axis_weights, axis_angles: bool = False
               ) -> tuple[torch.Tensor, torch.Tensor]:
        """
        Compute the weighted squared position and rotation errors, each (B,).

        The rotation error is c_R, or c_phi with ``axis_angles``.
        """
        rows = ee_pose12.t()
        if not rows.is_contiguous():
            rows = rows.contiguous()
        rotation_error = self._identity - self._to_goal_frame @ rows[:9]
        axis_weights = torch.as_tensor(orientation_axis_weights, dtype=self.dtype,
                                       device=self.device)
        per_axis = rotation_error.square().view(3, 3, -1).sum(1)
        if axis_angles:
            per_axis = (2.0 * torch.asin((0.5 * per_axis.sqrt()).clamp(max=1.0))).square()
        c_rotation = axis_weights @ per_axis
        position_error = self.goal_rotation.t() @ (rows[9:] - self.goal_position)
        c_position = torch.as_tensor(position_axis_weights, dtype=self.dtype,
                                     device=self.device) @ position_error.square()
        return c_position, c_rotation

    def pose_cost(self, ee_pose12: torch.Tensor) -> torch.Tensor:
        """Return the weighted pose cost (B,) of end-effector poses (B, 12)."""
        s = self.settings
        c_position, c_rotation = self.errors(ee_pose12, s.orientation_axis_weights,
                                             s.position_axis_weights, s.norm == 'axis_angle')
        if s.norm in ('linear', 'axis_angle'):
            c_position, c_rotation = c_position.sqrt(), c_rotation.sqrt()
        return s.position_weight * c_position + s.orientation_weight * c_rotation

    def __call__(self, rollout) -> torch.Tensor:
        """Return the pose cost (K, H) of a Rollout's end-effector poses."""
        return self.pose_cost(rollout.kinematics.ee_pose12).view(*rollout.shape)
