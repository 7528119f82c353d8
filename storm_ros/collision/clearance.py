"""
Clearance of robot configurations: to the scene's obstacles and to the robot itself.

Evaluation tools (the demo's monitor, the bag metrics), not cost terms: float64,
exact sphere geometry, every link but the fixed base (whose spheres sit on the
table by construction).
"""

import numpy as np
from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.robot.model import RobotModel
from storm_ros.world.scene import Scene
import torch

BASE_LINK = 'panda_link0'


class Clearance:
    """Smallest sphere-obstacle distance and largest self-penetration of configurations."""

    def __init__(self, robot: RobotModel, scene: Scene):
        self.robot = robot
        self.scene = scene
        self.self_collision = AnalyticSelfCollision(robot, dtype=torch.float64)
        self.kinematics = self.self_collision.kinematics  # float64, shared with the metrics
        self._moving = np.array([i for i, link in enumerate(robot.spheres.link)
                                 if link != BASE_LINK])

    def obstacles(self, q, elapsed=0.0) -> np.ndarray:
        """
        Return the clearance (N,) m of configurations q (N, n) rad to the obstacles.

        Smallest over moving spheres and obstacles of (signed distance from the
        sphere centre to the obstacle - radius); negative = penetrating; +inf
        for a scene without obstacles. elapsed: the time (s) since the last
        reset of each configuration, scalar or (N,), for moving obstacles.
        """
        q = torch.as_tensor(np.asarray(q, float).reshape(-1, self.robot.dof))
        if not self.scene.obstacles:
            return np.full(len(q), np.inf)
        centres = self.kinematics(q, jacobian=False).sphere_centers.numpy()[:, self._moving]
        radius = self.robot.spheres.radius[self._moving]
        flat = centres.reshape(-1, 3)
        elapsed = np.repeat(np.broadcast_to(elapsed, len(q)), centres.shape[1])
        distance = np.min([item.signed_distance(flat, elapsed) for item in self.scene.obstacles],
                          axis=0)
        return (distance.reshape(len(q), -1) - radius).min(axis=1)

    def self_penetration(self, q) -> np.ndarray:
        """Return the largest self-penetration (N,) m of q (N, n) rad (> 0: in collision)."""
        q = torch.as_tensor(np.asarray(q, float).reshape(-1, self.robot.dof))
        return self.self_collision.penetration(q).numpy()
