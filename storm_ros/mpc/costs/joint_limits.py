"""
Joint-limit cost (paper Eq 3) on positions and velocities, in units of the soft band.

Soft bounds shrink the range by k_jl of its width at both ends,
    lo' = lo + k_jl (hi - lo),  hi' = hi - k_jl (hi - lo),
and the cost is the 2-norm over the joints of the violation (zero inside),
the paper's ||theta - theta_hat||, for positions and for velocities (range
[-v_max, v_max]). Each joint's violation is measured in units of its band,
k_jl (hi - lo), so the cost is 1 with one joint at its hard limit, as the
self-collision term is 1 at contact: a weight means the same for every joint,
and the paper's weights give the paper's Table 4 (docs/results.md). The
squared violation in radians, this term before, cost a joint 0.1 rad into its
band 0.01 of the weight, and weight 1000 hardly kept joints out of the band.

The position cost starts ``back_off`` rad inside the soft limits (the band,
the unit, stays k_jl (hi - lo)). With the kink of Eq 3 on the soft limit, a
goal that pulls a joint outward leaves the mean plan resting on the kink, and
the sampling noise carries it a fraction of a mrad across (0.13 mrad for 0.1 s
at weight 500, docs/decisions.md): constraint tightening by more than that
keeps the arm inside the limits that the metrics count.
"""

from dataclasses import dataclass

from storm_ros.mpc.costs.term import CostTerm
from storm_ros.mpc.rollout import integrate
from storm_ros.settings import setting
import torch


@dataclass(frozen=True)
class JointLimitSettings:
    """Weight and soft band of the joint-limit cost (parameters cost.joint_limits.*)."""

    weight: float = setting('alpha_j weight of the joint-limit cost', 0.0, 1e6)
    margin: float = setting('k_jl: soft limits shrink the range by this share at each end '
                            '(the cost is 1 at the hard limit)', 0.01, 0.45)
    back_off: float = setting('rad: the position cost starts this far inside the soft limits '
                              '(constraint tightening against the plan overshooting them)',
                              0.0, 0.05)


def soft_bounds(lower, upper, margin: float):
    """Return the bounds (n,), (n,) shrunk by ``margin`` of the range (tensors or arrays)."""
    shrink = margin * (upper - lower)
    return lower + shrink, upper - shrink


def band_violation(x: torch.Tensor, lower: torch.Tensor, upper: torch.Tensor,
                   margin: float, back_off: float = 0.0) -> torch.Tensor:
    """
    Return the 2-norm over j of (x (..., n) outside the soft bounds / band_j) as (...).

    The bounds are the soft bounds tightened by ``back_off`` (units of x); the
    band stays k_jl (hi - lo).
    """
    soft_lower, soft_upper = soft_bounds(lower, upper, margin)
    middle, half_width = (soft_lower + soft_upper) / 2, (soft_upper - soft_lower) / 2 - back_off
    outside = ((x - middle).abs() - half_width).clamp(min=0.0)  # distance beyond a bound
    return (outside / (margin * (upper - lower))).square().sum(-1).sqrt()


def joint_limit_cost(q: torch.Tensor, qd: torch.Tensor, lower: torch.Tensor, upper: torch.Tensor,
                     velocity: torch.Tensor, margin: float, back_off: float = 0.0) -> torch.Tensor:
    """
    Return the joint-limit cost (K, H) of q (rad), qd (rad/s) (K, H, n).

    lower, upper (n,) rad and velocity (n,) rad/s are the hard limits; margin
    is k_jl (> 0); back_off (rad) tightens the position bounds only. Without
    in-place operations, so that torch.compile fuses it into one pass.
    """
    return (band_violation(q, lower, upper, margin, back_off)
            + band_violation(qd, -velocity, velocity, margin))


class JointLimitCost(CostTerm):
    """Eq 3 at the robot's position and velocity limits."""

    name = 'joint_limits'
    Settings = JointLimitSettings
    kernel_function = staticmethod(joint_limit_cost)

    def __init__(self, settings: JointLimitSettings, kinematics):
        super().__init__(settings, kinematics)
        limits, tensor = kinematics.model.limits, kinematics.chain.tensor
        self._lower, self._upper = tensor(limits.lower), tensor(limits.upper)
        self._velocity = tensor(limits.velocity)

    def warm_up_inputs(self, batch: int) -> tuple:
        """Return the kernel's arguments for ``batch`` rollouts of 2 steps."""
        # From integrate itself: compiled code guards on its batch-last layout.
        zero = torch.zeros(len(self._lower), dtype=self.dtype, device=self.device)
        rollout = integrate(zero, zero, zero.expand(batch, 2, -1), zero[:2])
        s = self.settings
        return (rollout.q, rollout.qd, self._lower, self._upper, self._velocity, s.margin,
                s.back_off)

    def __call__(self, rollout) -> torch.Tensor:
        """Return the weighted joint-limit cost (K, H) of a Rollout."""
        s = self.settings
        return s.weight * self.kernel(rollout.q, rollout.qd, self._lower, self._upper,
                                      self._velocity, s.margin, s.back_off)
