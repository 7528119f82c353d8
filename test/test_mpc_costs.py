"""Cost terms of the MPPI core against hand-computed values."""

import numpy as np
import pytest
from storm_ros.mpc.costs.joint_limits import joint_limit_cost, soft_bounds
from storm_ros.mpc.costs.manipulability import manipulability, manipulability_cost
from storm_ros.mpc.costs.pose import PoseCost, PoseSettings
from storm_ros.mpc.costs.stop import stop_cost
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.mpc.schedule import time_steps, time_to_end
from storm_ros.robot.transforms import quat_xyzw_to_matrix
import torch


def pose12(rotation, position):
    """Stack rotations (B, 3, 3) and positions (B, 3) into pose12 rows (B, 12)."""
    rotation = torch.as_tensor(np.asarray(rotation), dtype=torch.float64)
    position = torch.as_tensor(np.asarray(position), dtype=torch.float64)
    return torch.cat([rotation.reshape(-1, 9), position.reshape(-1, 3)], 1)


def rot_z(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


@pytest.fixture
def pose_cost(robot):
    """Return the Eq 1 cost of poses (B, 12) from alpha_p (two weights), alpha1, alpha2, a norm."""
    cost = PoseCost(MPPISettings.defaults().cost.pose, robot.kinematics(dtype=torch.float64))
    cost.set_goal([0.5, 0.0, 0.3], rot_z(0.3))

    def evaluate(poses, position, orientation, orientation_axes, position_axes, norm):
        cost.settings = PoseSettings(position, orientation, position_axes, orientation_axes,
                                     norm)
        return cost.pose_cost(poses)
    return evaluate


def test_pose_cost_is_zero_at_the_goal(pose_cost):
    at_goal = pose12(rot_z(0.3)[None], [[0.5, 0.0, 0.3]])
    for norm in ('squared', 'linear', 'axis_angle'):
        value = pose_cost(at_goal, 150.0, 20.0, [1, 1, 1], [1, 1, 1], norm)
        assert value.item() == pytest.approx(0.0, abs=1e-12)


def test_pose_cost_position_term_in_goal_frame(pose_cost):
    # 3 cm along the goal's x axis and 4 cm along z: the goal frame is rotated about z.
    offset = rot_z(0.3) @ np.array([0.03, 0.0, 0.04])
    pose = pose12(rot_z(0.3)[None], [np.array([0.5, 0.0, 0.3]) + offset])
    squared = pose_cost(pose, 150.0, 20.0, [1, 1, 1], [2, 1, 3], 'squared')
    assert squared.item() == pytest.approx(150.0 * (2 * 0.03 ** 2 + 3 * 0.04 ** 2))
    linear = pose_cost(pose, 150.0, 20.0, [1, 1, 1], [1, 1, 1], 'linear')
    assert linear.item() == pytest.approx(150.0 * 0.05)
    ignored = pose_cost(pose, 150.0, 20.0, [1, 1, 1], [0, 1, 0], 'squared')
    assert ignored.item() == pytest.approx(0.0, abs=1e-12)


def test_pose_cost_rotation_term(pose_cost):
    # Rotating by a about the goal z axis: E = I - Rz(a), row norms 2(1-cos a), 2(1-cos a), 0.
    angle = 0.2
    pose = pose12((rot_z(0.3) @ rot_z(angle))[None], [[0.5, 0.0, 0.3]])
    row = 2 * (1 - np.cos(angle))
    value = pose_cost(pose, 150.0, 20.0, [1, 2, 5], [1, 1, 1], 'squared')
    assert value.item() == pytest.approx(20.0 * (1 + 2) * row)
    # A tool-axis weight only: rotation about that same axis costs nothing.
    axis_only = pose_cost(pose, 150.0, 20.0, [0, 0, 1], [1, 1, 1], 'squared')
    assert axis_only.item() == pytest.approx(0.0, abs=1e-12)
    tilted = pose12((rot_z(0.3) @ quat_xyzw_to_matrix([np.sin(0.1), 0, 0, np.cos(0.1)]))[None],
                    [[0.5, 0.0, 0.3]])
    assert pose_cost(tilted, 150.0, 20.0, [0, 0, 1], [1, 1, 1], 'squared').item() > 1e-3


def test_axis_angle_norm_keeps_its_slope_at_a_half_turn(pose_cost):
    def cost(angle, norm):
        pose = pose12((rot_z(0.3) @ rot_z(angle))[None], [[0.5, 0.0, 0.3]])
        return pose_cost(pose, 150.0, 20.0, [1, 2, 5], [1, 1, 1], norm).item()
    # About the goal z axis both tool x and y axes turn by the angle: c_phi = (1 + 2) a^2.
    for angle in (0.2, 2.0, 3.0):
        assert cost(angle, 'axis_angle') == pytest.approx(20.0 * np.sqrt(3) * angle)
    # Near the goal the chord is the angle: 'axis_angle' is 'linear' there.
    assert cost(1e-3, 'axis_angle') == pytest.approx(cost(1e-3, 'linear'), rel=1e-6)
    # Near a half turn the chord is nearly flat, the angle is not.
    linear_slope = cost(3.1, 'linear') - cost(3.0, 'linear')
    angle_slope = cost(3.1, 'axis_angle') - cost(3.0, 'axis_angle')
    assert angle_slope > 10 * linear_slope > 0


def test_stop_cost():
    dt = time_steps(30, 0.02, 15, 0.2)
    time_left = time_to_end(dt)
    assert time_left[0].item() == pytest.approx(float(dt.sum()))
    assert time_left[-1].item() == pytest.approx(0.2)
    limit = torch.tensor([2.0, 1.0])
    qd = torch.zeros(1, 30, 2, dtype=torch.float64)
    assert stop_cost(qd, time_left, limit).abs().max().item() == 0.0
    qd[0, -1] = torch.tensor([0.5, -0.5])  # last step: limit = qdd_max * 0.2 s
    expected = (0.5 - 2.0 * 0.2) ** 2 + (0.5 - 1.0 * 0.2) ** 2
    cost = stop_cost(qd, time_left, limit)
    assert cost[0, -1].item() == pytest.approx(expected)
    assert cost[0, :-1].abs().max().item() == 0.0


def test_joint_limit_back_off_moves_the_position_bounds_not_the_band():
    lower, upper = torch.tensor([-1.0, 0.0]), torch.tensor([1.0, 2.0])
    soft_upper = soft_bounds(lower, upper, 0.1)[1]
    q = torch.stack([soft_upper - 0.06, soft_upper - 0.04])[None]  # (1, 2 steps, 2 joints)
    cost = joint_limit_cost(q, torch.zeros_like(q), lower, upper, torch.tensor([2.0, 2.0]), 0.1,
                            back_off=0.05)
    # the second step is 0.01 rad past the tightened bounds of both joints, bands 0.2 rad
    assert cost[0].tolist() == pytest.approx([0.0, 0.05 * 2 ** 0.5], rel=1e-5)


def test_joint_limit_cost_is_in_units_of_the_soft_band():
    lower, upper = torch.tensor([-1.0, 0.0]), torch.tensor([1.0, 2.0])
    position = soft_bounds(lower, upper, 0.1)
    assert torch.allclose(position[0], torch.tensor([-0.8, 0.2]))
    velocity = torch.tensor([2.0, 2.0])
    q = torch.tensor([[[0.0, 1.0], [0.9, 1.0], [0.0, 0.1], [1.0, 1.0], [0.9, 0.1]]])
    qd = torch.zeros_like(q)
    qd[0, 0, 1] = 1.7
    cost = joint_limit_cost(q, qd, lower, upper, velocity, 0.1)
    # bands: 0.2 rad (positions), 0.4 rad/s (velocities); 1 at the hard limit; the
    # 2-norm over the joints
    assert cost[0].tolist() == pytest.approx([0.1 / 0.4, 0.5, 0.5, 1.0, 0.5 * 2 ** 0.5])
    inside = joint_limit_cost(torch.zeros(1, 1, 2) + torch.tensor([0.0, 1.0]),
                              torch.zeros(1, 1, 2), lower, upper, velocity, 0.1)
    assert inside.item() == 0.0


def test_manipulability_matches_linalg(robot):
    rng = np.random.default_rng(0)
    q = torch.tensor(rng.uniform(robot.limits.lower, robot.limits.upper, (300, 7)))
    jacobian = robot.kinematics(dtype=torch.float64)(q, spheres=False).jacobian
    expected = torch.linalg.det(jacobian @ jacobian.transpose(1, 2)).clamp(min=0).sqrt()
    ours = manipulability(jacobian.permute(1, 2, 0).contiguous())
    torch.testing.assert_close(ours, expected, atol=1e-9, rtol=1e-6)
    cost = manipulability_cost(ours, 0.05)
    torch.testing.assert_close(cost, torch.relu(1 - expected / 0.05), atol=1e-7, rtol=0)
    assert (cost[expected >= 0.05] == 0).all() and (cost[expected < 0.05] > 0).all()


def test_manipulability_of_a_singular_jacobian_is_zero():
    jacobian = torch.zeros(6, 7, 1, dtype=torch.float64)
    jacobian[0, 0] = jacobian[1, 1] = jacobian[2, 2] = 1.0  # rank 3
    assert manipulability(jacobian).item() == pytest.approx(0.0, abs=1e-6)
    assert manipulability_cost(manipulability(jacobian), 0.05).item() == pytest.approx(1.0)
