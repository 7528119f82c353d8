"""MuJoCo cell: scene file, model build, simulator state/measurement/contacts, depth camera."""

import dataclasses
import threading
import time

from clouds import assert_frame_is_a_full_cast
import mujoco
import numpy as np
import pytest
from storm_ros.camera_settings import load_camera_settings
from storm_ros.sim.depth_camera import DepthCamera, DepthNoiseSettings
from storm_ros.sim.mujoco_model import PHYSICS_TIMESTEP, SELF_CONTACT_EXCLUDES
from storm_ros.sim.pacing import ActionQueue, Periodic, RealtimePacer
from storm_ros.sim.simulated_cell import file_settings
from storm_ros.sim.simulator import parse_configuration, Simulator, SimulatorSettings
from storm_ros.world.scene import Scene


@pytest.fixture(scope='module')
def scene() -> Scene:
    """Load the default scene."""
    return Scene.load()


@pytest.fixture(scope='module')
def settings() -> SimulatorSettings:
    """Read the simulator settings of config/torque_controller.yaml."""
    return file_settings(SimulatorSettings, 'sim.')


@pytest.fixture
def sim(robot, scene, settings) -> Simulator:
    """Build a fresh simulator at the initial configuration."""
    return Simulator(robot, scene, settings)


def test_default_scene_is_a_table_top_cell(scene):
    table, obstacles = scene.table, scene.obstacles
    top = table.position[2] + table.size[2] / 2
    assert -0.005 < top < 0.0, 'table top just below the base'
    assert len(obstacles) == 2
    for item in obstacles:
        assert 0.35 < item.position[0] < 0.65 and 0.2 < abs(item.position[1]) < 0.4
        assert scene.signed_distance([item.position])[0] < 0
    assert scene.signed_distance([[0.307, 0.0, 0.487]])[0] > 0.2, 'ready TCP is free'


def test_signed_distance_of_each_shape(scene):
    crate = next(item for item in scene.obstacles if item.shape == 'box')
    half = crate.size / 2
    outside = crate.position + crate.rotation @ np.array([half[0] + 0.1, 0.0, 0.0])
    np.testing.assert_allclose(crate.signed_distance([outside, crate.position]),
                               [0.1, -half.min()], atol=1e-12)
    post = next(item for item in scene.obstacles if item.shape == 'cylinder')
    above = post.position + [0.0, 0.0, post.size[1] / 2 + 0.05]
    np.testing.assert_allclose(post.signed_distance([above]), [0.05], atol=1e-12)


def test_bad_scene_file_is_refused(tmp_path):
    path = tmp_path / 'scene.yaml'
    path.write_text('table: {name: t, shape: box, position: [0, 0, 0], size: [1, 1]}\n')
    with pytest.raises(ValueError, match='3 positive sizes'):
        Scene.load(path)


def test_model_timestep_motors_rotor_inertia_and_excludes(robot, sim, settings):
    model = sim.model
    assert model.opt.timestep == PHYSICS_TIMESTEP == 0.001
    assert model.nu == robot.dof
    np.testing.assert_array_equal(model.actuator_ctrlrange[:, 1], robot.limits.effort)
    np.testing.assert_array_equal(model.actuator_gainprm[:, 0], 1.0)
    np.testing.assert_array_equal(model.dof_armature, settings.rotor_inertia)
    body = {model.body(i).name: i for i in range(model.nbody)}
    excluded = {frozenset((int(signature >> 16), int(signature & 0xFFFF)))
                for signature in model.exclude_signature}
    assert excluded == {frozenset((body[a], body[b])) for a, b in SELF_CONTACT_EXCLUDES}


def test_reset_step_and_true_state(robot, sim):
    np.testing.assert_array_equal(sim.position, robot.ready)
    assert sim.time == 0.0 and not np.any(sim.velocity)
    sim.step(np.zeros(robot.dof))
    assert sim.time == pytest.approx(0.001)
    assert np.all(sim.velocity[1:4] != 0), 'gravity acts without torque'
    sim.reset(robot.ready, steps=500)
    assert sim.time == pytest.approx(0.5) and not np.any(sim.velocity)
    with pytest.raises(ValueError):
        sim.reset(robot.limits.upper + 0.1)


