"""
The cell's fixed depth camera: pose in the base frame and pinhole intrinsics.

Shared by the simulated camera (which renders it) and the point-cloud filter
(which needs its camera-to-base transform), so the numbers live once, in
config/camera.yaml.
"""

from dataclasses import dataclass

import numpy as np
from storm_ros.robot.transforms import quat_xyzw_to_matrix
from storm_ros.settings import load_settings, setting

CAMERA_FILE = 'config/camera.yaml'


@dataclass(frozen=True)
class CameraSettings:
    """Pose (optical frame in panda_link0) and intrinsics of the depth camera."""

    frame_id: str = setting('frame id of the camera optical frame (z forward, y down)')
    position: list[float] = setting('optical frame origin in panda_link0 (m)', -10.0, 10.0)
    orientation: list[float] = setting('optical frame orientation in panda_link0, '
                                       'quaternion x y z w', -1.0, 1.0)
    width: int = setting('image width of the source stream (px)', 1, 4096, read_only=True)
    height: int = setting('image height of the source stream (px)', 1, 4096, read_only=True)
    fx: float = setting('focal length x (px)', 1.0, 10000.0, read_only=True)
    fy: float = setting('focal length y (px)', 1.0, 10000.0, read_only=True)
    cx: float = setting('principal point x (px)', 0.0, 4096.0, read_only=True)
    cy: float = setting('principal point y (px)', 0.0, 4096.0, read_only=True)
    downsample: int = setting('render every n-th pixel in both directions', 1, 64,
                              read_only=True)
    min_range: float = setting('closest valid depth (m)', 0.0, 10.0)
    max_range: float = setting('farthest valid depth (m)', 0.1, 50.0)

    def check(self) -> None:
        """Raise ValueError for inconsistent values."""
        if len(self.position) != 3 or len(self.orientation) != 4:
            raise ValueError('camera position needs 3 values and orientation 4')
        if not np.linalg.norm(self.orientation) > 1e-6:
            raise ValueError('camera orientation is a zero quaternion')
        if self.min_range >= self.max_range:
            raise ValueError('camera min_range must be below max_range')

    def camera_to_base(self) -> np.ndarray:
        """Return the (4, 4) transform from the optical frame to panda_link0."""
        transform = np.eye(4)
        transform[:3, :3] = quat_xyzw_to_matrix(self.orientation)
        transform[:3, 3] = self.position
        return transform

    def ray_directions(self) -> np.ndarray:
        """Return unit ray directions (H', W', 3) of the downsampled pixels, optical frame."""
        u = np.arange(0, self.width, self.downsample) + 0.5
        v = np.arange(0, self.height, self.downsample) + 0.5
        uu, vv = np.meshgrid(u, v)
        rays = np.stack([(uu - self.cx) / self.fx, (vv - self.cy) / self.fy,
                         np.ones_like(uu)], axis=-1)
        return rays / np.linalg.norm(rays, axis=-1, keepdims=True)


def load_camera_settings() -> CameraSettings:
    """Read the package's camera file."""
    return load_settings(CameraSettings, CAMERA_FILE, '/**', prefix='camera.')
