"""Moving obstacles: the scripted motion, the simulator's body, the camera and the clearance."""

import dataclasses

from clouds import assert_frame_is_a_full_cast
import numpy as np
import pytest
from storm_ros.camera_settings import load_camera_settings
from storm_ros.collision.clearance import Clearance
from storm_ros.sim.depth_camera import DepthCamera, DepthNoiseSettings
from storm_ros.sim.simulated_cell import file_settings
from storm_ros.sim.simulator import Simulator, SimulatorSettings
from storm_ros.tooling.evaluation.moving import CrossingTrial, scene_at_speed, summary
from storm_ros.world.scene import Scene

READY_TCP = [0.307, 0.0, 0.487]
"""The tool point of the ready pose (m, panda_link0)."""


def sweeping_scene(tmp_path, **motion) -> Scene:
    """Return config/scene.yaml plus a 10 cm box that crosses the ready TCP along -y."""
    entry = {'name': 'sweeper', 'shape': 'box', 'position': [READY_TCP[0], 0.6, READY_TCP[2]],
             'size': [0.1, 0.1, 0.1], 'motion_end': [READY_TCP[0], -0.6, READY_TCP[2]],
             'speed': 0.4, 'motion_start': 0.5, **motion}
    path = tmp_path / 'scene.yaml'
    path.write_text(f'base: config/scene.yaml\nmoving_obstacles: [{entry}]\n')
    return Scene.load(path)


@pytest.fixture
def scene(tmp_path) -> Scene:
    """Load the sweeping scene."""
    return sweeping_scene(tmp_path)


@pytest.fixture
def sim(robot, scene) -> Simulator:
    """Build a simulator of the sweeping scene at the ready pose."""
    return Simulator(robot, scene, file_settings(SimulatorSettings, 'sim.'))


def test_the_scene_file_of_the_package_moves_a_box_across_the_workspace():
    scene = Scene.load('config/scene_moving.yaml')
    static = Scene.load()
    assert [item.name for item in scene.obstacles[:len(static.obstacles)]] == [
        item.name for item in static.obstacles]
    (slider,) = scene.moving_obstacles
    start, end = slider.position, slider.position + slider.displacement(1e3)
    assert start[1] > 0.5 and end[1] < -0.5, 'it crosses the whole reaching workspace'
    assert not any(item.moving for item in static.obstacles)


def test_the_box_rests_slides_at_its_speed_and_rests_at_its_end(scene):
    (box,) = scene.moving_obstacles
    np.testing.assert_allclose(np.linalg.norm(box.velocity), 0.4)
    np.testing.assert_allclose(box.motion_duration, 1.2 / 0.4)
    np.testing.assert_allclose(box.displacement([0.0, 0.5, 1.5, 10.0]),
                               [[0, 0, 0], [0, 0, 0], [0, -0.4, 0], [0, -1.2, 0]], atol=1e-12)
    tcp = np.array([READY_TCP])
    assert scene.signed_distance(tcp, 0.0)[0] > 0.2
    assert scene.signed_distance(tcp, 0.5 + 0.6 / 0.4)[0] < 0, 'the box passes the TCP'
    assert scene.signed_distance(tcp, 10.0)[0] > 0.2
    times = np.array([0.0, 2.0])
    np.testing.assert_allclose(scene.signed_distance(np.repeat(tcp, 2, 0), times),
                               [scene.signed_distance(tcp, t)[0] for t in times])


@pytest.mark.parametrize('motion, message', [
    ({'speed': 0.0}, 'speed > 0'),
    ({'motion_end': [READY_TCP[0], 0.6, READY_TCP[2]]}, 'away from its position'),
    ({'motion_start': -1.0}, 'motion_start >= 0'),
    ({'shape': 'plane', 'size': [0, 0]}, 'cannot move')])
def test_bad_motion_is_refused(tmp_path, motion, message):
    with pytest.raises(ValueError, match=message):
        sweeping_scene(tmp_path, **motion)