def test_gravity_compensation_holds_still(robot, sim):
    for _ in range(100):
        sim.step(sim.bias().copy())
    assert np.abs(sim.position - robot.ready).max() < 1e-9


def test_measurement_noise_matches_settings(robot, sim, settings):
    samples = np.array([np.concatenate(sim.measure()) for _ in range(4000)])
    errors = samples - np.concatenate([sim.position, sim.velocity])
    std = errors.std(axis=0)
    np.testing.assert_allclose(std[:robot.dof], settings.position_noise, rtol=0.1)
    np.testing.assert_allclose(std[robot.dof:], settings.velocity_noise, rtol=0.1)
    assert np.abs(errors.mean(axis=0)).max() < 5 * settings.velocity_noise / np.sqrt(4000)


def test_contact_counts_by_kind(robot, sim):
    assert sim.contacts().total == 0
    folded = robot.ready.copy()
    folded[5] = 0.0
    sim.reset(folded)
    counts = sim.contacts()
    assert counts.self_collision > 0 and counts.obstacle == 0
    into_crate = robot.ready.copy()
    into_crate[[0, 1, 3]] = 0.54, 0.6, -1.5
    sim.reset(into_crate)
    counts = sim.contacts()
    assert counts.obstacle > 0 and counts.self_collision == 0
    hit = {sim.model.geom(int(g)).name for g in sim.data.contact.geom[:sim.data.ncon].ravel()}
    assert 'crate' in hit


def test_configuration_text(robot):
    np.testing.assert_array_equal(parse_configuration('ready', robot), robot.ready)
    text = ', '.join(str(v) for v in robot.ready)
    np.testing.assert_array_equal(parse_configuration(text, robot), robot.ready)
    for bad in ('home', '0 0 0', ' '.join(['9'] * robot.dof)):
        with pytest.raises(ValueError):
            parse_configuration(bad, robot)


def camera_with(sim, **noise):
    """Return a DepthCamera of the package camera on sim with the given noise settings."""
    settings = dataclasses.replace(file_settings(DepthNoiseSettings, 'depth.'), **noise)
    return DepthCamera(sim.model, load_camera_settings(), settings, np.random.default_rng(3))


def to_base(points):
    """Transform optical-frame points (N, 3) into panda_link0."""
    pose = load_camera_settings().camera_to_base()
    return points @ pose[:3, :3].T + pose[:3, 3]


