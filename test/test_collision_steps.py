"""Collision terms on a subset of the horizon steps, with a swept margin for the others."""

import dataclasses

import numpy as np
import pytest
from storm_ros.collision.scene_grid import DistanceGrid
from storm_ros.mpc.costs.collision_steps import CollisionSteps, lever_arms
from storm_ros.mpc.costs.scene_collision import SceneCollisionCost, SceneCollisionSettings
from storm_ros.mpc.mppi_settings import CollisionSettings, MPPISettings
from storm_ros.mpc.planner import Planner
from storm_ros.mpc.rollout import integrate
from storm_ros.mpc.schedule import time_steps
from storm_ros.settings import updated
import torch

pytestmark = pytest.mark.usefixtures('one_thread')


@pytest.fixture(scope='module')
def kinematics(robot):
    return robot.kinematics(dtype=torch.float64)


def test_checked_steps_and_their_nearest_owner(kinematics):
    steps = CollisionSteps(kinematics)
    assert CollisionSteps.checked(12, 2, 3).tolist() == [0, 1, 4, 7, 10, 11]
    assert CollisionSteps.checked(5, 0, 1).tolist() == [0, 1, 2, 3, 4]
    checked, owner = steps.layout(12, 2, 3)
    # Step 2 is one from 1 and two from 4; 3 is one from 4; 5 one from 4; 6 one from 7.
    assert checked[owner].tolist() == [0, 1, 1, 4, 4, 4, 7, 7, 7, 10, 10, 11]


def test_levers_bound_every_sphere_and_pair_displacement(robot, kinematics):
    levers, self_levers = lever_arms(kinematics)
    rng = np.random.default_rng(3)
    q0 = rng.uniform(robot.limits.lower, robot.limits.upper, (2000, robot.dof))
    q1 = q0 + rng.normal(0.0, 0.2, q0.shape)
    centres = [kinematics(torch.as_tensor(q), jacobian=False).sphere_centers.numpy()
               for q in (q0, q1)]
    step = np.abs(q1 - q0)
    moved = np.linalg.norm(centres[1] - centres[0], axis=-1)
    assert np.all(moved <= step @ levers + 1e-9)
    assert (moved / np.maximum(step @ levers, 1e-12)).max() > 0.5, 'the bound is not loose'
    first, second, _ = robot.spheres.self_collision_sphere_pairs()
    relative = [c[:, first] - c[:, second] for c in centres]
    change = np.linalg.norm(relative[1] - relative[0], axis=-1).max(axis=1)
    assert np.all(change <= step @ self_levers + 1e-9)


def test_a_contact_between_checked_steps_is_caught_by_the_sweep(robot, kinematics):
    """The hand swings through a small block at an unchecked step only."""
    dt = time_steps(8, 0.15, 8, 0.15)
    q0 = torch.as_tensor(robot.ready)
    accelerations = torch.zeros(1, 8, robot.dof, dtype=torch.float64)
    accelerations[0, 0, 0] = 5.0 / 0.15  # joint 1 at 5 rad/s: the hand moves 0.2 m a step
    rollout = integrate(q0, torch.zeros_like(q0), accelerations, dt)
    rollout.kinematics = kinematics(rollout.q.reshape(-1, robot.dof), jacobian=False)
    hand = kinematics.link_poses(rollout.q[0], ['panda_hand_tcp'])[1][:, 0].numpy()  # (8, 3)
    block = hand[2] + np.stack(np.meshgrid(*[np.linspace(-0.01, 0.01, 5)] * 3), -1).reshape(-1, 3)
    scene = SceneCollisionCost(SceneCollisionSettings(1.0, 'binary', 0.0, 'nearest'), kinematics)
    scene.set_grid(DistanceGrid.from_points(block, (-1.0, -1.0, -0.2), (1.2, 1.0, 1.2), 0.01))
    steps = CollisionSteps(kinematics)
    every, owner_all = steps(rollout, 8, 1)
    assert scene(every)[:, owner_all][0].tolist() == [0, 0, 1, 0, 0, 0, 0, 0]
    checked, owner = steps(rollout, 1, 3)
    assert steps.layout(8, 1, 3)[0].tolist() == [0, 3, 6, 7]
    assert scene(checked)[:, owner][0, 2] == 1, 'the sweep catches the block between checks'
    unswept = dataclasses.replace(checked, sphere_inflation=torch.zeros(()))
    assert scene(unswept)[:, owner][0].sum() == 0, 'without the sweep it slips through'


def test_a_batch_of_rollouts_gets_each_rollouts_own_checked_steps(robot, kinematics):
    """K rollouts at once (the planner's batch-last layout) equal each rollout alone."""
    dt = time_steps(12, 0.02, 6, 0.1)
    q0 = torch.as_tensor(robot.ready)
    accelerations = torch.as_tensor(np.random.default_rng(3).normal(0.0, 4.0, (5, 12, robot.dof)))
    steps = CollisionSteps(kinematics)

    def checked_steps(qdd):
        rollout = integrate(q0, torch.zeros_like(q0), qdd, dt)
        rollout.kinematics = kinematics(rollout.q.reshape(-1, robot.dof), jacobian=False,
                                        spheres=False)
        return steps(rollout, 3, 2)[0]

    batch = checked_steps(accelerations)
    assert batch.shape == (5, 8), 'steps 0-2, 4, 6, 8, 10 and the last'
    assert batch.sphere_inflation.shape == (40, len(robot.spheres.link))
    for k in range(5):
        alone = checked_steps(accelerations[k:k + 1])
        rows = slice(8 * k, 8 * k + 8)
        torch.testing.assert_close(batch.q[k], alone.q[0])
        torch.testing.assert_close(batch.kinematics.sphere_centers[rows],
                                   alone.kinematics.sphere_centers)
        torch.testing.assert_close(batch.sphere_inflation[rows], alone.sphere_inflation)
        torch.testing.assert_close(batch.self_inflation[k], alone.self_inflation[0])
    assert batch.self_inflation[:, 3:7].min() > 0, 'steps 4-10 stand for their neighbours'
    assert batch.self_inflation[:, [0, 1, 2, 7]].max() == 0, 'the others only for themselves'


def test_the_planner_plans_with_a_collision_step_stride(robot):
    settings = updated(MPPISettings.defaults(), {
        'num_particles': 40, 'collision_step_stride': 2}, start_up=True)
    planner = Planner(settings, dataclasses.replace(CollisionSettings.defaults(),
                                                    compile_kernels=False), robot)
    block = DistanceGrid.from_points(np.array([[0.45, 0.0, 0.4]]), (-1.0, -1.0, -0.2),
                                     (1.2, 1.0, 1.2), 0.02)
    planner.set_scene(block.distances, block.lower, block.resolution, block.occupied)
    planner.controller.set_goal([0.4, 0.3, 0.4], [1.0, 0.0, 0.0, 0.0])
    zeros = np.zeros(robot.dof)
    plan = planner.step(1.0, robot.ready, zeros, zeros)
    assert {'self_collision', 'scene_collision'} <= set(plan.costs)
    assert np.isfinite(plan.total_cost)