def box_position(sim: Simulator) -> np.ndarray:
    return sim.data.geom_xpos[sim.model.geom('sweeper').id].copy()


def test_the_simulated_box_follows_its_script_from_each_reset_and_pushes_the_arm(robot, sim):
    start = box_position(sim)
    obstacle_steps = 0
    while sim.time < 2.5:
        sim.step(sim.bias())  # gravity compensation: the arm holds still until hit
        obstacle_steps += sim.contacts().obstacle > 0
        if abs(sim.time - 1.5) < 1e-9:
            np.testing.assert_allclose(box_position(sim), start + [0, -0.4, 0], atol=1e-9)
    assert obstacle_steps > 0, 'the box hits the arm standing in its way'
    sim.reset(robot.ready, sim.steps)
    assert sim.motion_origin == pytest.approx(2.5)
    np.testing.assert_allclose(box_position(sim), start, atol=1e-12)


def test_the_camera_sees_the_box_where_a_full_cast_does(sim):
    noise = dataclasses.replace(file_settings(DepthNoiseSettings, 'depth.'), range_noise=0.0,
                                dropout=0.0)
    camera = DepthCamera(sim.model, load_camera_settings(), noise, np.random.default_rng(3))
    box = sim.model.geom('sweeper').id
    seen = []
    for elapsed in (0.0, 1.0, 2.0):
        while sim.time < elapsed - 1e-9:
            sim.step(sim.bias())
        frame = camera.render(sim.data)
        assert_frame_is_a_full_cast(sim, frame)
        seen.append(frame.valid & (frame.geom == box))
    assert all(mask.sum() > 50 for mask in seen)
    assert not np.array_equal(seen[0], seen[2]), 'the box moved in the image'


def test_clearance_is_measured_against_the_box_where_it_was(robot, scene):
    clearance = Clearance(robot, scene)
    q = np.repeat(robot.ready[None], 3, axis=0)
    before, passing, after = clearance.obstacles(q, [0.0, 0.5 + 0.6 / 0.4, 10.0])
    assert passing < 0 < before
    assert after == pytest.approx(before)
    assert clearance.obstacles(q[:1])[0] == pytest.approx(before), 'elapsed 0 by default'


def test_the_evaluation_scene_at_another_speed_changes_only_the_speed(tmp_path):
    package = Scene.load('config/scene_moving.yaml')
    faster = Scene.load(scene_at_speed(0.5, tmp_path))
    (slow,), (fast,) = package.moving_obstacles, faster.moving_obstacles
    np.testing.assert_allclose(np.linalg.norm(fast.velocity), 0.5)
    np.testing.assert_allclose(fast.position + fast.displacement(1e3),
                               slow.position + slow.displacement(1e3))
    assert [item.name for item in faster.obstacles] == [item.name for item in package.obstacles]


def test_the_speed_rows_count_contacts_and_take_clearance_quartiles():
    def trial(speed, contacts, clearance, reached):
        return CrossingTrial(speed, 0, contacts, clearance, reached, 1.0, 3.0, 6.0)
    rows = summary([trial(0.1, 0, 40.0, 0.5), trial(0.1, 0, 50.0, 1.5),
                    trial(0.5, 20, -5.0, float('nan')), trial(0.5, 0, 10.0, 2.0)])
    assert [r['speed_m_s'] for r in rows] == [0.1, 0.5]
    assert rows[0]['trials_with_contact'] == 0 and rows[1]['trials_with_contact'] == 1
    assert rows[1]['contact_steps'] == 20
    assert rows[0]['min_clearance_median_mm'] == pytest.approx(45.0)
    assert rows[0]['min_clearance_q25_mm'] == pytest.approx(42.5)
    assert rows[1]['reached'] == 1 and rows[1]['reached_after_median_s'] == pytest.approx(2.0)
