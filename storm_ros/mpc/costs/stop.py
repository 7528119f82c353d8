"""
Stop cost (paper Eq 2): be able to stop before the end of the horizon.

    qd_max,t = qdd_max * sum_{k >= t} dt_k     (S_u(1) qdd_max dt)
    cost_t   = sum_j max(0, |qd_t,j| - qd_max,t,j)^2

The seed prints the inequality inverted; the text ("any state that exceeds this
velocity is penalized") is the intent implemented here.
"""

from dataclasses import dataclass

from storm_ros.mpc.costs.term import CostTerm
from storm_ros.settings import setting
import torch


@dataclass(frozen=True)
class StopSettings:
    """Weight of the stop cost and the deceleration it assumes (parameters cost.stop.*)."""

    weight: float = setting('alpha_s weight of the stop cost', 0.0, 1e6)
    acceleration_fraction: float = setting('fraction of the acceleration limits assumed '
                                           'for stopping', 0.01, 1.0)


def stop_cost(qd: torch.Tensor, time_left: torch.Tensor,
              max_acceleration: torch.Tensor) -> torch.Tensor:
    """
    Return the stop cost (K, H) of velocities qd (K, H, n).

    time_left (H,): time from each step to the end of the horizon, s
    (schedule.time_to_end); max_acceleration (n,) rad/s^2.
    """
    limit = time_left[:, None] * max_acceleration[None, :]
    return torch.relu(qd.abs() - limit).square().sum(-1)


class StopCost(CostTerm):
    """Eq 2 at the robot's acceleration limits."""

    name = 'stop'
    Settings = StopSettings

    def __init__(self, settings: StopSettings, kinematics):
        super().__init__(settings, kinematics)
        self._acceleration = kinematics.chain.tensor(kinematics.model.limits.acceleration)

    def __call__(self, rollout) -> torch.Tensor:
        """Return the weighted stop cost (K, H) of a Rollout."""
        s = self.settings
        return s.weight * stop_cost(rollout.qd, rollout.time_left,
                                    s.acceleration_fraction * self._acceleration)
