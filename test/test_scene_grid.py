"""The scene distance grid and the scene-collision cost term (paper Eq 6)."""

import numpy as np
import pytest
from storm_ros.collision.scene_grid import DistanceGrid, FAR
from storm_ros.mpc.costs.collision_steps import CheckedRollout
from storm_ros.mpc.costs.scene_collision import SceneCollisionCost, SceneCollisionSettings
from storm_ros.mpc.rollout import integrate
from storm_ros.mpc.schedule import time_steps
import torch

LOWER, UPPER, RESOLUTION = (-0.2, -0.6, -0.1), (1.0, 0.6, 1.0), 0.02


def box_surface(centre, size, spacing=0.005):
    """Points (N, 3) on the surface of an axis-aligned box."""
    centre, half = np.asarray(centre), np.asarray(size) / 2
    axes = [np.arange(-h, h + 1e-9, spacing) for h in half]
    points = []
    for axis in range(3):
        others = [a for a in range(3) if a != axis]
        grid = np.stack(np.meshgrid(axes[others[0]], axes[others[1]]), -1).reshape(-1, 2)
        for sign in (-1, 1):
            face = np.zeros((len(grid), 3))
            face[:, others] = grid
            face[:, axis] = sign * half[axis]
            points.append(face)
    return np.concatenate(points) + centre


def distance_to_box(points, centre, size):
    """Exact distance (N,) of outside points to an axis-aligned box."""
    outside = np.maximum(np.abs(points - centre) - np.asarray(size) / 2, 0)
    return np.linalg.norm(outside, axis=1)


def test_grid_distances_match_the_geometry():
    centre, size = np.array([0.5, 0.1, 0.3]), np.array([0.2, 0.1, 0.3])
    grid = DistanceGrid.from_points(box_surface(centre, size), LOWER, UPPER, RESOLUTION)
    assert grid.distances.shape == (60, 60, 55)
    assert grid.occupied > 0
    rng = np.random.default_rng(0)
    query = rng.uniform(LOWER, UPPER, (2000, 3))
    query = query[distance_to_box(query, centre, size) > 0.01]
    index = np.floor((query - grid.lower) / RESOLUTION).astype(int)
    nearest = grid.distances[index[:, 0], index[:, 1], index[:, 2]]
    error = nearest - distance_to_box(query, centre, size)
    assert np.abs(error).max() < 2 * RESOLUTION


def test_empty_scene_is_free():
    grid = DistanceGrid.from_points(np.zeros((0, 3)), LOWER, UPPER, RESOLUTION)
    assert grid.occupied == 0 and np.all(grid.distances == FAR)
    with pytest.raises(ValueError):
        DistanceGrid.from_points(np.zeros((1, 3)), LOWER, LOWER, RESOLUTION)


@pytest.fixture(scope='module')
def kinematics(robot):
    return robot.kinematics(dtype=torch.float64)


def rollout_at(kinematics, q, steps=3):
    """Build the checked steps of a rollout that holds configuration q (n,) for ``steps`` steps."""
    q0 = torch.as_tensor(q, dtype=torch.float64)
    still = torch.zeros(1, steps, len(q0), dtype=torch.float64)
    rollout = integrate(q0, torch.zeros_like(q0), still, time_steps(steps, 0.02, steps, 0.02))
    no_sweep = torch.zeros((), dtype=torch.float64)
    return CheckedRollout(rollout.q, kinematics(rollout.q.reshape(-1, len(q0)), jacobian=False),
                          no_sweep, no_sweep)


def scene_cost(kinematics, margin: float, mode: str = 'binary', interpolation: str = 'nearest',
               **options) -> SceneCollisionCost:
    """Return the scene term at weight 1, so that it returns the unweighted cost."""
    return SceneCollisionCost(SceneCollisionSettings(1.0, mode, margin, interpolation),
                              kinematics, **options)


@pytest.mark.parametrize('interpolation', ['nearest', 'trilinear'])
def test_cost_is_one_only_when_a_sphere_touches_the_scene(robot, kinematics, interpolation):
    rollout = rollout_at(kinematics, robot.ready)
    hand = kinematics.link_poses(torch.tensor(robot.ready[None]), ['panda_hand_tcp'])[1][0, 0]
    cost = scene_cost(kinematics, margin=0.02, interpolation=interpolation)
    assert torch.all(cost(rollout) == 0), 'no grid yet: free'
    obstacle = hand.numpy() + np.array([0.0, 0.0, -0.02])  # 2 cm below the TCP
    cost.set_grid(DistanceGrid.from_points(box_surface(obstacle, [0.04, 0.04, 0.02]),
                                           LOWER, UPPER, RESOLUTION))
    assert torch.all(cost(rollout) == 1)
    far = hand.numpy() + np.array([0.0, 0.0, -0.35])
    cost.set_grid(DistanceGrid.from_points(box_surface(far, [0.04, 0.04, 0.02]),
                                           LOWER, UPPER, RESOLUTION))
    assert torch.all(cost(rollout) == 0)


def test_continuous_cost_grows_with_penetration(robot, kinematics):
    rollout = rollout_at(kinematics, robot.ready, steps=1)
    hand = kinematics.link_poses(torch.tensor(robot.ready[None]), ['panda_hand_tcp'])[1][0, 0]
    cost = scene_cost(kinematics, margin=0.0, mode='continuous')
    values = []
    for top in (-0.2, 0.005, 0.02):  # plate top relative to the TCP: the fingers sink in
        centre = hand.numpy() + np.array([0.0, 0.0, top - 0.01])
        cost.set_grid(DistanceGrid.from_points(box_surface(centre, [0.3, 0.3, 0.02]),
                                               LOWER, UPPER, RESOLUTION))
        values.append(cost(rollout).item())
    assert values[0] == 0.0 < values[1] < values[2]


def test_base_spheres_on_the_table_are_ignored(robot, kinematics):
    rollout = rollout_at(kinematics, robot.ready, steps=1)
    table = box_surface([0.3, 0.0, -0.01], [1.0, 1.0, 0.02], spacing=0.01)
    grid = DistanceGrid.from_points(table, LOWER, UPPER, RESOLUTION)
    cost = scene_cost(kinematics, margin=0.02)
    cost.set_grid(grid)
    assert cost(rollout).item() == 0.0
    every_link = scene_cost(kinematics, margin=0.02, ignored_links=())
    every_link.set_grid(grid)
    assert every_link(rollout).item() == 1.0


def test_spheres_that_cannot_reach_the_scene_are_not_looked_up(robot, kinematics):
    """The skipped spheres clear the obstacle in every configuration; others touch it."""
    box = box_surface([0.55, 0.0, 0.25], [0.2, 0.3, 0.3], spacing=0.01)
    grid = DistanceGrid.from_points(box, LOWER, UPPER, RESOLUTION)
    cost = scene_cost(kinematics, margin=0.02)
    cost.set_grid(grid)
    first = cost.checked_spheres().start
    assert 2 < first < len(robot.spheres.link), 'skips more than the base, keeps the hand'
    q = np.random.default_rng(2).uniform(robot.limits.lower, robot.limits.upper,
                                         (5000, robot.dof))
    centers = kinematics(torch.as_tensor(q), jacobian=False).sphere_centers
    depth = kinematics.sphere_radius + 0.02 - cost.distance(centers)  # every sphere
    assert depth[:, :first].max() < 0.0
    assert (depth[:, first:] > 0).any(dim=1).float().mean() > 0.05
    torch.testing.assert_close(cost.penetration(centers), depth[:, first:])
