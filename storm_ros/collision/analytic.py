"""
Analytic self-distance of the sphere model, batched in torch.

For every checked (non-ignored) link pair and every pair of their spheres a, b
the penetration is r_a + r_b - |c_a - c_b|; a configuration's value is the
largest over all of them (m, positive = penetrating). It labels the jointNERF
training data and is a self-collision cost of its own.

Speed on CPUs: the checked sphere pairs are covered by a few rectangular blocks
of contiguous sphere indices (derived from the sphere file, see
``sphere_pair_blocks``), so centres are sliced, never gathered, and every
operation runs over rows of the batch in the component-major (S, 3, B) layout
the kinematics produces. Batches are cut into chunks so that the temporaries
(pairs x chunk) stay in cache.
"""

import numpy as np
from storm_ros.collision.base import SelfCollisionModel
from storm_ros.robot.model import RobotModel, SphereModel
import torch

# Configurations per chunk. On the 2-core Xeon development machine, quiet:
# 17 ms for 15,000 configurations (unchunked 21 ms) and 91 ms for 100,000
# (unchunked 170 ms), the fastest of 1024..16384; under load 1024..4096 tie.
DEFAULT_CHUNK = 4096


def _index_ranges(indices: np.ndarray) -> tuple[tuple[int, int], ...]:
    """Split sorted indices into maximal runs [start, end)."""
    runs = []
    for index in indices.tolist():
        if runs and runs[-1][1] == index:
            runs[-1][1] = index + 1
        else:
            runs.append([index, index + 1])
    return tuple((start, end) for start, end in runs)


def sphere_pair_blocks(spheres: SphereModel) -> list[tuple[int, int, int, int]]:
    """
    Cover the checked sphere pairs with blocks of contiguous sphere indices.

    Return (r0, r1, c0, c1) for each block: every pair (i, j) with r0 <= i < r1
    and c0 <= j < c1 is checked, and every checked pair appears in exactly one
    block (as i < j).
    """
    first, second, _ = spheres.self_collision_sphere_pairs()
    count = len(spheres.link)
    checked = np.zeros((count, count), bool)
    checked[np.minimum(first, second), np.maximum(first, second)] = True
    partners = [_index_ranges(np.flatnonzero(row)) for row in checked]
    blocks, start = [], 0
    while start < count:
        end = start + 1
        while end < count and partners[end] == partners[start]:
            end += 1
        blocks += [(start, end, c0, c1) for c0, c1 in partners[start]]
        start = end
    return blocks


class SphereSelfDistance:
    """Largest checked sphere-pair penetration of component-major centres (S, 3, B)."""

    def __init__(self, spheres: SphereModel, device: str | torch.device = 'cpu',
                 dtype: torch.dtype = torch.float32, chunk: int = DEFAULT_CHUNK):
        radius = torch.as_tensor(spheres.radius, dtype=dtype, device=device)
        self.blocks = sphere_pair_blocks(spheres)
        self.sphere_count = len(spheres.link)
        self.chunk = int(chunk)
        self._radius_sum = torch.cat([(radius[r0:r1, None] + radius[None, c0:c1]).reshape(-1)
                                      for r0, r1, c0, c1 in self.blocks])[:, None]
        self._largest_block = max((r1 - r0) * (c1 - c0) for r0, r1, c0, c1 in self.blocks)

    @property
    def pair_count(self) -> int:
        """Return the number of checked sphere pairs."""
        return self._radius_sum.shape[0]

    def __call__(self, rows: torch.Tensor) -> torch.Tensor:
        """Return the largest penetration (B,) m of centres rows (S, 3, B) m."""
        if rows.dim() != 3 or rows.shape[:2] != (self.sphere_count, 3):
            raise ValueError(f'sphere centres must be ({self.sphere_count}, 3, B), '
                             f'got {tuple(rows.shape)}')
        batch = rows.shape[-1]
        out = torch.empty(batch, dtype=rows.dtype, device=rows.device)
        for start in range(0, batch, self.chunk):
            stop = min(start + self.chunk, batch)
            self._chunk(rows[..., start:stop], out[start:stop])
        return out

    def _chunk(self, rows: torch.Tensor, out: torch.Tensor) -> None:
        n = rows.shape[-1]
        squared = torch.empty(self.pair_count, n, dtype=rows.dtype, device=rows.device)
        scratch = torch.empty(self._largest_block, n, dtype=rows.dtype, device=rows.device)
        offset = 0
        for r0, r1, c0, c1 in self.blocks:
            size = (r1 - r0) * (c1 - c0)
            total = squared[offset:offset + size].view(r1 - r0, c1 - c0, n)
            step = scratch[:size].view(r1 - r0, c1 - c0, n)
            first, second = rows[r0:r1, None], rows[None, c0:c1]
            torch.sub(first[:, :, 0], second[:, :, 0], out=total).square_()
            for k in (1, 2):
                torch.sub(first[:, :, k], second[:, :, k], out=step)
                total.addcmul_(step, step)
            offset += size
        torch.sub(self._radius_sum, squared.sqrt_(), out=squared)
        torch.amax(squared, dim=0, out=out)


class AnalyticSelfCollision(SelfCollisionModel):
    """Self-collision from the sphere model: exact, needs the sphere centres (or computes them)."""

    kind = 'analytic'
    uses_sphere_centers = True

    def __init__(self, robot: RobotModel, device: str | torch.device = 'cpu',
                 dtype: torch.dtype = torch.float32, margin: float = 0.0,
                 chunk: int = DEFAULT_CHUNK):
        super().__init__(margin)
        self.kinematics = robot.kinematics(device, dtype)
        self.distance = SphereSelfDistance(robot.spheres, self.kinematics.device, dtype, chunk)

    def sphere_centers(self, q: torch.Tensor) -> torch.Tensor:
        """Return sphere centres (B, S, 3) m (a view of (S, 3, B) storage) of q (..., n) rad."""
        return self.kinematics(q.reshape(-1, q.shape[-1]), jacobian=False).sphere_centers

    def penetration(self, q: torch.Tensor,
                    sphere_centers: torch.Tensor | None = None) -> torch.Tensor:
        """
        Return the signed largest penetration d (...) m of q (..., n) rad.

        With sphere_centers (B, S, 3) m given (B = the product of q's leading
        dimensions) no kinematics runs; the batch-first view of (S, 3, B)
        storage that KinematicsResult holds is used without a copy.
        """
        centers = self.sphere_centers(q) if sphere_centers is None else sphere_centers
        count = self.distance.sphere_count
        if centers.shape[-2:] != (count, 3) or centers.numel() != 3 * count * q[..., 0].numel():
            raise ValueError(f'sphere_centers must be (B, {count}, 3) for q {tuple(q.shape)}, '
                             f'got {tuple(centers.shape)}')
        rows = centers.reshape(-1, count, 3).permute(1, 2, 0).contiguous()
        return self.distance(rows).view(q.shape[:-1])
