"""Robot body for masking: URDF surface samples, sphere mask radii, coverage of the geometry."""

import numpy as np
import pytest
from storm_ros.perception.cloud_filter import PointCloudFilterSettings
from storm_ros.perception.robot_body import (
    collision_primitives, outside_spheres, RobotBody, sample_collision_surface)
import torch

SPACING = 0.01
MARGIN = PointCloudFilterSettings.defaults().mask_margin  # what the link extras assume


@pytest.fixture(scope='module')
def body(robot) -> RobotBody:
    """Return the Panda body sampled every SPACING m."""
    return RobotBody(robot, SPACING)


def test_primitives_cover_every_link_with_geometry(robot):
    primitives = collision_primitives(robot.tree.path)
    assert {p.kind for p in primitives} <= {'box', 'cylinder', 'sphere'}
    assert set(robot.spheres.links) <= {p.link for p in primitives}


def test_surface_samples_lie_on_the_outer_surface(robot):
    links, points = sample_collision_surface(robot, SPACING)
    primitives = collision_primitives(robot.tree.path)
    frames = [robot.tree.link_frame[link] for link in links]
    assert frames == sorted(frames)
    for link in set(links):
        own = points[np.array(links) == link]
        inside = np.zeros(len(own), bool)
        for primitive in (p for p in primitives if p.link == link):
            inside |= primitive.contains(own, shrink=1e-3)
        assert not inside.any(), f'{link}: samples inside its own geometry'
    box = next(p for p in primitives if p.kind == 'box' and p.link == robot.base_link)
    area = 2 * (box.size[0] * box.size[1] + box.size[1] * box.size[2]
                + box.size[0] * box.size[2])
    assert np.count_nonzero(np.array(links) == robot.base_link) == pytest.approx(
        area / SPACING ** 2, rel=0.05)


def test_pose_matches_the_kinematics(robot, body):
    q = robot.ready + 0.3
    pose = body.pose(q)
    reference = robot.kinematics(dtype=torch.float64)(torch.tensor(q[None]), jacobian=False)
    np.testing.assert_allclose(pose.sphere_centers, reference.sphere_centers[0].numpy(),
                               atol=1e-9)
    rotation, position = robot.kinematics(dtype=torch.float64).link_poses(
        torch.tensor(q[None]), [robot.base_link])
    base_points = pose.surface_points[body.surface_links == robot.base_link]
    links, local = sample_collision_surface(robot, SPACING)
    np.testing.assert_allclose(base_points, local[np.array(links) == robot.base_link]
                               @ rotation[0, 0].numpy().T + position[0, 0].numpy(), atol=1e-9)


def test_mask_radius_adds_margin_and_link_extra(robot, body):
    radius = body.mask_radius(MARGIN)
    links = np.array(robot.spheres.link)
    extra = robot.spheres.mask_extra_margin
    assert extra.get(robot.base_link, 0.0) > 0.0, (
        'the base block reaches out of its spheres: it needs more')
    for link in set(links):
        np.testing.assert_allclose(radius[links == link] - robot.spheres.radius[links == link],
                                   MARGIN + extra.get(link, 0.0))


def test_mask_covers_collision_geometry(robot, body):
    """Every collision-surface point of every link lies inside its own link's mask spheres."""
    links = np.array(robot.spheres.link)
    radius = body.mask_radius(MARGIN)
    rng = np.random.default_rng(3)
    for q in [robot.ready, *rng.uniform(robot.limits.lower, robot.limits.upper, (5, robot.dof))]:
        pose = body.pose(q)
        for link in set(links):
            own = links == link
            points = pose.surface_points[body.surface_links == link]
            kept = outside_spheres(points, pose.sphere_centers[own], radius[own])
            assert not kept.any(), f'{link}: {kept.sum()} surface points outside its mask'


def test_outside_spheres():
    centers = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    radius = np.array([0.5, 0.1])
    points = np.array([[0.4, 0.0, 0.0], [0.6, 0.0, 0.0], [1.05, 0.0, 0.0], [5.0, 5.0, 5.0]],
                      np.float32)
    np.testing.assert_array_equal(outside_spheres(points, centers, radius),
                                  [False, True, False, True])
    assert outside_spheres(np.zeros((0, 3)), centers, radius).shape == (0,)
