"""Eq 8 torque law and watchdog, closed loop on the MuJoCo cell (core, no ROS)."""

import dataclasses

import numpy as np
import pytest
from storm_ros.control.reference import BrakingReference, JointCommand
from storm_ros.control.torque_law import (
    ACCEPTED, BRAKING, ControllerSettings, HOLDING, REJECTED, STALE, TorqueController, TRACKING)
from storm_ros.sim.simulated_cell import file_settings, SimulatedCell


def make_cell(robot, **controller_changes):
    """Build the default cell; record watchdog transitions in cell.log as (time, state, text)."""
    log = []
    controller = dataclasses.replace(file_settings(ControllerSettings, 'controller.'),
                                     **controller_changes)
    cell = SimulatedCell.from_files(robot, lambda state, text: log.append(
        (cell.time, state, text)), controller=controller)
    cell.log = log
    return cell


def sinusoid(robot, amplitude=0.3, frequency=0.5):
    """Return the reference t -> (q, qd, qdd) (n,) each: ready + A (1 - cos wt) on every joint."""
    centre, omega = robot.ready, 2 * np.pi * frequency
    amplitude = np.full(robot.dof, amplitude)
    assert robot.limits.within_position(centre + 2 * amplitude)

    def reference(t):
        return (centre + amplitude * (1 - np.cos(omega * t)),
                amplitude * omega * np.sin(omega * t), amplitude * omega ** 2 * np.cos(omega * t))
    return reference


def run(cell, seconds, reference=None, until=np.inf):
    """
    Step the cell for ``seconds``; command ``reference`` at every tick before ``until``.

    Returns true positions, velocities (steps, n) before each step and the
    applied torques (steps, n).
    """
    positions, velocities, torques = [], [], []
    for _ in range(round(seconds / cell.simulator.timestep)):
        if reference is not None and cell.at_tick() and cell.time < until - 1e-9:
            assert cell.submit(JointCommand(cell.time, *reference(cell.time))) == ACCEPTED
        positions.append(cell.simulator.position)
        velocities.append(cell.simulator.velocity)
        cell.step()
        torques.append(cell.simulator.torque.copy())
    return np.array(positions), np.array(velocities), np.array(torques)


def assert_within_torque_limits(robot, torques, start_torque):
    """Assert |tau| <= effort and |dtau| <= effort_rate * 1 ms at every step."""
    assert np.all(np.abs(torques) <= robot.limits.effort + 1e-9)
    steps = np.diff(np.vstack([start_torque, torques]), axis=0)
    assert np.all(np.abs(steps) <= robot.limits.effort_rate * 1e-3 + 1e-9)


def test_tracks_a_sinusoid_on_every_joint(robot):
    cell = make_cell(robot)
    reference = sinusoid(robot)
    start_torque = cell.simulator.torque.copy()
    positions, _, torques = run(cell, 4.0, reference)
    desired = np.array([reference(k * 1e-3)[0] for k in range(len(positions))])
    rms = np.sqrt(np.mean((positions - desired) ** 2))
    print(f'tracking RMS {rms * 1e3:.4f} mrad, max {np.abs(positions - desired).max() * 1e3:.4f}')
    assert rms < 0.5e-3
    assert_within_torque_limits(robot, torques, start_torque)
    assert cell.controller.state == TRACKING and cell.counters[ACCEPTED] == 400


def test_holds_the_ready_pose_without_commands(robot):
    cell = make_cell(robot)
    positions, _, torques = run(cell, 10.0)
    drift = np.abs(cell.simulator.position - robot.ready).max()
    print(f'drift after 10 s: {drift * 1e3:.6f} mrad')
    assert drift < 0.1e-3
    assert cell.controller.state == HOLDING and cell.log == []
    np.testing.assert_allclose(torques[-1], cell.simulator.bias(), atol=1e-6)


def ramp_to_speed(robot, speed=1.0, acceleration=4.0):
    """Return the reference t -> (q, qd, qdd): accelerate every joint to speed rad/s, cruise."""
    direction = np.where(robot.ready + 1.0 < robot.limits.upper, 1.0, -1.0)
    reach = speed / acceleration

    def reference(t):
        ramp = min(t, reach)
        q = robot.ready + direction * (0.5 * acceleration * ramp ** 2 + speed * (t - ramp))
        qdd = direction * (acceleration if t < reach else 0.0)
        return q, direction * acceleration * ramp, qdd
    return reference


