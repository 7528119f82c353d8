"""PlannerWorker: the MPPI controller in its own process, over a pipe and shared memory."""

import dataclasses
import os

import numpy as np
import pytest
from storm_ros.mpc.mppi_controller import BEST_ROLLOUTS, Plan
from storm_ros.mpc.mppi_settings import CollisionSettings, MPPISettings
from storm_ros.mpc.worker import (
    PlannerWorker, PlanReader, shared_layout, SharedArrays, write_plan)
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
    for sent, planned in zip(plan.sent, plan.trajectory(), strict=True):
        np.testing.assert_allclose(sent, planned, rtol=0, atol=1e-12)


def test_every_plan_field_crosses_the_shared_memory_unchanged():
    """A shorter horizon and fewer best rollouts than the layout's maximum, two cost terms."""
    rng = np.random.default_rng(0)
    n, h = 7, 12
    plan = Plan(time=1.25, q=rng.normal(size=n), qd=rng.normal(size=n), qdd=rng.normal(size=n),
                ee_position=rng.normal(size=3), ee_quaternion=rng.normal(size=4),
                step_times=np.arange(1, h + 1) * 0.02, mean_q=rng.normal(size=(h, n)),
                mean_qd=rng.normal(size=(h, n)), mean_qdd=rng.normal(size=(h, n)),
                best_ee_positions=rng.normal(size=(2, h, 3)),
                costs={'pose': 3.5, 'stop': 0.25}, total_cost=4.0, holding=True)
    shared = SharedArrays(shared_layout(n, max_horizon=30, max_grid_voxels=8))
    try:
        write_plan(shared, plan)
        read = PlanReader(shared)
        back = Plan(**read()[0])
        write_plan(shared, dataclasses.replace(
            plan, step_times=plan.step_times[:5], mean_q=plan.mean_q[:5],
            mean_qd=plan.mean_qd[:5], mean_qdd=plan.mean_qdd[:5],
            best_ee_positions=plan.best_ee_positions[:, :5]))
        shorter, sent = read()  # a new horizon: the reader lays its views out again
    finally:
        shared.close(unlink=True)
    assert back.best_ee_positions.shape == (BEST_ROLLOUTS, h, 3)
    np.testing.assert_array_equal(back.best_ee_positions[:2], plan.best_ee_positions)
    assert np.all(np.isnan(back.best_ee_positions[2:])), 'rows past the cheapest k'
    for item in dataclasses.fields(Plan):
        if item.name != 'best_ee_positions':
            np.testing.assert_array_equal(getattr(back, item.name), getattr(plan, item.name),
                                          err_msg=item.name)
    assert (back.restarted, back.holding) == (False, True)
    assert shorter['mean_q'].shape == (5, n)
    assert [len(points) for points in sent] == [6] * 4, 'a trajectory of H + 1 points'
    np.testing.assert_array_equal(shorter['mean_qdd'], plan.mean_qdd[:5])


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


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason='needs two CPUs')
def test_the_worker_and_its_threads_run_on_the_cpu_they_are_given():
    cpu = max(os.sched_getaffinity(0))
    handle = PlannerWorker(SETTINGS, CollisionSettings.defaults(), threads=2, cpu=cpu)
    handle.start()
    try:
        threads = os.listdir(f'/proc/{handle.process.pid}/task')
        assert len(threads) > 1
        assert {tid: os.sched_getaffinity(int(tid)) for tid in threads} == {
            tid: {cpu} for tid in threads}
    finally:
        handle.close()


def test_a_cpu_the_machine_does_not_have_fails_the_start_and_names_it():
    handle = PlannerWorker(SETTINGS, CollisionSettings.defaults(), threads=1,
                           cpu=os.cpu_count() + 7)
    with pytest.raises(RuntimeError, match='failed to start.*sched_setaffinity|Invalid argument'):
        handle.start()
    handle.close()
