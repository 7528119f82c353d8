"""Trajectory commands: sampling by time, takeover, watchdog, emulated latency (core, no ROS)."""

import dataclasses

import numpy as np
import pytest
from storm_ros.control.reference import followed, integrate_followed, JointCommand
from storm_ros.control.torque_law import (
    ACCEPTED, BRAKING, ControllerSettings, HOLDING, REJECTED, STALE, TorqueController, TRACKING)
from storm_ros.mpc.mppi_controller import Plan
from storm_ros.sim.simulated_cell import file_settings, SimulatedCell

SETTINGS = file_settings(ControllerSettings, 'controller.')


def ramp(stamp, q0, speed, acceleration, times):
    """Return a trajectory from q0 (n,) at rest: acceleration (n,) until speed, then coast."""
    times = np.asarray(times, float)
    elapsed = times - times[0]
    ramp_time = np.max(speed / acceleration)
    a = np.where(elapsed[:, None] < ramp_time - 1e-12, acceleration, 0.0)
    v = np.clip(elapsed[:, None] * acceleration, -np.abs(speed), np.abs(speed))
    q = q0 + np.where(elapsed[:, None] < ramp_time, 0.5 * acceleration * elapsed[:, None] ** 2,
                      0.5 * speed * ramp_time + speed * (elapsed[:, None] - ramp_time))
    return JointCommand(stamp, q, v, a, times)


def test_sampled_by_time_at_constant_acceleration_within_a_segment():
    command = JointCommand(1.0, [[0.0], [0.01], [0.04]], [[0.0], [1.0], [2.0]],
                           [[50.0], [50.0], [0.0]], [1.0, 1.02, 1.04])
    for t, expected in ((1.01, 0.0025), (1.02, 0.01), (1.03, 0.01 + 0.01 + 0.0025),
                        (1.05, 0.04 + 0.02)):
        assert command.desired(t)[0][0] == pytest.approx(expected)
    assert command.desired(1.03)[1][0] == pytest.approx(1.5)
    assert command.desired(1.045)[2][0] == 0.0


@pytest.mark.parametrize('fault, message', [
    ({'times': [1.0, 1.02, 1.01]}, 'strictly increasing'),
    ({'times': [0.9, 1.0, 1.1]}, 'before the stamp'),
    ({'times': [1.0, 1.1]}, '2 point times for 3 points'),
    ({'velocity': [[0.0], [np.nan], [0.0]]}, 'NaN'),
    ({'position': [[0.0, 1.0], [0.0, 1.0], [0.0, 1.0]]}, 'one value per joint'),
])
def test_malformed_trajectories_are_refused(fault, message):
    values = {'position': [[0.0], [0.0], [0.0]], 'velocity': [[0.0], [0.0], [0.0]],
              'acceleration': [[0.0], [0.0], [0.0]], 'times': [1.0, 1.1, 1.2]}
    values.update(fault)
    with pytest.raises(ValueError, match=message):
        JointCommand(1.0, **values)


def test_integration_follows_the_newest_due_command_from_another_start():
    command = JointCommand(0.0, [[0.0], [0.0], [0.0]], [[0.0], [0.0], [0.0]],
                           [[2.0], [-1.0], [0.0]], [0.0, 0.1, 0.2])
    q, qd = integrate_followed([command], [1.0], [0.5], 0.05, 0.25)
    # 0.05 s at 2, 0.1 s at -1, 0.05 s at 0 from qd 0.5.
    assert qd[0] == pytest.approx(0.5 + 0.1 - 0.1)
    expected = 1.0 + (0.5 * 0.05 + 0.5 * 2 * 0.05 ** 2) + (0.6 * 0.1 - 0.5 * 0.1 ** 2) + 0.5 * 0.05
    assert q[0] == pytest.approx(expected)
    newer = JointCommand(0.1, [[0.0]], [[0.0]], [[4.0]], [0.15])
    assert followed([command, newer], 0.149) is command
    assert followed([command, newer], 0.15) is newer
    _, qd = integrate_followed([command, newer], [0.0], [0.0], 0.05, 0.25)
    assert qd[0] == pytest.approx(0.05 * 2 - 0.05 * 1 + 0.1 * 4), 'newer from 0.15 s on'


