"""
Manipulability cost (paper Eq 4, continuous form).

    m = sqrt(det(J J^T)),  cost = max(0, 1 - m / k_m)

with J the (6, n) end-effector geometric Jacobian and k_m = 0.05 (Haviland &
Corke's value for the Panda). det(J J^T) is computed by Gaussian elimination on
the upper triangle of the 6 x 6 symmetric positive semi-definite matrix, each
entry a (B,) row over the batch: every operation is elementwise per
configuration, several times faster on a CPU than batched 6 x 6 matrix
products or torch.linalg.det. The planner runs the Jacobian and the
elimination as one compiled kernel, which never stores the Jacobians
(measured, one thread, 2-core AMD EPYC, 6,000 configurations: 0.22 ms against
0.69 ms for the eager Jacobian and elimination; about 0.7 s more at planner
start-up with the inductor cache on disk, docs/compute.md).
"""

from dataclasses import dataclass

from storm_ros.mpc.costs.term import CostTerm
from storm_ros.robot.kinematics import jacobian_rows
from storm_ros.settings import setting
import torch


@dataclass(frozen=True)
class ManipulabilitySettings:
    """Weight and threshold of the manipulability cost (parameters cost.manipulability.*)."""

    weight: float = setting('alpha_m weight of the manipulability cost', 0.0, 1e6)
    threshold: float = setting('k_m: manipulability below which it is penalised', 0.0, 1.0)


def gram_determinant(jacobian_rows: torch.Tensor) -> torch.Tensor:
    """Return det(J J^T) (B,) of Jacobians stored rows-first (m, n, B)."""
    m = jacobian_rows.shape[0]
    gram = {(a, b): (jacobian_rows[a] * jacobian_rows[b]).sum(0)  # upper triangle, (B,)
            for a in range(m) for b in range(a, m)}
    det = gram[0, 0].clamp(min=0)
    for s in range(m - 1):  # the Schur complement of pivot s
        inverse = 1.0 / gram[s, s].clamp(min=1e-12)
        for i in range(s + 1, m):
            factor = gram[s, i] * inverse
            for j in range(i, m):
                gram[i, j] = gram[i, j] - factor * gram[s, j]
        det = det * gram[s + 1, s + 1].clamp(min=0)
    return det


def manipulability(jacobian_rows: torch.Tensor) -> torch.Tensor:
    """Return the manipulability sqrt(det(J J^T)) (B,) of Jacobians (6, n, B)."""
    return gram_determinant(jacobian_rows).clamp(min=0).sqrt()


def manipulability_cost(m: torch.Tensor, threshold: float) -> torch.Tensor:
    """Return max(0, 1 - m / k_m) (...) of manipulabilities m (...), threshold k_m."""
    return torch.relu(1.0 - m / threshold)


def point_manipulability(axis: torch.Tensor, joint_origin: torch.Tensor, point: torch.Tensor,
                         turning: torch.Tensor, sliding: torch.Tensor) -> torch.Tensor:
    """Return the manipulability (B,) at a point; the arguments of kinematics.jacobian_rows."""
    return manipulability(jacobian_rows(axis, joint_origin, point, turning, sliding))


class ManipulabilityCost(CostTerm):
    """Eq 4 at the end effector of every step of a rollout."""

    name = 'manipulability'
    Settings = ManipulabilitySettings
    kernel_function = staticmethod(point_manipulability)

    def __init__(self, settings: ManipulabilitySettings, kinematics):
        super().__init__(settings, kinematics)
        self._kinematics = kinematics
        self._turning, self._sliding = kinematics.ee_turning, kinematics.ee_sliding

    def warm_up_inputs(self, batch: int) -> tuple:
        """Return the kernel's arguments for ``batch`` configurations (see ``__call__``)."""
        # From the kinematics itself: compiled code guards on the views' strides.
        q = torch.zeros(batch, len(self._turning), dtype=self.dtype, device=self.device)
        return self._arguments(self._kinematics(q, jacobian=False, spheres=False))

    def _arguments(self, result) -> tuple:
        """Return the kernel's arguments for a KinematicsResult."""
        ee_rows = result.ee_pose12.t()  # (12, B) storage
        return (result.frames.axis, result.frames.joint_origin, ee_rows[9:], self._turning,
                self._sliding)

    def __call__(self, rollout) -> torch.Tensor:
        """Return the weighted manipulability cost (K, H) of a Rollout."""
        s = self.settings
        m = self.kernel(*self._arguments(rollout.kinematics))
        return s.weight * manipulability_cost(m, s.threshold).view(*rollout.shape)
