"""Goal validation of the planner (DESIGN.md section 7)."""

import math

import numpy as np
import pytest
from storm_ros.mpc.goal import GoalError, validate_goal

SHOULDER = [0.0, 0.0, 0.333]
DOWN = [1.0, 0.0, 0.0, 0.0]


def check(position, quaternion=DOWN, frame='panda_link0'):
    return validate_goal(position, quaternion, frame, 'panda_link0', SHOULDER, 0.95)


def test_a_good_goal_comes_back_with_a_unit_quaternion():
    position, quaternion = check([0.5, 0.0, 0.2], [2.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(position, [0.5, 0.0, 0.2])
    np.testing.assert_allclose(quaternion, DOWN)
    assert check([0.5, 0.0, 0.2], frame='')[0] is not None


@pytest.mark.parametrize('kind, goal', [
    ('values', {'position': [math.nan, 0.0, 0.2]}),
    ('values', {'position': [0.5, 0.0, 0.2], 'quaternion': [math.inf, 0.0, 0.0, 1.0]}),
    ('quaternion', {'position': [0.5, 0.0, 0.2], 'quaternion': [0.0, 0.0, 0.0, 0.0]}),
    ('frame', {'position': [0.5, 0.0, 0.2], 'frame': 'world'}),
    ('reach', {'position': [3.0, 0.0, 0.3]}),
])
def test_bad_goals_are_refused_with_their_kind(kind, goal):
    with pytest.raises(GoalError) as refused:
        check(**goal)
    assert refused.value.kind == kind
    assert str(refused.value)
