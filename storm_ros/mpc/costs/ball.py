"""
Ball-balancing cost (paper section 4.1): the ball rolled out on the hand-held tray.

The paper's kinematic model: the ball rolls on the tray plane under gravity
projected onto it, without friction and without losing contact. With R_t the
tray frame (in panda_link0) at rollout step t, R_t = R_ee,t R_mount (R_ee,t
from the arm rollout's end-effector poses, R_mount the tray in the end-effector
frame), g = (0, 0, -g) in panda_link0, and the ball's position x_0 and
velocity v_0 (2,) in the tray plane at the plan's start:

    a_t = [R_t^T g]_xy = -g [R_t]_{z, xy}            (row z of R_t, entries x, y)
    v_t = v_{t-1} + a_t dt_t,   x_t = x_{t-1} + v_t dt_t     (semi-implicit Euler, as the arm)

The tray's own acceleration is left out, as in the paper. Cost terms (K, H):

    c_ball = ||x_t||                          ball distance from the tray centre (m)
    c_tilt = max(0, theta_t - theta_max)      tray tilt past the limit (rad),
             cos theta_t = [R_t]_zz           (angle of the tray normal from vertical)
"""

from dataclasses import dataclass

import numpy as np
from storm_ros.mpc.costs.term import CostTerm
from storm_ros.settings import setting
from storm_ros.world.scene import Tray
import torch

GRAVITY = 9.81
"""Magnitude of gravity (m/s^2), along -z of panda_link0 (MuJoCo's default too)."""


@dataclass(frozen=True)
class TrayTiltSettings:
    """Tilt limit and weight of the tray-tilt cost (parameters cost.tray_tilt.*)."""

    weight: float = setting('balance: weight of the tray tilt past the limit (per rad)',
                            0.0, 1e7)
    limit: float = setting('balance: tray tilt (angle of its normal from vertical) beyond '
                           'which the tilt cost applies (rad)', 0.001, 1.5)


@dataclass(frozen=True)
class BallSettings:
    """Weight of the ball cost and the age of a usable estimate (parameters cost.ball.*)."""

    weight: float = setting('balance: weight of the predicted ball distance from the tray '
                            'centre (per m)', 0.0, 1e6)
    timeout: float = setting('balance: a ball estimate older than this pauses the ball cost '
                             '(s)', 0.001, 10.0)


class TrayTerm(CostTerm):
    """A balance-task term on the hand-held tray; inactive until ``set_tray``."""

    tasks = ('balance',)

    def __init__(self, settings, kinematics):
        super().__init__(settings, kinematics)
        self.tray = None

    def set_tray(self, tray: Tray) -> None:
        """Use the tray held by the hand (its mount in the end-effector frame)."""
        self.tray = tray
        self._mount = torch.as_tensor(tray.rotation, dtype=self.dtype, device=self.device)

    @property
    def active(self) -> bool:
        """Whether a tray is set and the weight is > 0."""
        return self.tray is not None and self.settings.weight > 0

    def tray_normal_row(self, ee_pose12: torch.Tensor) -> torch.Tensor:
        """Return row z of the tray rotation (B, 3) for end-effector poses (B, 12)."""
        return ee_pose12[:, 6:9] @ self._mount


class TrayTiltCost(TrayTerm):
    """c_tilt: the tray's tilt beyond its limit."""

    name = 'tray_tilt'
    Settings = TrayTiltSettings

    def tilt_excess(self, ee_pose12: torch.Tensor) -> torch.Tensor:
        """Return c_tilt (B,): tray tilt beyond the limit (rad) for poses (B, 12)."""
        cosine = self.tray_normal_row(ee_pose12)[:, 2].clamp(-1.0, 1.0)
        return (torch.arccos(cosine) - self.settings.limit).clamp(min=0.0)

    def __call__(self, rollout) -> torch.Tensor:
        """Return the weighted tilt cost (K, H) of a Rollout."""
        tilt = self.tilt_excess(rollout.kinematics.ee_pose12)
        return self.settings.weight * tilt.view(*rollout.shape)


class BallCost(TrayTerm):
    """c_ball: the rolled-out ball's distance from the tray centre; needs a ball state."""

    name = 'ball'
    Settings = BallSettings

    def __init__(self, settings: BallSettings, kinematics):
        super().__init__(settings, kinematics)
        self.position = None
        self.velocity = None

    @property
    def active(self) -> bool:
        """Whether a tray and a ball state are set and the weight is > 0."""
        return super().active and self.position is not None

    def set_state(self, position, velocity) -> None:
        """Set the ball's start: position (2,) m and velocity (2,) m/s in the tray plane."""
        self.position = torch.as_tensor(np.asarray(position, float)[:2], dtype=self.dtype,
                                        device=self.device)
        self.velocity = torch.as_tensor(np.asarray(velocity, float)[:2], dtype=self.dtype,
                                        device=self.device)

    def clear(self) -> None:
        """Forget the ball state."""
        self.position = self.velocity = None

    def ball_rollout(self, ee_pose12: torch.Tensor, dt: torch.Tensor) -> torch.Tensor:
        """
        Return the ball positions x_t (K, H, 2) m in the tray plane after each step.

        ee_pose12 (K * H, 12): end-effector poses, row k * H + h; dt (H,) s.
        """
        h = dt.shape[0]
        acceleration = -GRAVITY * self.tray_normal_row(ee_pose12)[:, :2].view(-1, h, 2)
        dt_column = dt[None, :, None]
        velocity = self.velocity + torch.cumsum(acceleration * dt_column, dim=1)
        return self.position + torch.cumsum(velocity * dt_column, dim=1)

    def distance(self, ee_pose12: torch.Tensor, dt: torch.Tensor) -> torch.Tensor:
        """Return c_ball (K, H): the rolled-out ball's distance from the tray centre (m)."""
        return torch.linalg.vector_norm(self.ball_rollout(ee_pose12, dt), dim=-1)

    def __call__(self, rollout) -> torch.Tensor:
        """Return the weighted ball cost (K, H) of a Rollout."""
        return self.settings.weight * self.distance(rollout.kinematics.ee_pose12, rollout.dt)
