"""
Stop cost (paper Eq 2): be able to stop before the end of the horizon.

    qd_max,t = qdd_max * sum_{k >= t} dt_k     (S_u(1) qdd_max dt)
    cost_t   = sum_j max(0, |qd_t,j| - qd_max,t,j)^2

The seed prints the inequality inverted; the text ("any state that exceeds this
velocity is penalized") is the intent implemented here.
"""

import torch


def stop_cost(qd: torch.Tensor, time_left: torch.Tensor,
              max_acceleration: torch.Tensor) -> torch.Tensor:
    """
    Return the stop cost (K, H) of velocities qd (K, H, n).

    time_left (H,): time from each step to the end of the horizon, s
    (schedule.time_to_end); max_acceleration (n,) rad/s^2.
    """
    limit = time_left[:, None] * max_acceleration[None, :]
    return torch.relu(qd.abs() - limit).square().sum(-1)
