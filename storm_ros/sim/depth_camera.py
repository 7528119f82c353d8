"""
Simulated depth camera: ray casting (mj_multiRay, no OpenGL) against scene and robot.

Renders the camera of config/camera.yaml (storm_ros.camera_settings.CameraSettings):
one ray per downsampled pixel from the optical-frame origin; depths (z) outside
[min_range, max_range] give no point. Every hit gets Gaussian range noise
along its ray; rays that miss, fall out of range or drop out at random give no
point (NaN). It sees every geom of the model, robot included (masking the
robot is the point-cloud filter's job).

The static scene's ray cast is done once (per camera pose) and cached; each
frame casts only the rays that pass through a bounding sphere of a moving body
(a robot link or a moving obstacle), against the geoms of those bodies, and
keeps the nearer hit. The result equals a full cast of every ray against every
geom.
"""

from dataclasses import dataclass

import mujoco
import numpy as np
from storm_ros.camera_settings import CameraSettings
from storm_ros.settings import setting
from storm_ros.sim.mujoco_model import MOVING_GEOM_GROUP, ROBOT_GEOM_GROUP, SCENE_GEOM_GROUP

MOVING_GROUPS = (ROBOT_GEOM_GROUP, MOVING_GEOM_GROUP)
"""The geom groups whose bodies move: cast every frame."""


@dataclass(frozen=True)
class DepthNoiseSettings:
    """Error model of the simulated depth camera."""

    range_noise: float = setting('standard deviation of the range along each ray (m)', 0.0, 0.1)
    dropout: float = setting('probability that a pixel returns no point', 0.0, 1.0)


@dataclass(frozen=True)
class DepthFrame:
    """
    One rendered frame, organised as the downsampled image (rows, cols).

    points (rows * cols, 3) float32 in the camera optical frame (m), NaN where
    there is no return; geom (rows * cols,) MuJoCo geom id hit, -1 for none.
    """

    points: np.ndarray
    geom: np.ndarray
    rows: int
    cols: int

    @property
    def valid(self) -> np.ndarray:
        """Return the mask (rows * cols,) of pixels with a point."""
        return ~np.isnan(self.points[:, 0])


def _group_mask(*groups: int) -> np.ndarray:
    mask = np.zeros(mujoco.mjNGROUP, np.uint8)
    mask[list(groups)] = 1
    return mask


class DepthCamera:
    """Ray-cast depth camera fixed in the base frame of a MuJoCo model."""

    def __init__(self, model: mujoco.MjModel, camera: CameraSettings, noise: DepthNoiseSettings,
                 rng: np.random.Generator):
        self.model = model
        self.rng = rng
        self._moving_geom = np.isin(model.geom_group, MOVING_GROUPS)
        bodies = np.unique(model.geom_bodyid[self._moving_geom])
        self._bodies = bodies[bodies > 0]
        self._sphere_centre, self._sphere_radius = self._body_spheres()
        self.configure(camera, noise)

    def _body_spheres(self) -> tuple[np.ndarray, np.ndarray]:
        """Return moving-body bounding spheres: centres (B, 3) in the body frames, radii (B,) m."""
        model, centres, radii = self.model, [], []
        for body in self._bodies:
            geoms = np.flatnonzero((model.geom_bodyid == body) & self._moving_geom)
            centre = model.geom_pos[geoms].mean(axis=0)
            centres.append(centre)
            radii.append(np.max(np.linalg.norm(model.geom_pos[geoms] - centre, axis=1)
                                + model.geom_rbound[geoms]))
        return np.array(centres), np.array(radii)

    def configure(self, camera: CameraSettings, noise: DepthNoiseSettings) -> None:
        """Set the camera pose, intrinsics and noise (the scene cast is redone next frame)."""
        self.camera, self.noise = camera, noise
        rays = camera.ray_directions()
        self.rows, self.cols = rays.shape[:2]
        self._rays = rays.reshape(-1, 3)
        pose = camera.camera_to_base()
        self._origin = pose[:3, 3].copy()
        self._cutoff = camera.max_range / self._rays[:, 2].min()
        self._directions = np.ascontiguousarray(self._rays @ pose[:3, :3].T)
        self._directions_t = np.ascontiguousarray(self._directions.T)
        self._scene = None

    @property
    def ray_count(self) -> int:
        """Return the number of rays (pixels) per frame."""
        return len(self._rays)

    def _cast(self, data: mujoco.MjData, directions: np.ndarray, groups: tuple[int, ...]):
        """Return (geom id, distance) (N,) of rays (N, 3) from the origin against geom groups."""
        count = len(directions)
        geom, distance = np.zeros(count, np.int32), np.zeros(count)
        mujoco.mj_multiRay(self.model, data, self._origin, directions.ravel(),
                           _group_mask(*groups), True, -1, geom, distance, None, count,
                           self._cutoff)
        return geom, distance

    def _moving_rays(self, data: mujoco.MjData) -> np.ndarray:
        """Return the indices of the rays that pass through a moving body's bounding sphere."""
        rotation = data.xmat[self._bodies].reshape(-1, 3, 3)
        centres = data.xpos[self._bodies] + np.einsum('bij,bj->bi', rotation, self._sphere_centre)
        offset = centres - self._origin
        along = offset @ self._directions_t
        radius = self._sphere_radius[:, None]
        outside = np.sum(offset ** 2, axis=1)[:, None] - radius ** 2
        hits = (along * along >= outside) & (along >= -radius)
        return np.flatnonzero(hits.any(axis=0))

    def render(self, data: mujoco.MjData) -> DepthFrame:
        """Cast every ray against the current state of ``data``; return the frame."""
        if self._scene is None:
            self._scene = self._cast(data, self._directions, (SCENE_GEOM_GROUP,))
        geom, distance = self._scene[0].copy(), self._scene[1].copy()
        rays = self._moving_rays(data)
        moving_geom, moving_distance = self._cast(data, self._directions[rays], MOVING_GROUPS)
        nearer = (moving_geom >= 0) & ((geom[rays] < 0) | (moving_distance < distance[rays]))
        geom[rays[nearer]], distance[rays[nearer]] = moving_geom[nearer], moving_distance[nearer]
        distance += self.noise.range_noise * self.rng.standard_normal(self.ray_count)
        depth = distance * self._rays[:, 2]
        valid = ((geom >= 0) & (depth >= self.camera.min_range)
                 & (depth <= self.camera.max_range)
                 & (self.rng.random(self.ray_count) >= self.noise.dropout))
        points = np.where(valid[:, None], self._rays * distance[:, None], np.nan)
        return DepthFrame(points.astype(np.float32), np.where(valid, geom, -1),
                          self.rows, self.cols)
