"""Roll acceleration sequences out with semi-implicit Euler over the dt schedule."""

from dataclasses import dataclass

from storm_ros.mpc.schedule import time_to_end
from storm_ros.robot.model import KinematicsResult
import torch


@dataclass
class Rollout:
    """
    States of K rollouts over H steps, after each step (rad, rad/s, rad/s^2).

    q, qd, qdd: (K, H, n) (``integrate`` gives q and qd as views of batch-last
    (n, K, H) storage); dt: (H,) s; time_left (H,): from each step to the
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
    rollout and step. They run on the joints-first view (n, K, H), which
    leaves q and qd batch-last: the kinematics reads the joint rows (n, K H)
    without a transposing copy, and the sums over joints in the costs run over
    contiguous rows (measured, 200 x 30, one thread: integration 254 against
    413 us, joint limits compiled 155 against 344 us, velocity cost 21 against
    92 us, in a slow host state).
    """
    rows = qdd.permute(2, 0, 1)
    qd = qd0[:, None, None] + torch.cumsum(rows * dt, dim=2)
    q = q0[:, None, None] + torch.cumsum(qd * dt, dim=2)
    return Rollout(q.permute(1, 2, 0), qd.permute(1, 2, 0), qdd, dt, time_to_end(dt))
