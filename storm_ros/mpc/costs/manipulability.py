"""
Manipulability cost (paper Eq 4, continuous form).

    m = sqrt(det(J J^T)),  cost = max(0, 1 - m / k_m)

with J the (6, n) end-effector geometric Jacobian and k_m = 0.05 (Haviland &
Corke's value for the Panda). det(J J^T) is computed by Gaussian elimination on
the upper triangle of the 6 x 6 symmetric positive semi-definite matrix, with
the batch as the last, contiguous axis: on a CPU this is several times faster
than batched 6 x 6 matrix products and torch.linalg.det. The Gram matrix is
formed by elementwise products over contiguous rows as well, one row of the
upper triangle at a time (measured, one thread, 2-core AMD EPYC: 0.47 / 1.18 ms
at 6,000 / 15,000 Jacobians, against 0.77 / 2.78 ms for the full matrix at
once and 2.7 ms at 6,000 for an einsum, which runs as tiny batched matrix
products; as fast as the same code through torch.compile, 0.53 / 1.37 ms,
which would add 3 s to every planner start).
"""

from dataclasses import dataclass

from storm_ros.mpc.costs.term import CostTerm
from storm_ros.settings import setting
import torch


@dataclass(frozen=True)
class ManipulabilitySettings:
    """Weight and threshold of the manipulability cost (parameters cost.manipulability.*)."""

    weight: float = setting('alpha_m weight of the manipulability cost', 0.0, 1e6)
    threshold: float = setting('k_m: manipulability below which it is penalised', 0.0, 1.0)


def gram_determinant(jacobian_rows: torch.Tensor) -> torch.Tensor:
    """Return det(J J^T) (B,) of Jacobians stored rows-first (m, n, B)."""
    m, batch = jacobian_rows.shape[0], jacobian_rows.shape[-1]
    gram = torch.empty(m, m, batch, dtype=jacobian_rows.dtype, device=jacobian_rows.device)
    for a in range(m):  # gram[a, b] for b >= a: the matrix is symmetric
        torch.sum(jacobian_rows[a:a + 1] * jacobian_rows[a:], 1, out=gram[a, a:])
    det = gram[0, 0].clamp(min=0)
    for s in range(m - 1):  # the Schur complement of pivot s, upper triangle in place
        factor = gram[s, s + 1:] / gram[s, s].clamp(min=1e-12)
        for i in range(s + 1, m):
            gram[i, i:].addcmul_(gram[s, i:], factor[i - s - 1], value=-1.0)
        det = det * gram[s + 1, s + 1].clamp(min=0)
    return det


def manipulability(jacobian_rows: torch.Tensor) -> torch.Tensor:
    """Return the manipulability sqrt(det(J J^T)) (B,) of Jacobians (6, n, B)."""
    return gram_determinant(jacobian_rows).clamp(min=0).sqrt()


def manipulability_cost(jacobian_rows: torch.Tensor, threshold: float) -> torch.Tensor:
    """Return max(0, 1 - m / k_m) (B,) for Jacobians (6, n, B)."""
    return torch.relu(1.0 - manipulability(jacobian_rows) / threshold)


class ManipulabilityCost(CostTerm):
    """Eq 4 on the end-effector Jacobians of a rollout."""

    name = 'manipulability'
    Settings = ManipulabilitySettings
    needs_jacobian = True

    def __call__(self, rollout) -> torch.Tensor:
        """Return the weighted manipulability cost (K, H) of a Rollout (with Jacobians)."""
        s = self.settings
        rows = rollout.kinematics.jacobian.permute(1, 2, 0)
        return s.weight * manipulability_cost(rows, s.threshold).view(*rollout.shape)
