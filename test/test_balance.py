"""Ball balancing (paper section 4.1): tray-and-ball scene, ball model cost, tracker, cell."""

import dataclasses
import math
import time

from geometry_msgs.msg import PointStamped
import numpy as np
import pytest
from ros_harness import fresh_domain_id
from storm_ros import topics
from storm_ros.collision.scene_grid import DistanceGrid
from storm_ros.control.reference import JointCommand
from storm_ros.estimation.ball_tracker import BallTracker
from storm_ros.mpc.costs.ball import BallCost, GRAVITY, TrayTiltCost, TrayTiltSettings
from storm_ros.mpc.costs.registry import TERM_NAMES
from storm_ros.mpc.mppi_settings import CollisionSettings, MPPISettings
from storm_ros.mpc.planner import Planner
from storm_ros.nodes.messages import seconds_to_stamp
from storm_ros.nodes.qos import SENSOR
from storm_ros.settings import updated
from storm_ros.sim.simulated_cell import file_settings, SimulatedCell
from storm_ros.sim.simulator import SimulatorSettings
from storm_ros.tooling.evaluation.balance import balance_parameters, run_episodes
from storm_ros.world.scene import Scene
import torch

SCENE_FILE = balance_parameters()['torque_controller']['sim.scene_file']


@pytest.fixture(scope='module')
def scene() -> Scene:
    """Load the balance scene."""
    return Scene.load(SCENE_FILE)


@pytest.fixture
def cell(robot) -> SimulatedCell:
    """Build the simulated cell with the tray and the ball."""
    settings = dataclasses.replace(file_settings(SimulatorSettings, 'sim.'), scene_file=SCENE_FILE)
    return SimulatedCell.from_files(robot, simulator=settings)


def hold(cell: SimulatedCell, q, seconds: float) -> None:
    """Command the configuration q (n,) at every control tick for ``seconds`` of sim time."""
    for _ in range(round(seconds / cell.simulator.timestep)):
        if cell.at_tick():
            cell.submit(JointCommand(cell.time, q, np.zeros(len(q)), np.zeros(len(q))))
        cell.step()


def test_every_reset_puts_the_ball_at_rest_on_the_level_tray_at_a_new_offset(robot, cell,
                                                                             scene):
    sim = cell.simulator
    assert sim.model.nu == robot.dof and sim.model.nq == robot.dof + 7
    np.testing.assert_allclose(sim.position, robot.named_configurations['ready'])
    rotation, _ = sim.tray_pose()
    np.testing.assert_allclose(rotation, np.eye(3), atol=1e-9)
    offsets = []
    for _ in range(5):
        cell.reset()
        ball = sim.ball_in_tray()
        distance = np.linalg.norm(ball[:2])
        assert scene.ball.initial_offset[0] <= distance <= scene.ball.initial_offset[1]
        assert ball[2] == pytest.approx(scene.ball.radius)
        assert sim.ball_on_tray() and cell.ball_off_tray_steps == 0
        offsets.append(ball[:2])
    assert len({tuple(np.round(o, 6)) for o in offsets}) == 5
    hold(cell, sim.position, 0.2)
    assert sim.contacts().total == 0, 'the ball on the tray is no robot contact'
    measured = np.array([sim.measure_ball() for _ in range(200)])
    noise = np.std(measured - sim.ball_position(), axis=0)
    np.testing.assert_allclose(noise, sim.settings.ball_position_noise, rtol=0.25)


def test_the_model_and_the_simulated_ball_roll_the_same_way(robot, cell):
    """
    Tilt the tray by turning joint 6: the ball rolls downhill, slower than the model says.

    Compared: the displacement beyond coasting at the start velocity.
    """
    sim = cell.simulator
    planner = Planner(updated(MPPISettings.defaults(), {'task': 'balance'}),
                      CollisionSettings.defaults(), robot)
    q = sim.position + np.eye(robot.dof)[5] * 0.03
    hold(cell, q, 0.3)
    start, duration = sim.ball_in_tray()[:2], 0.5
    tray_rotation, _ = sim.tray_pose()
    velocity = tray_rotation.T @ sim.data.qvel[robot.dof:robot.dof + 3]  # the free joint's
    ball = planner.controller.costs['ball']
    ball.set_state(start, velocity[:2])
    rotation, position = robot.ee_frame(sim.position)
    pose12 = torch.as_tensor(np.concatenate([rotation.ravel(), position])[None].repeat(50, 0),
                             dtype=torch.float32)
    coasting = velocity[:2] * duration
    predicted = ball.ball_rollout(pose12, torch.full((50,), duration / 50))[0, -1].numpy() - start
    predicted -= coasting
    hold(cell, q, duration)
    moved = sim.ball_in_tray()[:2] - start - coasting
    assert np.linalg.norm(predicted) > 0.01
    cosine = moved @ predicted / (np.linalg.norm(moved) * np.linalg.norm(predicted))
    assert cosine > 0.98
    # A rolling hollow ball accelerates at 3/5 of the frictionless point mass.
    assert 0.4 < np.linalg.norm(moved) / np.linalg.norm(predicted) < 0.8


