"""Goal validation of the planner: a bad goal is refused and the previous one stays."""

import math

import numpy as np
import pytest
from storm_ros.mpc.goal import (
    GOAL_FOREIGN_STAMP, GOAL_NOW, GOAL_WAITS, GoalError, GoalSchedule, validate_goal)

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


def test_a_goal_stamped_ahead_waits_for_the_first_state_at_its_stamp():
    schedule = GoalSchedule(max_lead=3600.0)
    assert schedule.offer(0.0, 'unstamped', newest_state=1.0) == GOAL_NOW
    assert schedule.offer(0.99, 'stamped before the newest state', newest_state=1.0) == GOAL_NOW
    assert schedule.offer(1.2, 'first', newest_state=1.0) == GOAL_WAITS
    assert schedule.offer(1.3, 'second', newest_state=1.0) == GOAL_WAITS  # replaces 'first'
    assert schedule.due(1.29) is None
    assert schedule.due(1.3) == 'second'
    assert schedule.due(1.4) is None, 'taken once'


def test_a_goal_at_once_cancels_a_waiting_one():
    schedule = GoalSchedule(max_lead=3600.0)
    assert schedule.offer(2.0, 'later', newest_state=1.0) == GOAL_WAITS
    assert schedule.offer(0.0, 'now', newest_state=1.0) == GOAL_NOW
    assert schedule.due(2.0) is None


def test_a_stamp_from_another_time_base_takes_effect_at_once():
    schedule = GoalSchedule(max_lead=3600.0)
    wall = 1.8e9  # a sender on the system clock, the cell on sim time
    assert schedule.offer(wall, 'goal', newest_state=12.0) == GOAL_FOREIGN_STAMP
    assert schedule.waiting is None
    # Before the first state the time base is unknown: the goal waits, then comes at once.
    assert schedule.offer(wall, 'early goal', newest_state=None) == GOAL_WAITS
    assert schedule.due(0.01) == 'early goal'