def controller_at(robot, **changes):
    controller = TorqueController(robot.limits, dataclasses.replace(SETTINGS, **changes), 1e-3)
    controller.reset(0.0, robot.ready, np.zeros(robot.dof))
    return controller


def test_a_newer_trajectory_takes_over_at_its_first_point_without_a_jump(robot):
    controller = controller_at(robot)
    times = 0.02 * np.arange(20)
    speed, acceleration = np.full(robot.dof, 0.3), np.full(robot.dof, 3.0)
    first = ramp(0.0, robot.ready, speed, acceleration, times)
    assert controller.submit(0.0, first) == ACCEPTED
    # Planned from the state at 0.06 s for 0.11 s: the same motion, from a later start.
    later = 0.11 + times
    second = JointCommand(0.06, *map(np.array, zip(*(first.desired(t) for t in later))), later)
    assert controller.submit(0.07, second) == ACCEPTED
    assert controller.pending == [second], 'not due yet: the first one still drives'
    tau = []
    desired = []
    for k in range(70, 200):
        t = k * 1e-3
        desired.append(np.concatenate(controller.desired(t)[:2]))
        tau.append(controller.compute(t, desired[-1][:7], desired[-1][7:], np.eye(7),
                                      np.zeros(7)))
        assert controller.command is (first if t < 0.11 - 1e-9 else second)
    steps = np.abs(np.diff(desired, axis=0))
    assert steps[:, :7].max() < 1e-3 * 0.31 + 1e-6, 'position moves at most speed x 1 ms'
    assert steps[:, 7:].max() < 3.0 * 1e-3 + 1e-6, 'velocity moves at most qdd x 1 ms'
    switch = 110 - 70
    torque_steps = np.abs(np.diff(tau, axis=0))[switch - 5:switch + 5]
    assert torque_steps.max() < 1e-6, 'no torque step at the takeover'


def test_stale_and_out_of_order_trajectories_are_ignored(robot):
    controller = controller_at(robot)
    zero = np.zeros(robot.dof)
    newer = JointCommand(0.05, robot.ready, zero, zero)
    assert controller.submit(0.06, newer) == ACCEPTED
    assert controller.submit(0.07, JointCommand(0.04, robot.ready + 0.1, zero, zero)) == STALE
    timeout = SETTINGS.trajectory_timeout
    late = JointCommand(0.1, robot.ready, zero, zero)
    assert controller.submit(0.1 + timeout + 0.001, late) == STALE, 'past its usable end'
    beyond = JointCommand(0.1, np.vstack([robot.ready, robot.limits.upper + 0.1]),
                          np.zeros((2, 7)), np.zeros((2, 7)), [0.1, 0.1 + timeout / 2])
    assert controller.submit(0.1, beyond) == REJECTED, 'a usable point beyond the limits'
    assert controller.state == BRAKING and controller.command is None


