"""The self-colliding goal poses of the closed-loop check (paper Table 3) really are."""

import numpy as np
import pytest
from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.collision.targets import ik_solutions, POSITION_TOLERANCE, ROTATION_TOLERANCE
from storm_ros.data import load_yaml
from storm_ros.robot.transforms import quat_xyzw_to_matrix
import torch

TARGETS = load_yaml('config/self_collision_targets.yaml')
MIN_DEPTH = 0.005  # m: every IK solution penetrates at least this much
pytestmark = pytest.mark.usefixtures('one_thread')


@pytest.fixture(scope='module')
def analytic(robot):
    return AnalyticSelfCollision(robot, dtype=torch.float64)


def test_file_holds_five_goals_in_the_base_frame(robot):
    assert TARGETS['frame'] == robot.base_link and TARGETS['link'] == robot.ee_link
    assert len(TARGETS['targets']) == 5
    for target in TARGETS['targets']:
        assert len(target['position']) == 3
        assert np.linalg.norm(target['quaternion_xyzw']) == pytest.approx(1.0, abs=1e-9)
        assert target['position'][2] > 0.1  # above the floor


@pytest.mark.parametrize('index', range(5))
def test_every_ik_solution_of_a_goal_is_in_self_collision(robot, analytic, index):
    target = TARGETS['targets'][index]
    position = np.array(target['position'])
    rotation = quat_xyzw_to_matrix(target['quaternion_xyzw'])
    ready = torch.tensor(robot.ready[None])
    from_ready = ik_solutions(analytic.kinematics, position, rotation, ready)
    assert len(from_ready) == 1, 'damped least squares from the ready pose reaches the goal'
    starts = torch.tensor(np.random.default_rng(index).uniform(
        robot.limits.lower, robot.limits.upper, (16, robot.dof)))
    solutions = torch.cat([from_ready, ik_solutions(analytic.kinematics, position, rotation,
                                                    starts)])
    assert robot.limits.within_position(solutions.numpy()).all()
    assert (analytic.penetration(solutions) > MIN_DEPTH).all()
    stored = torch.tensor([target['ik_from_ready']])
    result = analytic.kinematics(stored, jacobian=False, spheres=False)
    assert np.linalg.norm(result.ee_position[0].numpy() - position) < 10 * POSITION_TOLERANCE
    turn = rotation @ result.ee_rotation[0].numpy().T
    assert np.arccos(np.clip((np.trace(turn) - 1) / 2, -1, 1)) < 10 * ROTATION_TOLERANCE
    assert analytic.penetration(stored).item() > MIN_DEPTH