def test_watchdog_brakes_within_limits_and_holds(robot):
    cell = make_cell(robot, trajectory_timeout=0.05)  # one-point commands: 50 ms extrapolated
    stop = 0.4
    start_torque = cell.simulator.torque.copy()
    positions, velocities, torques = run(cell, 1.2, ramp_to_speed(robot), until=stop)
    cut = round(stop * 1e3)
    assert np.allclose(np.abs(velocities[cut]), 1.0, atol=0.01), 'moving at 1 rad/s'
    acceleration = np.diff(velocities, axis=0) / cell.simulator.timestep
    assert np.all(np.abs(acceleration[cut:]) <= robot.limits.acceleration)
    assert_within_torque_limits(robot, torques, start_torque)
    at_rest = np.flatnonzero(np.all(np.abs(velocities) < 1e-3, axis=1))
    rest = at_rest[at_rest > cut][0]
    hold = np.abs(positions[rest:] - positions[rest]).max()
    peak = np.max(np.abs(acceleration[cut:]) / robot.limits.acceleration)
    print(f'braking: peak |qdd|/limit {peak:.3f}, at rest {(rest - cut) * 1e-3:.3f} s after '
          f'the last command, hold {hold * 1e3:.3f} mrad')
    assert hold < 1e-3
    assert cell.counters['limit_violation'] == 0
    states = [state for _, state, _ in cell.log]
    assert states == [TRACKING, BRAKING, HOLDING]
    assert 'timeout' in cell.log[1][2]
    period, timestep = cell.steps_per_tick * cell.simulator.timestep, cell.simulator.timestep
    last_command = stop - period
    assert cell.log[1][0] == pytest.approx(
        last_command + cell.controller.settings.trajectory_timeout + timestep, abs=1e-9)


def test_invalid_command_brakes_once_and_next_valid_resumes(robot):
    cell = make_cell(robot)
    reference = ramp_to_speed(robot, speed=0.5)
    run(cell, 0.2, reference)
    for _ in range(5):
        cell.reject('joint names: missing [panda_joint1]')
        cell.step()
    out_of_limits = JointCommand(cell.time, robot.limits.upper + 0.1, np.zeros(7), np.zeros(7))
    assert cell.submit(out_of_limits) == REJECTED
    assert cell.controller.state == BRAKING
    _, velocities, _ = run(cell, 0.5)
    assert np.abs(velocities[-1]).max() < 1e-3
    states = [(state, text.split(':')[0]) for _, state, text in cell.log]
    assert states == [(TRACKING, 'command stamped 0.000 s'), (BRAKING, 'invalid command'),
                      (HOLDING, 'at rest')]
    q, _, _ = cell.controller.desired(cell.time)
    assert cell.submit(JointCommand(cell.time, q, np.zeros(7), np.zeros(7))) == ACCEPTED
    assert cell.controller.state == TRACKING


def test_stale_commands_are_ignored(robot):
    cell = make_cell(robot)
    run(cell, 0.4)
    q = robot.ready
    zero = np.zeros(robot.dof)
    expired = cell.time - cell.controller.settings.trajectory_timeout - 0.001
    assert cell.submit(JointCommand(expired, q, zero, zero)) == STALE
    assert cell.submit(JointCommand(cell.time, q, zero, zero)) == ACCEPTED
    assert cell.submit(JointCommand(cell.time - 0.001, q, zero, zero)) == STALE
    before = cell.time
    cell.reset()
    assert cell.at_tick() and cell.time > before
    assert cell.submit(JointCommand(cell.time - 0.005, q, zero, zero)) == STALE
    assert cell.counters[STALE] == 3 and cell.controller.state == HOLDING


def test_torque_saturates_in_magnitude_and_rate(robot):
    settings = file_settings(ControllerSettings, 'controller.')
    controller = TorqueController(robot.limits, settings, 1e-3)
    controller.reset(0.0, robot.ready, np.zeros(robot.dof))
    far = JointCommand(0.0, robot.ready + 0.5 * np.sign(robot.limits.upper - robot.ready - 0.5),
                       np.zeros(7), np.zeros(7))
    assert controller.submit(0.0, far) == ACCEPTED
    torques = [controller.compute(k * 1e-3, robot.ready, np.zeros(7), np.eye(7), np.zeros(7))
               for k in range(200)]
    assert_within_torque_limits(robot, np.array(torques), np.zeros(robot.dof))
    np.testing.assert_allclose(np.abs(torques[-1]), robot.limits.effort)
    np.testing.assert_allclose(np.abs(torques[0]), robot.limits.effort_rate * 1e-3)


def test_command_integrates_acceleration_and_brake_stops_together():
    command = JointCommand(1.0, np.array([0.0, 1.0]), np.array([1.0, 0.0]), np.array([2.0, -1.0]))
    q, qd, qdd = command.desired(1.5)
    np.testing.assert_allclose(q, [0.75, 0.875])
    np.testing.assert_allclose(qd, [2.0, -0.5])
    with pytest.raises(ValueError, match='NaN'):
        JointCommand(0.0, np.array([np.nan, 0.0]), np.zeros(2), np.zeros(2))
    brake = BrakingReference(0.0, [0.0, 0.0], [2.0, -1.0], [4.0, 4.0])
    assert brake.duration == pytest.approx(0.5)
    np.testing.assert_allclose(brake.desired(0.25)[2], [-4.0, 2.0])
    np.testing.assert_allclose(brake.desired(1.0)[:2], [[0.5, -0.25], [0.0, 0.0]], atol=1e-12)
    assert brake.stopped(0.5) and not brake.stopped(0.49)


def test_steps_beyond_the_joint_limits_are_counted(robot):
    cell = make_cell(robot)
    run(cell, 0.1)
    assert cell.counters['limit_violation'] == 0
    cell.simulator.data.qvel[0] = 1.5 * robot.limits.velocity[0]
    cell.step()
    assert cell.counters['limit_violation'] == 1
