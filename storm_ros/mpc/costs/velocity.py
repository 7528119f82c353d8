"""
Joint-velocity damping (an addition to paper Eq 7, weight 0 reproduces it).

    cost_t = sum_j qd_t,j^2

Paper Eq 7 has no term that prefers a 7-DoF arm at rest once the end effector
is at its goal, so sampled null-space motion is never damped and the arm drifts
along its self-motion manifold (measured in the kinematic harness: 0.2-0.7
rad/s at the goal, into the joint limits). A small weight stops that drift and
adds no steady-state bias: at the goal, zero velocity is also the optimum of
the other terms.
"""

from dataclasses import dataclass

from storm_ros.mpc.costs.term import CostTerm
from storm_ros.settings import setting
import torch


@dataclass(frozen=True)
class VelocitySettings:
    """Weight of the joint-velocity damping (parameters cost.velocity.*)."""

    weight: float = setting('alpha_v weight of the joint-velocity damping (not in paper '
                            'Eq 7; 0 reproduces it)', 0.0, 1e6)


class VelocityCost(CostTerm):
    """sum_j qd_j^2 at every step."""

    name = 'velocity'
    Settings = VelocitySettings

    def __call__(self, rollout) -> torch.Tensor:
        """Return the weighted cost sum_j qd^2 (K, H) of a Rollout's velocities (rad/s)."""
        return self.settings.weight * rollout.qd.square().sum(-1)
