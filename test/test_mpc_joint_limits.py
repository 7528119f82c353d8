"""The joint-limit term's back-off in the kinematic closed loop (paper Table 4)."""

from conftest import controller_with_self_collision
import numpy as np
import pytest
from storm_ros.data import load_yaml
from storm_ros.mpc.costs.joint_limits import soft_bounds
from storm_ros.mpc.harness import KinematicHarness
from storm_ros.mpc.mppi_settings import MPPISettings

TARGET = load_yaml('config/self_collision_targets.yaml')['targets'][1]
"""Every solution of this target holds joint 4 about 60 % into its soft band: the
arm comes to rest with joint 4 against its soft limit (measured with weight 0)."""
DURATION = 2.5  # s of simulated time: joint 4 arrives at its soft limit after about 1.3 s


def deepest_excess(robot, back_off: float) -> tuple[float, int]:
    """Return the largest signed excess (rad) of a joint over its soft limits, steps beyond."""
    controller = controller_with_self_collision(robot, {'cost.joint_limits.weight': 500.0,
                                                        'cost.joint_limits.back_off': back_off})
    controller.set_goal(TARGET['position'], TARGET['quaternion_xyzw'])
    q = KinematicHarness(controller, robot.ready).run(DURATION).arrays()['q']
    lower, upper = soft_bounds(robot.limits.lower, robot.limits.upper,
                               controller.settings.cost.joint_limits.margin)
    excess = np.maximum(lower - q, q - upper).max(axis=1)
    return float(excess.max()), int(np.sum(excess > 0))


def test_the_back_off_keeps_the_plan_inside_the_soft_limits(robot, one_thread):
    back_off = MPPISettings.defaults().cost.joint_limits.back_off
    assert back_off > 0
    with_it, steps_beyond = deepest_excess(robot, back_off)
    without, _ = deepest_excess(robot, 0.0)
    # Without it the plan rests on Eq 3's kink and noise carries it across by a
    # fraction of a mrad (10 steps beyond, 0.13 mrad, measured); with it the arm
    # rests about the back-off inside.
    assert steps_beyond == 0 and with_it < -back_off / 2, f'{with_it * 1e3:.3f} mrad'
    assert without > -back_off / 2, f'{without * 1e3:.3f} mrad without the back-off'
    assert with_it == pytest.approx(-back_off, abs=back_off / 2)
