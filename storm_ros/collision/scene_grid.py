"""
Scene collision (paper Eq 6) from the filtered point cloud, via a distance grid.

The scene cloud (base frame) is voxelised into an occupancy grid; a Euclidean
distance transform gives, at every voxel centre, the distance (m) to the
nearest occupied voxel centre. A robot sphere (centre c, radius r) collides
when grid(c) < r + margin. The paper's cost is binary (1 if any sphere of the
configuration collides); the continuous variant sums the penetrations
r + margin - grid(c) > 0 (m), which gives the sampler a slope to follow.

Queries read the nearest voxel (error <= resolution * sqrt(3) / 2, include it
in the margin) or interpolate trilinearly (continuous, about 4x the cost;
``scripts/bench scene`` measures both).
"""

from dataclasses import dataclass

import numpy as np
from scipy import ndimage
import torch

FAR = 10.0
"""Distance (m) reported outside the grid and for an empty scene."""


@dataclass(frozen=True)
class DistanceGrid:
    """
    Distances (nx, ny, nz) float32 (m) at voxel centres lower + (i + 0.5) * resolution.

    lower (3,) m is the grid's minimum corner in panda_link0; occupied counts
    the voxels that hold at least one point.
    """

    distances: np.ndarray
    lower: np.ndarray
    resolution: float
    occupied: int

    @classmethod
    def from_points(cls, points: np.ndarray, lower, upper, resolution: float) -> 'DistanceGrid':
        """Build from points (N, 3) m; points outside [lower, upper) are ignored."""
        lower = np.asarray(lower, float)
        upper = np.asarray(upper, float)
        if resolution <= 0 or np.any(upper <= lower):
            raise ValueError('grid needs resolution > 0 and upper > lower on every axis')
        shape = np.ceil((upper - lower) / resolution).astype(int)
        index = np.floor((np.asarray(points, float).reshape(-1, 3) - lower) / resolution)
        index = index[np.all((index >= 0) & (index < shape), axis=1)].astype(int)
        free = np.ones(shape, dtype=bool)
        free[index[:, 0], index[:, 1], index[:, 2]] = False
        occupied = int(free.size - free.sum())
        if occupied == 0:
            distances = np.full(shape, FAR, np.float32)
        else:
            distances = (ndimage.distance_transform_edt(free) * resolution).astype(np.float32)
        return cls(distances, lower, float(resolution), occupied)


class SceneCollisionCost:
    """
    The scene-collision cost term of the MPPI cost stack.

    ``__call__(rollout)`` reads rollout.kinematics.sphere_centers (B, S, 3) and
    returns (K, H). Spheres of ``ignored_links`` (the fixed base, which stands
    on the table) are not checked.
    """

    def __init__(self, kinematics, margin: float, mode: str = 'binary',
                 interpolation: str = 'nearest', ignored_links=('panda_link0',)):
        spheres = kinematics.model.spheres
        keep = [i for i, link in enumerate(spheres.link) if link not in ignored_links]
        self.device, self.dtype = kinematics.device, kinematics.dtype
        self._index = torch.as_tensor(keep, device=self.device)
        self._radius = kinematics.sphere_radius[self._index]
        self.margin = margin
        self.mode = mode
        self.interpolation = interpolation
        self.grid = None

    def set_grid(self, grid: DistanceGrid) -> None:
        """Use a new distance grid (e.g. after a new scene cloud)."""
        self.grid = grid
        self._distances = torch.as_tensor(grid.distances, device=self.device, dtype=self.dtype)
        self._lower = torch.as_tensor(grid.lower, device=self.device, dtype=self.dtype)
        self._shape = torch.as_tensor(grid.distances.shape, device=self.device)

    def distance(self, centers: torch.Tensor) -> torch.Tensor:
        """Look up the grid at sphere centres (B, S', 3) m; return distances (B, S') m."""
        if self.grid is None:
            return torch.full(centers.shape[:-1], FAR, dtype=self.dtype, device=self.device)
        cell = (centers - self._lower) / self.grid.resolution - 0.5
        if self.interpolation == 'nearest':
            return self._lookup(cell.round().long())
        base = cell.floor()
        frac = cell - base
        base = base.long()
        total = 0.0
        for corner in range(8):
            offset = torch.tensor([(corner >> 2) & 1, (corner >> 1) & 1, corner & 1],
                                  device=self.device)
            weight = torch.where(offset.bool(), frac, 1.0 - frac).prod(-1)
            total = total + weight * self._lookup(base + offset)
        return total

    def _lookup(self, index: torch.Tensor) -> torch.Tensor:
        shape = self._shape
        inside = ((index >= 0) & (index < shape)).all(-1)
        index = torch.minimum(index.clamp(min=0), shape - 1)
        flat = (index[..., 0] * shape[1] + index[..., 1]) * shape[2] + index[..., 2]
        values = self._distances.view(-1)[flat]
        return torch.where(inside, values, torch.full_like(values, FAR))

    def penetration(self, centers: torch.Tensor) -> torch.Tensor:
        """Return r + margin - distance (B, S') per checked sphere, m (> 0: collision)."""
        return self._radius + self.margin - self.distance(centers[:, self._index])

    def __call__(self, rollout) -> torch.Tensor:
        """Return the scene-collision cost (K, H) of a rollout."""
        k, h = rollout.shape
        depth = self.penetration(rollout.kinematics.sphere_centers)
        if self.mode == 'binary':
            cost = (depth > 0).any(-1).to(self.dtype)
        else:
            cost = torch.relu(depth).sum(-1)
        return cost.view(k, h)
