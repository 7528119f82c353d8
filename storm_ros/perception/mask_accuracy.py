"""
The body mask against the simulated camera: labelled frames, poses near obstacles, numbers.

``SimulatedDepth`` is a thin adapter around the simulator (storm_ros.sim, used
read-only): it puts the arm at a configuration and renders the depth camera
of config/camera.yaml with the noise of config/torque_controller.yaml, and
labels each point by what it hit (scene object or robot). ``mask_metrics``
runs one frame through the cloud filter and counts, in the base frame:

- inside: output points inside the *uninflated* robot spheres (must be 0);
- survival: share of the true table/obstacle points inside the workspace box
  that have an output point within one voxel edge;
- robot_left: output points whose nearest input point is a robot hit.

``python -m storm_ros.perception.mask_accuracy`` prints them for the 20
configurations near the obstacles that the tests use.
"""

import argparse
import dataclasses

import mujoco
import numpy as np
from scipy.spatial import cKDTree
from storm_ros.camera_settings import CameraSettings, load_camera_settings
from storm_ros.perception.cloud_filter import CloudFilter, PointCloudFilterSettings
from storm_ros.perception.robot_body import RobotBody
from storm_ros.robot.model import RobotModel
from storm_ros.settings import load_settings, parameter_file_values
from storm_ros.sim.depth_camera import DepthCamera, DepthNoiseSettings
from storm_ros.sim.simulator import Simulator, SimulatorSettings
from storm_ros.world.scene import Scene
import torch

SIM_FILE, SIM_NODE = 'config/torque_controller.yaml', 'torque_controller'
NEAR_OBSTACLE = 0.08
"""A configuration is near an obstacle when a sphere comes within this (m) of one."""


class SimulatedDepth:
    """The simulated cell's depth camera with ground-truth labels, arm posed directly."""

    def __init__(self, robot: RobotModel, camera: CameraSettings | None = None,
                 scene: Scene | None = None, seed: int = 0):
        """Use ``camera`` (default config/camera.yaml) and ``scene`` (default the sim's file)."""
        values = parameter_file_values(SIM_FILE, SIM_NODE)
        self.scene = scene or Scene.load(values['sim.scene_file'])
        self.simulator = Simulator(robot, self.scene,
                                   load_settings(SimulatorSettings, SIM_FILE, SIM_NODE, 'sim.'))
        self.camera_settings = camera or load_camera_settings()
        self.camera = DepthCamera(self.simulator.model, self.camera_settings,
                                  load_settings(DepthNoiseSettings, SIM_FILE, SIM_NODE, 'depth.'),
                                  np.random.default_rng(seed))
        model = self.simulator.model
        self._scene_geoms = np.array([mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, item.name)
                                      for item in self.scene.objects])

    def render(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Return points (N, 3) float32 in the optical frame at q (n,) and is_scene (N,)."""
        self.simulator.reset(q)
        frame = self.camera.render(self.simulator.data)
        valid = frame.valid
        return frame.points[valid], np.isin(frame.geom[valid], self._scene_geoms)


def configurations_near_obstacles(robot: RobotModel, scene: Scene, count: int,
                                  seed: int = 0) -> np.ndarray:
    """
    Draw ``count`` in-limit configurations (count, n) rad with the arm near an obstacle.

    Some arm sphere (links other than the base) comes within NEAR_OBSTACLE of
    an obstacle, none touches an obstacle or the table.
    """
    kinematics = robot.kinematics(dtype=torch.float64)
    arm = np.array(robot.spheres.link) != robot.base_link
    radius = robot.spheres.radius[arm]
    rng = np.random.default_rng(seed)
    found = []
    while len(found) < count:
        q = rng.uniform(robot.limits.lower, robot.limits.upper)
        centers = kinematics(torch.tensor(q[None]), jacobian=False).sphere_centers[0].numpy()
        gap_obstacle = np.min([item.signed_distance(centers[arm]) for item in scene.obstacles],
                              axis=0) - radius
        gap_table = scene.table.signed_distance(centers[arm]) - radius
        if 0.0 < gap_obstacle.min() < NEAR_OBSTACLE and gap_table.min() > 0.0:
            found.append(q)
    return np.array(found)


def mask_metrics(cloud_filter: CloudFilter, q, points: np.ndarray,
                 is_scene: np.ndarray) -> dict[str, float]:
    """Filter one labelled frame (points (N, 3) optical frame, is_scene (N,)) at q (n,)."""
    body = cloud_filter.body.pose(q)
    scene = cloud_filter.finish(cloud_filter.frame_points(points, body))
    base = cloud_filter.to_base(points)
    settings = cloud_filter.settings
    in_box = np.all((base >= settings.workspace_min) & (base <= settings.workspace_max), axis=1)
    offsets = scene[:, None, :] - body.sphere_centers[None]
    inside = np.linalg.norm(offsets, axis=-1) < cloud_filter.body.model.spheres.radius
    truth = base[in_box & is_scene]
    distance = cKDTree(scene).query(truth)[0] if len(scene) else np.full(len(truth), np.inf)
    nearest_input = cKDTree(base[in_box]).query(scene)[1]
    return {'points': len(scene),
            'inside': int(np.count_nonzero(inside.any(axis=1))),
            'survival': float(np.mean(distance <= max(settings.voxel_size, 1e-3))),
            'robot_left': int(np.count_nonzero(~is_scene[in_box][nearest_input])),
            'ms': sum(cloud_filter.timings.values())}


def main(argv=None) -> None:
    """Print the mask numbers of the 20 test configurations."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--count', type=int, default=20)
    args = parser.parse_args(argv)
    robot = RobotModel.load()
    depth = SimulatedDepth(robot)
    settings = dataclasses.replace(PointCloudFilterSettings.defaults(), mode='streaming')
    cloud_filter = CloudFilter(RobotBody(robot, settings.robot_point_spacing), settings,
                               depth.camera_settings.camera_to_base())
    for index, q in enumerate(configurations_near_obstacles(robot, depth.scene, args.count)):
        metrics = mask_metrics(cloud_filter, q, *depth.render(q))
        print(f'{index:2d} ' + '  '.join(f'{key} {value:.4g}' for key, value in metrics.items()))


if __name__ == '__main__':
    main()