def test_camera_rays_as_configured_and_robot_seen(sim):
    camera_settings = load_camera_settings()
    frame = camera_with(sim, dropout=0.0).render(sim.data)
    rows = -(-camera_settings.height // camera_settings.downsample)
    cols = -(-camera_settings.width // camera_settings.downsample)
    assert (frame.rows, frame.cols) == (rows, cols)
    assert frame.points.shape == (rows * cols, 3) and frame.points.dtype == np.float32
    valid = frame.valid
    assert np.array_equal(valid, frame.geom >= 0)
    depth = frame.points[valid, 2]
    assert depth.min() >= camera_settings.min_range and depth.max() <= camera_settings.max_range
    robot_hits = sim.model.geom_bodyid[frame.geom[valid]] > 0
    assert robot_hits.sum() > 100, 'the camera sees the robot'


def test_camera_points_lie_on_the_crate_faces(sim, scene):
    crate_item = next(item for item in scene.obstacles if item.name == 'crate')
    crate = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_GEOM, 'crate')
    exact = camera_with(sim, range_noise=0.0, dropout=0.0).render(sim.data)
    on_crate = exact.geom == crate
    assert on_crate.sum() > 200
    distance = np.abs(crate_item.signed_distance(to_base(exact.points[on_crate])))
    assert distance.max() < 1e-5
    sigma = 0.003
    noisy = camera_with(sim, range_noise=sigma, dropout=0.0).render(sim.data)
    distance = np.abs(crate_item.signed_distance(to_base(noisy.points[noisy.geom == crate])))
    assert np.percentile(distance, 95) <= 2 * sigma
    assert np.sqrt(np.mean(distance ** 2)) <= sigma
    assert np.sqrt(np.mean(distance ** 2)) > 0.3 * sigma, 'the noise is applied'


def test_camera_dropout(sim):
    full = camera_with(sim, dropout=0.0).render(sim.data).valid.sum()
    half = camera_with(sim, dropout=0.5).render(sim.data).valid.sum()
    assert abs(half / full - 0.5) < 0.03


def test_cached_scene_and_robot_rays_equal_a_full_cast(robot, sim):
    camera = camera_with(sim, range_noise=0.0, dropout=0.0)
    rng = np.random.default_rng(7)
    for q in [robot.ready] + list(rng.uniform(robot.limits.lower, robot.limits.upper, (5, 7))):
        sim.reset(q)
        assert_frame_is_a_full_cast(sim, camera.render(sim.data))


def test_realtime_pacer_keeps_sim_time_on_the_wall_clock():
    wall = [100.0]
    pacer = RealtimePacer(0.001, max_lag=0.05, clock=lambda: wall[0])
    pacer.start(2.0)
    assert pacer.due(2.0) == 0 and pacer.wait(2.0) == pytest.approx(0.001)
    wall[0] += 0.0105
    assert pacer.due(2.0) == 10
    assert pacer.wait(2.01) == pytest.approx(0.0005)
    wall[0] += 1.0
    assert pacer.due(2.01) == 50 and pacer.dropped == pytest.approx(0.9505)
    assert pacer.due(2.07) == 0 and pacer.wait(2.07) == pytest.approx(0.011)


def test_realtime_pacer_in_bursts_waits_for_the_end_of_a_burst():
    wall = [100.0]
    pacer = RealtimePacer(0.001, clock=lambda: wall[0], burst=5)
    pacer.start(2.0)
    assert pacer.due(2.0) == 0 and pacer.wait(2.0) == pytest.approx(0.005)
    wall[0] += 0.005
    assert pacer.due(2.0) == 5 and pacer.wait(2.005) == pytest.approx(0.005)
    wall[0] += 0.002  # woken early (a command came in): run what is due, wait for the end
    assert pacer.due(2.005) == 2 and pacer.wait(2.007) == pytest.approx(0.003)


def test_action_queue_runs_each_action_once_the_simulation_reaches_it():
    actions, ran = ActionQueue(), []
    actions.put(lambda: ran.append('settings'))
    actions.put(lambda: ran.append('command at 2.003'), 2.003)
    actions.put(lambda: ran.append('reset'))  # came in after the command: waits behind it
    actions.run(until=2.001)
    assert ran == ['settings']
    actions.run(until=2.003)
    assert ran == ['settings', 'command at 2.003', 'reset']
    actions.run(until=2.004, timeout=0.01)  # nothing queued: returns after the wait
    actions.put(lambda: ran.append('next'))
    actions.run(timeout=30.0)  # returns as soon as the queued ones ran
    assert ran[-1] == 'next'
    # A command that comes in during a wait ends it: the caller runs the steps before it.
    threading.Timer(0.05, lambda: actions.put(lambda: ran.append('late command'), 2.01)).start()
    started = time.monotonic()
    actions.run(until=2.005, timeout=30.0)
    assert time.monotonic() - started < 20.0 and ran[-1] == 'next'
    actions.run(until=2.01)
    assert ran[-1] == 'late command'


def test_periodic_fires_once_per_period():
    periodic = Periodic()
    fired = [t for t in np.arange(0, 200) * 0.001 if periodic.due(t, 1 / 15)]
    np.testing.assert_allclose(fired, [0.0, 0.067, 0.134], atol=1e-9)


def test_periodic_restarts_its_periods_at_an_origin():
    periodic = Periodic()
    periodic.due(0.5, 1 / 15)
    periodic.restart(0.52)
    fired = [t for t in 0.52 + np.arange(1, 200) * 0.001 if periodic.due(t, 1 / 15)]
    np.testing.assert_allclose(fired, [0.521, 0.587, 0.654], atol=1e-9)
