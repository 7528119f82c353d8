"""
Scene-collision term (paper Eq 6): robot spheres against the scene's distance grid.

A robot sphere (centre c, radius r) collides when grid(c) < r + margin
(storm_ros.collision.scene_grid.DistanceGrid). The paper's cost is binary (1 if
any sphere of the configuration collides); the continuous variant sums the
penetrations r + margin - grid(c) > 0 (m), which gives the sampler a slope to
follow.

Queries read the nearest voxel (error <= resolution * sqrt(3) / 2, include it
in the margin) or interpolate trilinearly (continuous, about 4x the cost;
``scripts/bench scene`` measures both).
"""

from dataclasses import dataclass

import numpy as np
from storm_ros.collision.scene_grid import DistanceGrid, FAR, nearest_voxel_distance
from storm_ros.mpc.costs.collision_steps import sphere_reach
from storm_ros.mpc.costs.term import CostTerm
from storm_ros.settings import setting
import torch

IGNORED_LINKS = ('panda_link0',)
"""Links whose spheres are not checked: the fixed base stands on the table."""


@dataclass(frozen=True)
class SceneCollisionSettings:
    """Weight, form and margin of the scene-collision cost (parameters cost.scene_collision.*)."""

    weight: float = setting('alpha_c weight of the scene-collision cost', 0.0, 1e7)
    mode: str = setting('binary (paper), continuous penetration, or off',
                        choices=('binary', 'continuous', 'off'))
    margin: float = setting('the cost starts this far before contact (m)', 0.0, 0.2)
    interpolation: str = setting('distance-grid lookup', choices=('nearest', 'trilinear'))


