"""
Depth-camera cloud to scene cloud: transform, crop, voxel grid, body mask, outliers.

One frame of camera-frame points (N, 3) becomes scene points (M, 3) in the base
frame (panda_link0), in this order:

1. transform with the camera-to-base extrinsic (4, 4);
2. crop to the workspace box (base frame);
3. voxel-downsample (open3d; one centroid per occupied voxel);
4. drop every point inside the robot: collision spheres at the frame's joint
   state, inflated by the mask margin plus the per-link extra of the sphere file;
5. remove outliers (open3d statistical or radius filter).

Masking comes before the outlier filter so that the filter also removes stray
fragments next to the masked body, and has fewer points to search.
"""

from dataclasses import dataclass
import time

import numpy as np
import open3d as o3d
from storm_ros.perception.robot_body import BodyPose, outside_spheres, RobotBody
from storm_ros.settings import load_settings, setting

FILTER_FILE = 'config/pointcloud_filter.yaml'
FILTER_NODE = 'pointcloud_filter'
STAGES = ('transform', 'crop', 'voxel', 'mask', 'outliers')


@dataclass(frozen=True)
class PointCloudFilterSettings:
    """Workspace, downsampling, outlier and masking settings, and the scene mode."""

    mode: str = setting(
        'static: build the scene once from the first frames after the arm state is known, '
        'then keep it (as the paper); streaming: a new scene from every frame',
        choices=('static', 'streaming'))
    static_frames: int = setting('frames merged into the static scene', 1, 100)
    workspace_min: list[float] = setting(
        'workspace box lower corner x y z in panda_link0 (m)', -10.0, 10.0)
    workspace_max: list[float] = setting(
        'workspace box upper corner x y z in panda_link0 (m)', -10.0, 10.0)
    voxel_size: float = setting('voxel edge of the downsampling grid (m); 0: no downsampling',
                                0.0, 0.5)
    outlier_filter: str = setting('outlier removal', choices=('statistical', 'radius', 'none'))
    outlier_neighbors: int = setting(
        'statistical: neighbours per point; radius: least neighbours within outlier_radius',
        1, 200)
    outlier_std_ratio: float = setting(
        'statistical: drop points whose mean neighbour distance exceeds the mean by this many '
        'standard deviations', 0.1, 20.0)
    outlier_radius: float = setting('radius: neighbourhood radius (m)', 0.001, 1.0)
    mask_margin: float = setting(
        'the robot spheres grow by this before masking (m), plus the per-link '
        'mask_extra_margin of config/spheres.yaml', 0.0, 0.5)
    robot_point_spacing: float = setting(
        'mean spacing of the points sampled on the robot collision geometry (m)', 0.002, 0.2,
        read_only=True)
    joint_state_tolerance: float = setting(
        'a frame is masked with the joint state nearest its stamp, which must be at most '
        'this far from it (s)', 0.0, 10.0)

    def check(self) -> None:
        """Raise ValueError for inconsistent values."""
        if len(self.workspace_min) != 3 or len(self.workspace_max) != 3:
            raise ValueError('workspace_min and workspace_max need 3 values each')
        if not all(low < high for low, high in zip(self.workspace_min, self.workspace_max)):
            raise ValueError('workspace_min must be below workspace_max on every axis')

    @classmethod
    def defaults(cls) -> 'PointCloudFilterSettings':
        """Read the package's parameter file (config/pointcloud_filter.yaml)."""
        return load_settings(cls, FILTER_FILE, FILTER_NODE)


def _open3d_cloud(points: np.ndarray) -> o3d.geometry.PointCloud:
    return o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points.astype(np.float64)))


class CloudFilter:
    """The per-frame stages of the scene cloud; each records its time (ms) in ``timings``."""

    def __init__(self, body: RobotBody, settings: PointCloudFilterSettings,
                 camera_to_base: np.ndarray):
        self.body = body
        self.timings: dict[str, float] = {}
        self.configure(settings, camera_to_base)

    def configure(self, settings: PointCloudFilterSettings, camera_to_base: np.ndarray) -> None:
        """Take new settings and a new camera-to-base transform (4, 4)."""
        self.settings = settings
        self._transform = np.asarray(camera_to_base, np.float32)[:3].copy()
        self._low = np.asarray(settings.workspace_min, np.float32)
        self._high = np.asarray(settings.workspace_max, np.float32)
        self._mask_radius = self.body.mask_radius(settings.mask_margin).astype(np.float32)

    def _timed(self, stage: str, function, *args):
        start = time.perf_counter()
        result = function(*args)
        self.timings[stage] = (time.perf_counter() - start) * 1e3
        return result

    def frame_points(self, points_camera: np.ndarray, body: BodyPose) -> np.ndarray:
        """
        Run stages 1-4 on one frame: camera-frame points (N, 3) -> base-frame points (M, 3).

        ``body`` is the robot at the frame's joint state.
        """
        points = self._timed('transform', self.to_base, points_camera)
        points = self._timed('crop', self.crop, points)
        points = self._timed('voxel', self.voxel_downsample, points)
        return self._timed('mask', self.mask, points, body)

    def finish(self, points: np.ndarray) -> np.ndarray:
        """Run stage 5 (outlier removal) on base-frame points (M, 3) -> (K, 3)."""
        return self._timed('outliers', self.remove_outliers, points)

    def to_base(self, points_camera: np.ndarray) -> np.ndarray:
        """Map camera optical-frame points (N, 3) to panda_link0 (N, 3) float32 (m)."""
        points = np.asarray(points_camera, np.float32).reshape(-1, 3)
        x, y, z = points[:, 0], points[:, 1], points[:, 2]
        out = np.empty_like(points)
        for row, (r0, r1, r2, offset) in enumerate(self._transform):
            out[:, row] = x * r0 + y * r1 + z * r2 + offset  # 4x faster than a (N,3) matmul
        return out

    def crop(self, points: np.ndarray) -> np.ndarray:
        """Keep the base-frame points (N, 3) inside the workspace box."""
        inside = np.ones(len(points), bool)
        for axis in range(3):
            column = points[:, axis]
            inside &= (column >= self._low[axis]) & (column <= self._high[axis])
        return points[inside]

    def voxel_downsample(self, points: np.ndarray) -> np.ndarray:
        """Replace the points (N, 3) of every occupied voxel by their centroid (M, 3)."""
        if self.settings.voxel_size <= 0 or len(points) == 0:
            return points
        cloud = _open3d_cloud(points).voxel_down_sample(self.settings.voxel_size)
        return np.asarray(cloud.points, np.float32)

    def mask(self, points: np.ndarray, body: BodyPose) -> np.ndarray:
        """Drop the points (N, 3) inside the inflated collision spheres of ``body``."""
        return points[outside_spheres(points, body.sphere_centers, self._mask_radius)]

    def remove_outliers(self, points: np.ndarray) -> np.ndarray:
        """Apply the configured open3d outlier filter to points (N, 3)."""
        settings = self.settings
        if settings.outlier_filter == 'none' or len(points) <= settings.outlier_neighbors:
            return points
        cloud = _open3d_cloud(points)
        if settings.outlier_filter == 'statistical':
            _, kept = cloud.remove_statistical_outlier(settings.outlier_neighbors,
                                                       settings.outlier_std_ratio)
        else:
            _, kept = cloud.remove_radius_outlier(settings.outlier_neighbors,
                                                  settings.outlier_radius)
        return points[np.asarray(kept, dtype=np.int64)]
