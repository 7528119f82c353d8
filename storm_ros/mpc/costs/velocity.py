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

import torch


def velocity_cost(qd: torch.Tensor) -> torch.Tensor:
    """Return sum_j qd^2 (K, H) of velocities qd (K, H, n) rad/s."""
    return qd.square().sum(-1)