def test_brakes_within_limits_at_the_usable_end_of_a_trajectory(robot):
    cell = SimulatedCell.from_files(robot)
    speed, acceleration = np.full(robot.dof, 0.5), np.full(robot.dof, 5.0)
    speed[1::2] *= -1
    acceleration[1::2] *= -1
    times = 0.02 * np.arange(100)
    assert cell.submit(ramp(0.0, robot.ready, speed, acceleration, times)) == ACCEPTED
    timeout = cell.controller.settings.trajectory_timeout
    velocities, braked_at = [], None
    while cell.time < timeout + 1.0:
        velocities.append(cell.simulator.arm_velocity.copy())
        step_time = cell.time
        cell.step()
        if cell.controller.state != TRACKING and braked_at is None:
            braked_at = step_time
    assert braked_at == pytest.approx(timeout + 0.001, abs=1e-9), 'the first step past the end'
    velocities = np.array(velocities)
    assert np.abs(velocities[round(timeout * 1e3) - 5]) == pytest.approx(0.5, abs=0.02)
    qdd = np.diff(velocities, axis=0) / 1e-3
    braking = qdd[round(timeout * 1e3):]
    limit = cell.controller.settings.brake_deceleration * robot.limits.acceleration
    assert np.all(np.abs(braking) <= 1.4 * limit), 'braking within the limits'
    assert cell.controller.state == HOLDING and np.abs(velocities[-1]).max() < 1e-3
    assert cell.counters['limit_violation'] == 0


def test_lockstep_latency_delivers_commands_later(robot):
    cell = SimulatedCell.from_files(robot)
    with pytest.raises(ValueError, match='whole number'):
        cell.latency = 0.0005
    cell.latency = 0.03
    zero = np.zeros(robot.dof)
    target = robot.ready + 0.05
    assert cell.submit(JointCommand(0.0, target, zero, zero)) is None, 'in transit'
    assert cell.command_ready(), 'the lockstep gate opens on receipt'
    while cell.time < 0.03 - 1e-9:
        cell.step()
        assert cell.controller.state == HOLDING
    cell.step()
    assert cell.controller.state == TRACKING and cell.counters[ACCEPTED] == 1


def test_start_errors_are_the_end_effector_offsets_at_each_takeover(robot):
    cell = SimulatedCell.from_files(robot)
    zero = np.zeros(robot.dof)
    expected = []
    for offset in (0.0, 0.02, 0.05):
        target = robot.ready + offset
        assert cell.submit(JointCommand(cell.time, target, zero, zero)) == ACCEPTED
        expected.append(np.linalg.norm(robot.ee_frame(target)[1]
                                       - robot.ee_frame(cell.simulator.arm_position)[1]))
        for _ in range(10):
            cell.step()
    assert expected[-1] > 0.01
    np.testing.assert_allclose(cell.start_errors(), expected, rtol=0, atol=1e-9)


def test_a_plan_as_a_trajectory_has_no_step_at_its_knots():
    """Plan.trajectory: point 0 at the plan's state, the mean's velocities at the knots."""
    rng = np.random.default_rng(3)
    n, h = 7, 6
    step_times = np.cumsum(rng.uniform(0.01, 0.1, size=h))
    plan = Plan(time=2.0, q=rng.normal(size=n), qd=rng.normal(size=n), qdd=rng.normal(size=n),
                ee_position=np.zeros(3), ee_quaternion=np.array([0.0, 0.0, 0.0, 1.0]),
                step_times=step_times, mean_q=rng.normal(size=(h, n)),
                mean_qd=rng.normal(size=(h, n)), mean_qdd=rng.normal(size=(h, n)),
                best_ee_positions=np.zeros((1, h, 3)), costs={}, total_cost=0.0)
    command = plan.command(1.99)
    times, position, velocity, acceleration = plan.trajectory()
    np.testing.assert_allclose(times, np.concatenate([[2.0], 2.0 + step_times]))
    np.testing.assert_array_equal(position[0], plan.q)
    np.testing.assert_array_equal(velocity, np.vstack([plan.qd, plan.mean_qd]))
    np.testing.assert_array_equal(acceleration[:h], plan.mean_qdd)
    for knot, (q, qd) in enumerate(zip(position[1:], velocity[1:]), start=1):
        q_before, _, qdd_before = command.desired(times[knot] - 1e-7)
        np.testing.assert_allclose(q_before, q, atol=1e-6)
        np.testing.assert_array_equal(qdd_before, plan.mean_qdd[knot - 1])
        assert np.allclose(command.desired(times[knot])[:2], (q, qd), atol=1e-12)