class SceneCollisionCost(CostTerm):
    """
    The scene-collision cost term of the MPPI cost stack; inactive until a grid is set.

    ``__call__(checked)`` reads the sphere centres (B, S, 3) of the checked
    steps of a rollout and their swept margins and returns (K, C). Spheres of
    ``ignored_links`` are not checked.
    """

    name = 'scene_collision'
    Settings = SceneCollisionSettings
    checks_steps = True
    kernel_function = staticmethod(nearest_voxel_distance)

    def __init__(self, settings: SceneCollisionSettings, kinematics,
                 ignored_links=IGNORED_LINKS):
        super().__init__(settings, kinematics)
        ignored = [link in ignored_links for link in kinematics.model.spheres.link]
        # An ignored sphere gets radius -FAR: it never penetrates, and no gather
        # of the checked spheres is needed per query.
        self._radius = torch.where(torch.as_tensor(ignored, device=self.device),
                                   -FAR, kinematics.sphere_radius)
        self._anchors, reach = sphere_reach(kinematics)
        # How far from its anchor (m) a sphere's surface can get; an ignored one reaches nothing.
        self._reach = np.where(ignored, -np.inf, reach + kinematics.model.spheres.radius)
        self._slack = np.full(len(reach), -np.inf)  # m per sphere (set_grid); no grid yet
        self.grid = None

    @property
    def active(self) -> bool:
        """Whether a grid is set, the mode is not off and the weight is > 0."""
        s = self.settings
        return self.grid is not None and s.mode != 'off' and s.weight > 0

    def warm_up_inputs(self, batch: int) -> tuple:
        """Return the nearest lookup's arguments for ``batch`` configurations."""
        # Like set_grid's: three distinct columns (compiled code guards on aliasing), a
        # grid size unlike the batches (equal sizes would be assumed equal ever after),
        # not inference tensors; centres laid out as the kinematics gives them.
        with torch.inference_mode(False):
            origin, last, stride = (torch.zeros(1, 3, 1, dtype=self.dtype, device=self.device)
                                    for _ in range(3))
            distances = torch.full((216,), FAR, dtype=self.dtype, device=self.device)
        rows = torch.zeros(len(self._radius), 3, batch, dtype=self.dtype, device=self.device)
        return rows, origin, 0.1, last, stride, distances

    def set_grid(self, grid: DistanceGrid) -> None:
        """Use a new distance grid (e.g. after a new scene cloud)."""
        self.grid = grid
        # One layer of FAR around the grid: clamping an index into the padded
        # grid then reads FAR for every query outside, with no separate test.
        padded = np.pad(grid.distances, 1, constant_values=FAR)
        nx, ny, nz = padded.shape
        self._distances = torch.as_tensor(padded.ravel(), device=self.device, dtype=self.dtype)
        self._last_index = torch.as_tensor([nx - 1, ny - 1, nz - 1], device=self.device,
                                           dtype=self.dtype)
        self._strides = (ny * nz, nz, 1)
        self._origin = torch.as_tensor(grid.lower - 1.5 * grid.resolution, device=self.device,
                                       dtype=self.dtype)
        # The same per axis as (1, 3, 1) columns, for centres held component-major (S, 3, B).
        self._origin_column = self._origin.view(1, 3, 1)
        self._last_column = self._last_index.view(1, 3, 1)
        self._stride_column = torch.as_tensor(self._strides, device=self.device,
                                              dtype=self.dtype).view(1, 3, 1)
        # flatnonzero, not argwhere: 0.19 against 1.13 ms on the default scene's grid.
        voxels = np.unravel_index(np.flatnonzero(grid.distances == 0), grid.distances.shape)
        occupied = grid.lower + (np.column_stack(voxels) + 0.5) * grid.resolution
        self._slack = np.full(len(self._anchors), np.inf)
        for anchor in np.unique(self._anchors, axis=0) if len(occupied) else ():
            same = np.all(self._anchors == anchor, axis=1)
            nearest = np.linalg.norm(occupied - anchor, axis=1).min()
            # A lookup reads at most a voxel diagonal from the centre (trilinear: its corners).
            self._slack[same] = nearest - self._reach[same] - np.sqrt(3.0) * grid.resolution

    def checked_spheres(self) -> slice:
        """
        Return the spheres (a slice of the sphere list) that can reach the scene's occupied voxels.

        A sphere whose centre stays within its reach of a fixed point
        (storm_ros.mpc.costs.collision_steps.sphere_reach) and whose radius
        + margin + reach falls short of the nearest occupied voxel by more
        than a lookup's error never collides in any configuration, so it is
        not looked up. The spheres are ordered root to tip, so those left
        are the tail from the first that can reach: a view, no copy.
        """
        can_reach = self._slack < self.settings.margin
        return slice(int(np.argmax(can_reach)) if can_reach.any() else len(can_reach), None)

    def distance(self, centers: torch.Tensor) -> torch.Tensor:
        """Look up the grid at sphere centres (B, S, 3) m; return distances (B, S) m."""
        if self.grid is None:
            return torch.full(centers.shape[:-1], FAR, dtype=self.dtype, device=self.device)
        if self.settings.interpolation == 'nearest':
            return self._nearest(centers)
        zero = torch.zeros_like(self._last_index)
        cell = (centers - self._origin) / self.grid.resolution  # padded voxel-centre units
        base = cell.floor().clamp_(zero, self._last_index - 1)
        frac = (cell - base).clamp_(0.0, 1.0)
        flat = self._flat(base)
        total = 0.0
        for corner in range(8):
            offset = [(corner >> 2) & 1, (corner >> 1) & 1, corner & 1]
            weight = 1.0
            for axis, bit in enumerate(offset):
                weight = weight * (frac[..., axis] if bit else 1.0 - frac[..., axis])
            step = sum(bit * stride for bit, stride in zip(offset, self._strides))
            total = total + weight * self._distances[flat + step]
        return total

    def _nearest(self, centers: torch.Tensor) -> torch.Tensor:
        """Read the nearest voxel at centres (B, S, 3); return (B, S) m."""
        rows = centers.permute(1, 2, 0)
        return self.kernel(rows, self._origin_column, self.grid.resolution,
                           self._last_column, self._stride_column, self._distances).t()

    def _flat(self, index: torch.Tensor) -> torch.Tensor:
        """Flat indices (...) of integral padded-grid indices (..., 3) held as floats."""
        flat = index[..., 0] * self._strides[0] + index[..., 1] * self._strides[1]
        return (flat + index[..., 2]).long()

    def penetration(self, centers: torch.Tensor, inflation=0.0) -> torch.Tensor:
        """
        Return r + margin + inflation - distance (B, S') m of ``checked_spheres`` (> 0: contact).

        centers (B, S, 3) m of every sphere; inflation: a swept margin (B, S)
        m, or a scalar (then the sum over the radii is an (S',) sum and the
        (B, S') result is made in one pass).
        """
        spheres = self.checked_spheres()
        if torch.is_tensor(inflation) and inflation.dim():
            inflation = inflation[:, spheres]
        return ((self._radius[spheres] + self.settings.margin + inflation)
                - self.distance(centers[:, spheres]))

    def __call__(self, checked) -> torch.Tensor:
        """Return the weighted cost (K, C) of the checked steps of a rollout (a CheckedRollout)."""
        k, h = checked.shape
        depth = self.penetration(checked.kinematics.sphere_centers, checked.sphere_inflation)
        if not depth.shape[-1]:  # no sphere can reach the scene
            return torch.zeros(k, h, dtype=self.dtype, device=self.device)
        if self.settings.mode == 'binary':  # a max, not any() of a comparison: 8x faster here
            cost = (depth.amax(-1) > 0).to(self.dtype)
        else:
            cost = torch.relu(depth).sum(-1)
        return self.settings.weight * cost.view(k, h)
