"""
Joint-limit cost (paper Eq 3) on positions and velocities.

Soft bounds shrink the range by k_jl of its width at both ends,
    lo' = lo + k_jl (hi - lo),  hi' = hi - k_jl (hi - lo),
and the cost is the squared violation summed over joints (zero inside), for
positions and for velocities (range [-v_max, v_max]).
"""

import torch


def soft_bounds(lower, upper, margin: float):
    """Return the bounds (n,), (n,) shrunk by ``margin`` of the range (tensors or arrays)."""
    shrink = margin * (upper - lower)
    return lower + shrink, upper - shrink


def bound_violation(x: torch.Tensor, lower: torch.Tensor, upper: torch.Tensor) -> torch.Tensor:
    """Return sum_j (squared distance outside [lower, upper]) of x (..., n) as (...)."""
    return (torch.relu(lower - x) + torch.relu(x - upper)).square().sum(-1)


def joint_limit_cost(q: torch.Tensor, qd: torch.Tensor, position_bounds,
                     velocity_bounds) -> torch.Tensor:
    """Return the joint-limit cost (K, H) of q, qd (K, H, n) against soft bounds."""
    return bound_violation(q, *position_bounds) + bound_violation(qd, *velocity_bounds)
