"""Roll acceleration sequences out with semi-implicit Euler over the dt schedule."""

from dataclasses import dataclass

from storm_ros.mpc.schedule import time_to_end
from storm_ros.robot.model import KinematicsResult
import torch


@dataclass
class Rollout:
    """
    States of K rollouts over H steps, after each step (rad, rad/s, rad/s^2).

    q, qd, qdd: (K, H, n); dt: (H,) s; time_left (H,): from each step to the
    end of the horizon, s; kinematics of the K*H configurations (row k*H + h),
    or None when no cost term needs it.
    """

    q: torch.Tensor
    qd: torch.Tensor
    qdd: torch.Tensor
    dt: torch.Tensor
    time_left: torch.Tensor
    kinematics: KinematicsResult | None = None

    @property
    def shape(self) -> tuple[int, int]:
        """(K, H)."""
        return self.q.shape[0], self.q.shape[1]


def integrate(q0: torch.Tensor, qd0: torch.Tensor, qdd: torch.Tensor,
              dt: torch.Tensor) -> Rollout:
    """
    Integrate accelerations qdd (K, H, n) from q0, qd0 (n,) with qd' = qd + u dt, q' = q + qd' dt.

    Both updates are cumulative sums over the horizon, so one call covers every
    rollout and step.
    """
    dt_column = dt[None, :, None]
    qd = qd0 + torch.cumsum(qdd * dt_column, dim=1)
    q = q0 + torch.cumsum(qd * dt_column, dim=1)
    return Rollout(q, qd, qdd, dt, time_to_end(dt))
