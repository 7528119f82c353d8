"""Scene collision: distance-grid build time and sphere queries, nearest vs trilinear."""

import dataclasses

import numpy as np
from storm_ros.collision.scene_grid import DistanceGrid
from storm_ros.mpc.costs.scene_collision import SceneCollisionCost
from storm_ros.mpc.mppi_settings import CollisionSettings, MPPISettings
from storm_ros.robot.model import RobotModel
from storm_ros.runtime import configure_torch
from storm_ros.tooling.bench.timing import header, measure, ratio
from storm_ros.world.scene import Scene
import torch


def add_arguments(parser) -> None:
    parser.add_argument('--batch', type=int, default=15000,
                        help='configurations per query (500 particles x 30 steps)')
    parser.add_argument('--repeats', type=int, default=30)


def scene_points(spacing: float = 0.01) -> np.ndarray:
    """Points (N, 3) on the surfaces of config/scene.yaml, like a filtered cloud."""
    scene = Scene.load()
    rng = np.random.default_rng(0)
    lower, upper = np.array([-0.3, -0.8, -0.05]), np.array([1.1, 0.8, 1.0])
    candidates = rng.uniform(lower, upper, (400_000, 3))
    surface = np.abs(scene.signed_distance(candidates)) < spacing / 2
    return candidates[surface]


def run(args) -> None:
    configure_torch()
    settings = CollisionSettings.defaults()
    scene_settings = MPPISettings.defaults().cost.scene_collision
    robot = RobotModel.load()
    kinematics = robot.kinematics()
    points = scene_points()
    print(header())

    def build():
        return DistanceGrid.from_points(points, settings.scene_grid_lower,
                                        settings.scene_grid_upper,
                                        settings.scene_grid_resolution)
    grid = build()
    print(f'grid {grid.distances.shape} at {settings.scene_grid_resolution} m from '
          f'{len(points)} points: build {measure(build, 10, warmup=1)}')
    q = torch.tensor(np.random.default_rng(1).uniform(robot.limits.lower, robot.limits.upper,
                                                      (args.batch, robot.dof)),
                     dtype=torch.float32)
    centres = kinematics(q, jacobian=False).sphere_centers
    timings = {}
    for interpolation in ('nearest', 'trilinear'):
        cost = SceneCollisionCost(dataclasses.replace(scene_settings, interpolation=interpolation),
                                  kinematics)
        cost.set_grid(grid)
        timings[interpolation] = measure(lambda: cost.penetration(centres), args.repeats)
        spheres = cost.penetration(centres[:1]).shape[1]
        print(f'query {args.batch} configurations x {spheres} spheres (of {centres.shape[1]}: '
              f'the others cannot reach the scene), {interpolation:9s}: {timings[interpolation]}')
    print(f'trilinear / nearest: {ratio(timings["trilinear"], timings["nearest"]):.1f}x')
