"""Delay compensation: the start delay setting and the predicted start state (core, no ROS)."""

import numpy as np
import pytest
from storm_ros.control.reference import followed
from storm_ros.mpc.delay import DelayEstimator, MAX_AUTO_DELAY, parse_delay
from storm_ros.mpc.mppi_settings import CollisionSettings, MPPISettings
from storm_ros.mpc.planner import Planner
from storm_ros.settings import updated


def test_delay_settings():
    assert parse_delay('auto') == 'auto' and parse_delay(' OFF') == 'off'
    assert parse_delay(' 0.06 ') == pytest.approx(0.06)
    for bad in ('soon', '-0.1', '2'):
        with pytest.raises(ValueError, match='delay_compensation'):
            parse_delay(bad)
    estimator = DelayEstimator(window=10, percentile=90)
    assert estimator.delay('auto') == 0.0, 'nothing measured yet'
    assert estimator.delay('off') is None
    for latency in [0.02] * 5 + [0.0601] * 5:
        estimator.add(latency)
    assert estimator.delay('auto') == pytest.approx(0.061), 'p90, whole milliseconds'
    assert estimator.delay('0.03') == pytest.approx(0.03)
    estimator.add(5.0)
    estimator.add(5.0)
    assert estimator.delay('auto') == MAX_AUTO_DELAY


def planner_with_two_plans(robot):
    """Return a Planner that sent two plans (1.0 s and 1.02 s, 50 ms delay), and those plans."""
    settings = updated(MPPISettings.defaults(), {
        'num_particles': 64, 'cost.self_collision.model': 'none'}, start_up=True)
    planner = Planner(settings, CollisionSettings.defaults(), robot)
    planner.controller.set_goal([0.4, 0.3, 0.4], [1.0, 0.0, 0.0, 0.0])
    zeros = np.zeros(robot.dof)
    first = planner.step(1.0, robot.ready, zeros, zeros, 0.05)
    q, qd, _ = first.command(1.0).desired(1.06)
    second = planner.step(1.02, q, qd, zeros, 0.05)
    return planner, [first.command(1.0), second.command(1.02)]


def test_a_tracking_arm_is_planned_from_the_commanded_state(robot):
    planner, sent = planner_with_two_plans(robot)
    # Measured at 1.04 s within start_tolerance of the commanded state; planned for 1.11 s.
    q, qd, _ = followed(sent, 1.04).desired(1.04)
    tolerance = planner.controller.settings.start_tolerance
    predicted = planner.predict(1.04, q + 0.5 * tolerance, qd - 0.01, np.zeros(robot.dof), 0.07)
    for got, want in zip((predicted.q, predicted.qd, predicted.qdd), sent[1].desired(1.11)):
        np.testing.assert_allclose(got, want)
    plan = planner.step(1.04, q, qd, np.zeros(robot.dof), 0.07)
    assert plan.time == pytest.approx(1.11)
    np.testing.assert_allclose(plan.q, sent[1].desired(1.11)[0])
    assert planner.sent[-1].stamp == 1.04 and planner.sent[-1].start == plan.time


def test_a_deviating_arm_is_moved_on_with_the_executed_accelerations(robot):
    planner, sent = planner_with_two_plans(robot)
    q, qd, _ = followed(sent, 1.04).desired(1.04)
    q, qd = q + 2 * planner.controller.settings.start_tolerance, qd - 0.01
    delay = 0.07
    predicted = planner.predict(1.04, q, qd, np.zeros(robot.dof), delay)
    # Reference: fine explicit integration of the followed accelerations from (q, qd).
    fine_q, fine_qd, dt = q.copy(), qd.copy(), 1e-5
    for t in 1.04 + dt * np.arange(round(delay / dt)):
        qdd = followed(sent, t + 0.5 * dt).desired(t + 0.5 * dt)[2]
        fine_q, fine_qd = fine_q + dt * fine_qd + 0.5 * dt * dt * qdd, fine_qd + dt * qdd
    np.testing.assert_allclose(predicted.q, fine_q, atol=1e-6)
    np.testing.assert_allclose(predicted.qd, fine_qd, atol=1e-6)
    np.testing.assert_allclose(predicted.qdd, sent[1].desired(1.04 + delay)[2])


def test_after_a_clock_restart_the_plan_starts_from_the_measured_state(robot):
    planner, _ = planner_with_two_plans(robot)
    planner.restart()
    q, zeros = robot.ready + 0.1, np.zeros(robot.dof)
    predicted = planner.predict(0.0, q, zeros, zeros, 0.05)
    np.testing.assert_allclose(predicted.q, q)
    plan = planner.step(0.0, q, zeros, zeros, 0.05)
    assert plan.time == pytest.approx(0.05) and len(planner.sent) == 1