def tray_terms(robot, scene, tilt_limit: float) -> tuple[BallCost, TrayTiltCost]:
    """Return the ball and tilt terms on the scene's tray (float64, default weights)."""
    kinematics = robot.kinematics(dtype=torch.float64)
    cost = MPPISettings.defaults().cost
    ball = BallCost(cost.ball, kinematics)
    tilt = TrayTiltCost(TrayTiltSettings(cost.tray_tilt.weight, tilt_limit), kinematics)
    for term in (ball, tilt):
        term.set_tray(scene.tray)
    return ball, tilt


def ee_poses(tray_rotations: np.ndarray, mount: np.ndarray) -> torch.Tensor:
    """Return end-effector poses (B, 12) whose tray frames have the rotations (B, 3, 3)."""
    ee = tray_rotations @ mount.T
    return torch.as_tensor(np.concatenate([ee.reshape(-1, 9), np.zeros((len(ee), 3))], 1))


def test_ball_model_keeps_its_velocity_on_a_level_tray_and_rolls_downhill(robot, scene):
    cost, tilt_cost = tray_terms(robot, scene, 0.02)
    mount = scene.tray.rotation
    h, dt = 40, torch.full((40,), 0.025)
    cost.set_state([0.05, -0.02], [0.1, 0.0])
    level = cost.ball_rollout(ee_poses(np.repeat(np.eye(3)[None], h, 0), mount), dt)[0].numpy()
    np.testing.assert_allclose(level[:, 0], 0.05 + 0.1 * 0.025 * np.arange(1, h + 1), atol=1e-12)
    np.testing.assert_allclose(level[:, 1], -0.02, atol=1e-12)
    angle = 0.05  # the tray's +x edge goes down: rotation about y by +angle
    tilt = np.array([[math.cos(angle), 0, math.sin(angle)], [0, 1, 0],
                     [-math.sin(angle), 0, math.cos(angle)]])
    cost.set_state([0.0, 0.0], [0.0, 0.0])
    downhill = cost.ball_rollout(ee_poses(np.repeat(tilt[None], h, 0), mount), dt)[0].numpy()
    time = 0.025 * h
    expected = 0.5 * GRAVITY * math.sin(angle) * time ** 2
    assert downhill[-1, 0] == pytest.approx(expected, rel=0.05)
    assert abs(downhill[-1, 1]) < 1e-12
    distance = cost.distance(ee_poses(np.repeat(tilt[None], h, 0), mount), dt)
    assert distance.shape == (1, h)
    assert distance[0, -1].item() == pytest.approx(np.linalg.norm(downhill[-1]))
    excess = tilt_cost.tilt_excess(ee_poses(np.stack([np.eye(3), tilt]), mount))
    np.testing.assert_allclose(excess.numpy(), [0.0, angle - 0.02], atol=1e-9)


def test_balance_terms_only_in_the_balance_task(robot):
    q = robot.named_configurations['ready']
    costs = {}
    for task in ('reach', 'balance'):
        planner = Planner(updated(MPPISettings.defaults(), {'task': task}),
                          CollisionSettings.defaults(), robot)
        rotation, origin = planner.controller.costs['ball'].tray.pose(*robot.ee_frame(q))
        planner.set_ball(0.0, origin + rotation @ [0.05, 0.0, 0.02], np.zeros(3))
        costs[task] = planner.step(0.0, q, np.zeros(robot.dof), np.zeros(robot.dof)).costs
        assert planner.controller.costs['ball'].tray is not None
    assert 'ball' not in costs['reach'] and 'tray_tilt' not in costs['reach']
    assert costs['balance']['ball'] > 0
    ball = planner.controller.costs['ball']
    np.testing.assert_allclose(ball.position.numpy(), [0.05, 0.0], atol=1e-6)
    late = ball.settings.timeout + 0.01
    planner.step(late, q, np.zeros(robot.dof), np.zeros(robot.dof))
    assert not ball.active, 'an old ball estimate pauses the ball term'


