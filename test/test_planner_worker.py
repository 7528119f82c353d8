"""PlannerWorker: the MPPI controller in its own process, over a pipe and shared memory."""

import dataclasses

import numpy as np
import pytest
from storm_ros.mpc.settings import CollisionSettings, MPPISettings
from storm_ros.mpc.worker import PlannerWorker
import torch

TIMEOUT = 60.0
SETTINGS = dataclasses.replace(MPPISettings.defaults(), num_particles=64)


@pytest.fixture(scope='module')
def worker():
    handle = PlannerWorker(SETTINGS, CollisionSettings.defaults(), threads=1)
    handle.start()
    yield handle
    handle.close()
    assert not handle.alive()


def test_a_request_comes_back_as_the_plan_of_that_state(robot, worker):
    ready_ee = robot.kinematics(dtype=torch.float64)(
        torch.as_tensor(robot.ready[None]), jacobian=False).ee_position[0].numpy()
    worker.set_goal(ready_ee + [0.0, 0.1, 0.0], [1.0, 0.0, 0.0, 0.0])
    zeros = np.zeros(robot.dof)
    seq = worker.request(2.5, robot.ready, zeros, zeros)
    assert seq is not None
    assert worker.request(2.5, robot.ready, zeros, zeros) is None, 'busy: the request must wait'
    plan = worker.receive(TIMEOUT)
    assert plan.seq == seq and plan.time == 2.5
    np.testing.assert_allclose(plan.q, robot.ready)
    assert plan.mean_q.shape == (SETTINGS.horizon, robot.dof)
    assert np.all(np.isfinite(plan.qdd)) and np.any(plan.qdd != 0.0)
    assert plan.costs['pose'] > 0.0 and plan.compute_time > 0.0


def test_settings_reach_the_worker_before_its_next_step(robot, worker):
    version = worker.update_settings(dataclasses.replace(SETTINGS, horizon=20))
    zeros = np.zeros(robot.dof)
    assert worker.request(3.0, robot.ready, zeros, zeros) is not None
    plan = worker.receive(TIMEOUT)
    assert plan.settings_version == version
    assert plan.mean_q.shape == (20, robot.dof)


def test_a_delayed_request_plans_from_the_commanded_state_then(robot, worker):
    zeros = np.zeros(robot.dof)
    assert worker.request(4.0, robot.ready, zeros, zeros) is not None
    executing = worker.receive(TIMEOUT)
    assert worker.request(4.01, robot.ready, zeros, zeros, delay=0.05) is not None
    plan = worker.receive(TIMEOUT)
    assert plan.state_stamp == 4.01 and plan.time == pytest.approx(4.06)
    q, qd, _ = executing.command(4.0).desired(4.06)
    np.testing.assert_allclose(plan.q, q, atol=1e-6)
    np.testing.assert_allclose(plan.qd, qd, atol=1e-6)
    assert np.abs(plan.qd).max() > 1e-3, 'the executed trajectory moves the start'
