"""
Manipulability cost (paper Eq 4, continuous form).

    m = sqrt(det(J J^T)),  cost = max(0, 1 - m / k_m)

with J the (6, n) end-effector geometric Jacobian and k_m = 0.05 (Haviland &
Corke's value for the Panda). det(J J^T) is computed by Gaussian elimination on
the 6 x 6 symmetric positive semi-definite matrix with the batch as the last,
contiguous axis: on a CPU this is several times faster than batched 6 x 6
matrix products and torch.linalg.det. The Gram matrix is formed by elementwise
products over contiguous rows as well (measured, 6,000 Jacobians, one thread,
2-core AMD EPYC: 0.4 ms against 2.7 ms for the equivalent einsum, which runs
as 6,000 tiny batched matrix products). Compiled (CollisionSettings.compile_kernels),
inductor fuses the Gram matrix and the elimination into one loop: 0.53 against
1.35 ms at 6,000 Jacobians.
"""

from dataclasses import dataclass

from storm_ros.mpc.costs.term import CostTerm
from storm_ros.runtime import CompiledKernel, WARM_UP_BATCHES
from storm_ros.settings import setting
import torch


@dataclass(frozen=True)
class ManipulabilitySettings:
    """Weight and threshold of the manipulability cost (parameters cost.manipulability.*)."""

    weight: float = setting('alpha_m weight of the manipulability cost', 0.0, 1e6)
    threshold: float = setting('k_m: manipulability below which it is penalised', 0.0, 1.0)


def gram_determinant(jacobian_rows: torch.Tensor) -> torch.Tensor:
    """Return det(J J^T) (B,) of Jacobians stored rows-first (6, n, B)."""
    gram = (jacobian_rows[:, None] * jacobian_rows[None]).sum(2)
    det = gram[0, 0].clamp(min=0)
    while gram.shape[0] > 1:
        pivot = gram[0, 0].clamp(min=1e-12)
        factor = gram[1:, 0] / pivot
        gram = gram[1:, 1:] - factor[:, None] * gram[0, 1:][None]
        det = det * gram[0, 0].clamp(min=0)
    return det


def manipulability(jacobian_rows: torch.Tensor) -> torch.Tensor:
    """Return the manipulability sqrt(det(J J^T)) (B,) of Jacobians (6, n, B)."""
    return gram_determinant(jacobian_rows).clamp(min=0).sqrt()


def manipulability_cost(jacobian_rows: torch.Tensor, threshold: float,
                        kernel=manipulability) -> torch.Tensor:
    """Return max(0, 1 - m / k_m) (B,) for Jacobians (6, n, B), m by ``kernel``."""
    return torch.relu(1.0 - kernel(jacobian_rows) / threshold)


class ManipulabilityCost(CostTerm):
    """Eq 4 on the end-effector Jacobians of a rollout."""

    name = 'manipulability'
    Settings = ManipulabilitySettings
    needs_jacobian = True

    def __init__(self, settings: ManipulabilitySettings, kinematics):
        super().__init__(settings, kinematics)
        self._dof = kinematics.model.dof
        self._kernel = CompiledKernel(manipulability, False)

    def compile_kernel(self, logger=None) -> None:
        """Run ``manipulability`` through torch.compile (the threshold stays outside it)."""
        self._kernel = CompiledKernel(manipulability, True, logger)

    def warm_up(self) -> None:
        """Compile the kernel now (two batch sizes), if compiling."""
        if not self._kernel.compiled:
            return
        with torch.inference_mode():  # as the MPPI step runs: another grad mode would recompile
            for batch in WARM_UP_BATCHES:  # Jacobians laid out as the kinematics gives them
                self._kernel(torch.zeros(6, self._dof, batch, dtype=self.dtype,
                                         device=self.device))

    def __call__(self, rollout) -> torch.Tensor:
        """Return the weighted manipulability cost (K, H) of a Rollout (with Jacobians)."""
        s = self.settings
        rows = rollout.kinematics.jacobian.permute(1, 2, 0)
        cost = manipulability_cost(rows, s.threshold, self._kernel)
        return s.weight * cost.view(*rollout.shape)