def test_a_planner_with_every_term_active_reports_all_term_names_in_order(robot):
    q = robot.named_configurations['ready']
    planner = Planner(updated(MPPISettings.defaults(), {'task': 'balance'}),
                      CollisionSettings.defaults(), robot)
    rotation, origin = planner.controller.costs['ball'].tray.pose(*robot.ee_frame(q))
    planner.set_ball(0.0, origin + rotation @ [0.05, 0.0, 0.02], np.zeros(3))
    box = np.random.default_rng(0).uniform([0.5, -0.1, 0.3], [0.6, 0.1, 0.4], (200, 3))
    grid = DistanceGrid.from_points(box, [-0.6, -1.0, -0.02], [1.2, 1.0, 1.2], 0.05)
    planner.set_scene(grid.distances, grid.lower, grid.resolution, grid.occupied)
    costs = planner.step(0.0, q, np.zeros(robot.dof), np.zeros(robot.dof)).costs
    assert tuple(costs) == TERM_NAMES, 'the worker carries TERM_NAMES only, in this order'


def test_tracker_estimates_velocity_better_than_differences_and_refuses_bad_input():
    rng = np.random.default_rng(3)
    noise = 0.002
    tracker = BallTracker(noise, 0.5, 0.03)
    errors, differences, previous = [], [], None
    for k in range(150):
        t = k / 30
        position = np.array([0.05 * math.sin(t), 0.03 * math.cos(0.7 * t), 0.4])
        velocity = np.array([0.05 * math.cos(t), -0.021 * math.sin(0.7 * t), 0.0])
        measured = position + noise * rng.standard_normal(3)
        assert tracker.update(t, measured) == (k == 0)
        if k >= 30:
            errors.append(tracker.velocity - velocity)
            differences.append((measured - previous) * 30 - velocity)
        previous = measured
    rms = np.sqrt(np.mean(np.square(errors)))
    assert rms < np.sqrt(np.mean(np.square(differences))) / 4
    assert rms < 0.03
    kept = tracker.position, tracker.stamp
    for stamp, value in ((10.0, [math.nan, 0.0, 0.4]), (kept[1], [0.0, 0.0, 0.4])):
        with pytest.raises(ValueError):
            tracker.update(stamp, value)
    np.testing.assert_array_equal(tracker.position, kept[0])
    assert tracker.stamp == kept[1]
    assert tracker.update(kept[1] + 0.033, kept[0] + [0.1, 0.0, 0.0]), 'a jump restarts'
    np.testing.assert_array_equal(tracker.velocity, np.zeros(3))


def inject_bad_ball_positions(monitor, _index) -> None:
    """Publish NaN ball positions and ones in an unknown frame to the planner for 1 s."""
    publisher = monitor.node.create_publisher(PointStamped, topics.BALL_POSITION, SENSOR)
    monitor.wait_for(lambda: publisher.get_subscription_count() > 0, 30.0, 'the planner')
    for _ in range(10):  # best effort, just matched: the first ones may not arrive
        for frame, value in (('panda_link0', math.nan), ('camera', 0.1)):
            msg = PointStamped()
            msg.header.frame_id, msg.header.stamp = frame, seconds_to_stamp(monitor.sim_time())
            msg.point.x = msg.point.y = msg.point.z = value
            publisher.publish(msg)
        time.sleep(0.1)


def test_cell_brings_the_ball_towards_the_centre_and_refuses_bad_ball_input(scene, tmp_path):
    episode, = run_episodes(fresh_domain_id(), 1, 6.0, tmp_path / 'logs',
                            during=inject_bad_ball_positions)
    assert len(episode.time) >= 6.0 * 30 - 2
    assert not episode.left_tray(scene.tray)
    assert episode.distance[-1] < episode.distance[0] - 0.01
    log = (tmp_path / 'logs' / 'mppi_planner.log').read_text()
    assert 'ball position' in log and 'not 3 finite values' in log
    assert "frame 'camera' refused" in log
