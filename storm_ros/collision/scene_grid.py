"""
The scene's distance grid, built from the filtered point cloud (for paper Eq 6).

The scene cloud (base frame) is voxelised into an occupancy grid; a Euclidean
distance transform gives, at every voxel centre, the distance (m) to the
nearest occupied voxel centre. The scene-collision term
(storm_ros.mpc.costs.scene_collision) reads it at the robot's sphere centres.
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


def nearest_voxel_distance(rows: torch.Tensor, origin: torch.Tensor, resolution: float,
                           last: torch.Tensor, stride: torch.Tensor,
                           distances: torch.Tensor) -> torch.Tensor:
    """
    Return the distance (S, B) m stored at the voxel nearest each centre.

    rows: centres (S, 3, B) m, component-major as the kinematics produces
    them, so every operation runs over contiguous rows (measured, 2,400
    configurations x 58 spheres, one thread: 0.9 ms against 1.5 ms through the
    batch-first view); origin, last, stride (1, 3, 1): the padded grid's
    first voxel centre (m), last index and flat strides; distances: the
    padded grid, flat. Without in-place operations, so that torch.compile
    fuses them (runtime.CompiledKernel).
    """
    cell = torch.minimum(((rows - origin) / resolution).round().clamp(min=0.0), last)
    return distances.take((cell * stride).sum(1).long())
