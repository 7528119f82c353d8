"""Synthetic clouds for the point-cloud filter tests, and the camera's reference ray cast."""

import mujoco
import numpy as np
from storm_ros.camera_settings import load_camera_settings
from storm_ros.perception.robot_body import RobotBody

BOX_TOP = (0.5, 0.3, 0.3)
"""Centre (x, y, z) of the small square patch of a synthetic frame (m, base frame)."""


def plane(z: float, spacing: float = 0.005, half: float = 0.3, centre=(0.5, 0.0)) -> np.ndarray:
    """Return a square grid of points (N, 3) float32 at height z (base frame, m)."""
    axis = np.arange(-half, half, spacing)
    x, y = np.meshgrid(axis + centre[0], axis + centre[1])
    return np.stack([x.ravel(), y.ravel(), np.full(x.size, z)], 1).astype(np.float32)


def to_camera(points_base: np.ndarray) -> np.ndarray:
    """Express base-frame points (N, 3) in the camera optical frame of config/camera.yaml."""
    transform = load_camera_settings().camera_to_base()
    return ((points_base - transform[:3, 3]) @ transform[:3, :3]).astype(np.float32)


def synthetic_frame(robot, q, spacing: float) -> np.ndarray:
    """
    Return a camera-frame cloud (N, 3): a table, the arm surface at q and a box-top patch.

    Points are about ``spacing`` m apart.
    """
    arm = RobotBody(robot, spacing).pose(q).surface_points
    return to_camera(np.concatenate([
        plane(0.0, spacing, half=0.4, centre=(0.4, 0.0)), arm,
        plane(BOX_TOP[2], spacing, half=0.05, centre=BOX_TOP[:2])]))


def assert_frame_is_a_full_cast(sim, frame) -> None:
    """Assert a noise-free DepthFrame equals one cast of every ray against every geom of sim."""
    settings = load_camera_settings()
    pose = settings.camera_to_base()
    rays = settings.ray_directions().reshape(-1, 3)
    directions = np.ascontiguousarray(rays @ pose[:3, :3].T)
    count = len(rays)
    geom, distance = np.zeros(count, np.int32), np.zeros(count)
    mujoco.mj_multiRay(sim.model, sim.data, pose[:3, 3].copy(), directions.ravel(), None,
                       True, -1, geom, distance, None, count, 10.0)
    depth = distance * rays[:, 2]
    seen = (geom >= 0) & (depth >= settings.min_range) & (depth <= settings.max_range)
    np.testing.assert_array_equal(frame.geom, np.where(seen, geom, -1))
    np.testing.assert_allclose(frame.points[seen], rays[seen] * distance[seen, None], atol=1e-6)
