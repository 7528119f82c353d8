"""Closed-loop behaviour of the MPPI core in the kinematic harness (no ROS, no MuJoCo)."""

import numpy as np
import pytest
from storm_ros.bag.reaching_metrics import goal_errors, overshoot
from storm_ros.data import load_yaml
from storm_ros.mpc.harness import KinematicHarness
from storm_ros.mpc.mppi_controller import MPPIController
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.robot.transforms import quat_xyzw_to_matrix
from storm_ros.settings import updated

GOALS = load_yaml('config/reaching_goals.yaml')['goals']
POSITION_TOLERANCE = 1e-3  # m
QUATERNION_TOLERANCE = 0.1  # %, 100 (1 - |<q, q_goal>|)


def converged_for(seconds, goal):
    """Stop condition: both errors inside tolerance for ``seconds`` in a row."""
    steps = int(round(seconds / MPPISettings.defaults().control_period))
    inside = []

    def stop_when(position, quaternion, _state):
        p_error, q_error = goal_errors(position, quaternion, goal['position'],
                                       goal['orientation'])
        inside.append(p_error < POSITION_TOLERANCE and q_error < QUATERNION_TOLERANCE)
        return len(inside) >= steps and all(inside[-steps:])
    return stop_when


def assert_within_limits(robot, trace):
    q, qd = trace['q'], trace['qd']
    assert robot.limits.within_position(q).all(), 'joint position limit exceeded'
    assert (np.abs(qd) <= robot.limits.velocity).all(), 'joint velocity limit exceeded'


@pytest.mark.parametrize('index', range(len(GOALS)))
def test_reaches_goals_with_large_orientation_changes(robot, index):
    goal = GOALS[index]
    controller = MPPIController(robot)
    controller.set_goal(goal['position'], goal['orientation'])
    harness = KinematicHarness(controller, robot.ready)
    trace = harness.run(6.0, stop_when=converged_for(0.2, goal)).arrays()
    position_error, quaternion_error = goal_errors(
        trace['ee_position'][-1], trace['ee_quaternion'][-1], goal['position'],
        goal['orientation'])
    assert trace['time'][-1] <= 6.0 + 1e-9
    assert position_error < POSITION_TOLERANCE, f'{position_error * 1e3:.2f} mm'
    assert quaternion_error < QUATERNION_TOLERANCE, f'{quaternion_error:.3f} %'
    assert_within_limits(robot, trace)


def tool_axis_tilt_deg(quaternions):
    """Angle (T,) between the tool z axis and the downward vertical, degrees."""
    z_axis = quat_xyzw_to_matrix(quaternions)[..., :, 2]
    return np.degrees(np.arccos(np.clip(-z_axis[..., 2], -1.0, 1.0)))


def test_tool_axis_constraint_keeps_the_tool_vertical(robot):
    # Only the tool z axis counts, at 2.5x the default orientation weight. Much
    # higher (measured: 300) and the linear-norm cone of the tilt term pins the
    # arm, as every sample tilts a little.
    settings = updated(MPPISettings.defaults(), {'cost.pose.orientation_weight': 50.0,
                                                 'cost.pose.orientation_axis_weights':
                                                 [0.0, 0.0, 1.0]})
    controller = MPPIController(robot, settings)
    harness = KinematicHarness(controller, robot.ready)
    start, down = robot.ee_pose(robot.ready)
    assert tool_axis_tilt_deg(down) < 1e-6
    goal = {'position': start + np.array([0.15, 0.25, -0.15]), 'orientation': down}
    controller.set_goal(goal['position'], goal['orientation'])
    trace = harness.run(6.0).arrays()
    tilt = tool_axis_tilt_deg(trace['ee_quaternion'])
    assert tilt.max() < 2.0, f'tool tilted {tilt.max():.2f} deg'
    final_error = np.linalg.norm(trace['ee_position'][-1] - goal['position'])
    assert final_error < POSITION_TOLERANCE, f'{final_error * 1e3:.2f} mm'
    assert_within_limits(robot, trace)


OVERSHOOT_GOALS = load_yaml('config/overshoot_goals.yaml')['goals']
"""Position-only reaches from the ready pose (also the evaluation's `translations`)."""

PAPER_SHORT_HORIZON = next(
    row['parameters'] for row in
    load_yaml('config/evaluation.yaml')['ablations']['stop_cost_translations']['rows']
    if row['label'] == '0.6 s paper stop 100')
"""The paper's costs and sampler (no velocity damping, no braking particle) over 30 steps
of 0.02 s; the cell's row of it."""


def overshoots(robot, settings, goals=OVERSHOOT_GOALS) -> np.ndarray:
    """Return the overshoot (m) of 4 s reaches from the ready pose to each of ``goals``."""
    result = []
    for goal in goals:
        controller = MPPIController(robot, settings)
        controller.set_goal(goal['position'], goal['orientation'])
        trace = KinematicHarness(controller, robot.ready).run(4.0).arrays()
        result.append(overshoot(np.linalg.norm(trace['ee_position'] - goal['position'],
                                               axis=1)))
    return np.array(result)


def test_arrives_without_overshoot(robot):
    largest = overshoots(robot, MPPISettings.defaults()).max()
    assert largest < 2e-3, f'overshoot {largest * 1e3:.2f} mm'


def test_stop_cost_prevents_overshoot_at_a_short_horizon(robot):
    # Paper section 5.2.4: the stop cost lets the arm stop at the goal even with a
    # short horizon. There, with the paper's terms alone, it is the only one that
    # brakes; at the defaults the damping and the braking particle also do, and
    # switching it off changes little (docs/results.md). The first three goals keep the
    # suite short; on all six the medians were 3.2 mm with it and 20.8 mm without.
    goals = OVERSHOOT_GOALS[:3]
    paper = updated(MPPISettings.defaults(), PAPER_SHORT_HORIZON)
    with_stop = np.median(overshoots(robot, paper, goals))
    without_stop = np.median(overshoots(robot, updated(paper, {'cost.stop.weight': 0.0}),
                                        goals))
    assert without_stop > 3 * with_stop, (
        f'median overshoot without the stop cost {without_stop * 1e3:.2f} mm, with it '
        f'{with_stop * 1e3:.2f} mm')
