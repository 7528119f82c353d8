"""Self-colliding targets in the kinematic closed loop (paper Table 3)."""

from conftest import controller_with_self_collision
import numpy as np
import pytest
from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.data import load_yaml
from storm_ros.mpc.harness import KinematicHarness
import torch

TARGETS = load_yaml('config/self_collision_targets.yaml')['targets']
DURATION = 4.0  # s of simulated time per target


def steps_in_self_collision(robot, weight, target, stop_at_first=False):
    """Run the target with collision weight ``weight``; count the steps in self-collision."""
    controller = controller_with_self_collision(robot, {'cost.self_collision.weight': weight})
    controller.set_goal(target['position'], target['quaternion_xyzw'])
    harness = KinematicHarness(controller, robot.ready)
    exact = AnalyticSelfCollision(robot, dtype=torch.float64)
    colliding = []

    def stop_when(_position, _quaternion, state):
        colliding.append(float(exact.penetration(torch.as_tensor(state.q[None]))[0]) > 0)
        return stop_at_first and colliding[-1]
    trace = harness.run(DURATION, stop_when=stop_when).arrays()
    return int(np.sum(colliding)), trace


@pytest.mark.parametrize('index', range(len(TARGETS)))
def test_self_collision_cost_keeps_the_arm_out_of_self_collision(robot, index):
    count, trace = steps_in_self_collision(robot, 50.0, TARGETS[index])
    assert count == 0, f'{count} steps in self-collision with weight 50'
    assert robot.limits.within_position(trace['q']).all()


KEPT_OUT_BY_THE_JOINT_LIMITS = (1,)
"""Targets whose every solution holds joint 4 about 60 % into its soft band, so the
joint-limit term alone keeps the arm out of self-collision (measured with weight 0)."""


@pytest.mark.parametrize('index', [i for i in range(len(TARGETS))
                                   if i not in KEPT_OUT_BY_THE_JOINT_LIMITS])
def test_without_the_cost_the_arm_enters_self_collision(robot, index):
    count, _ = steps_in_self_collision(robot, 0.0, TARGETS[index], stop_at_first=True)
    assert count > 0, 'weight 0 never reached self-collision'
