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

import numpy as np
import torch


class PoseCost:
    """Eq 1 on end-effector poses (B, 12) = [row-major R, p], base frame."""

    def __init__(self, device, dtype):
        self.device, self.dtype = device, dtype
        self.goal_rotation = None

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

    def __call__(self, ee_pose12: torch.Tensor, settings) -> torch.Tensor:
        """
        Return the pose cost (B,) of end-effector poses (B, 12).

        settings: an MPPISettings, read for alpha_p (pose_position_weight,
        pose_orientation_weight), alpha2 (position_axis_weights), alpha1
        (orientation_axis_weights) and the norm (pose_norm).
        """
        s = settings
        c_position, c_rotation = self.errors(ee_pose12, s.orientation_axis_weights,
                                             s.position_axis_weights, s.pose_norm == 'axis_angle')
        if s.pose_norm in ('linear', 'axis_angle'):
            c_position, c_rotation = c_position.sqrt(), c_rotation.sqrt()
        return s.pose_position_weight * c_position + s.pose_orientation_weight * c_rotation
