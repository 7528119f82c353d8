"""Point-cloud filter core: stages, static/streaming scene, and the mask against the sim camera."""

import dataclasses

from clouds import plane, synthetic_frame
import numpy as np
import pytest
from storm_ros.camera_settings import load_camera_settings
from storm_ros.perception.cloud_filter import CloudFilter, PointCloudFilterSettings
from storm_ros.perception.mask_accuracy import (
    configurations_near_obstacles, mask_metrics, SimulatedDepth)
from storm_ros.perception.robot_body import RobotBody
from storm_ros.perception.scene_perception import ScenePerception
from storm_ros.settings import updated


@pytest.fixture(scope='module')
def settings() -> PointCloudFilterSettings:
    """Return the filter settings of config/pointcloud_filter.yaml."""
    return PointCloudFilterSettings.defaults()


@pytest.fixture(scope='module')
def body(robot, settings) -> RobotBody:
    """Return the Panda body sampled as the node does."""
    return RobotBody(robot, settings.robot_point_spacing)


def test_settings_are_validated(settings):
    with pytest.raises(ValueError):
        updated(settings, {'workspace_min': [0.0, 0.0, 5.0]})
    with pytest.raises(ValueError):
        updated(settings, {'outlier_filter': 'median'})
    with pytest.raises(ValueError):
        updated(settings, {'robot_point_spacing': 0.05})  # read-only


def test_transform_and_crop(body, settings):
    transform = np.eye(4)
    transform[:3, 3] = [1.0, 2.0, 3.0]
    transform[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    flt = CloudFilter(body, settings, transform)
    base = flt.to_base(np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -3.0]], np.float32))
    np.testing.assert_allclose(base, [[1.0, 3.0, 3.0], [1.0, 2.0, 0.0]], atol=1e-6)
    low, high = np.array(settings.workspace_min), np.array(settings.workspace_max)
    points = np.array([low + 0.01, high - 0.01, high + 0.01, low - [0, 0, 0.01]], np.float32)
    np.testing.assert_allclose(flt.crop(points), points[:2])


def test_voxel_downsample_keeps_one_centroid_per_voxel(body, settings):
    flt = CloudFilter(body, settings, np.eye(4))
    points = plane(0.1, spacing=settings.voxel_size / 4)
    reduced = flt.voxel_downsample(points)
    assert len(reduced) == pytest.approx(len(points) / 16, rel=0.2)
    np.testing.assert_allclose(reduced[:, 2], 0.1, atol=1e-6)
    none = CloudFilter(body, dataclasses.replace(settings, voxel_size=0.0), np.eye(4))
    assert len(none.voxel_downsample(points)) == len(points)


@pytest.mark.parametrize('method', ['statistical', 'radius'])
def test_outliers_removed(body, settings, method):
    flt = CloudFilter(body, dataclasses.replace(settings, outlier_filter=method), np.eye(4))
    surface = plane(0.1, spacing=settings.voxel_size)
    strays = np.array([[0.5, 0.0, 0.6], [0.2, 0.2, 0.9]], np.float32)
    kept = flt.remove_outliers(np.concatenate([surface, strays]))
    assert len(kept) >= 0.98 * len(surface)
    assert not np.any(kept[:, 2] > 0.5)


def test_mask_removes_the_arm_and_keeps_the_table(robot, body, settings):
    flt = CloudFilter(body, settings, np.eye(4))
    pose = body.pose(robot.ready)
    table = plane(0.0, spacing=0.01, half=0.4, centre=(0.75, 0.0))
    kept = flt.mask(np.concatenate([pose.surface_points.astype(np.float32), table]), pose)
    assert len(kept) == pytest.approx(len(table), rel=0.01)
    distance = np.linalg.norm(kept[:, None] - pose.sphere_centers[None], axis=-1)
    assert np.all(distance >= flt.body.mask_radius(settings.mask_margin) - 1e-6)


def test_static_scene_is_captured_once_after_the_arm_state(robot, settings):
    static = dataclasses.replace(settings, mode='static', static_frames=2)
    perception = ScenePerception(robot, static, load_camera_settings().camera_to_base())
    frame = synthetic_frame(robot, robot.ready, settings.voxel_size / 2)
    waiting = perception.add_frame(1.0, frame, tag='first')
    assert waiting.status == 'pending' and perception.scene is None
    first = perception.add_joint_state(1.01, robot.ready)
    assert first.status == 'done' and first.tag == 'first' and first.scene is None
    assert first.robot_points is not None
    second = perception.add_frame(1.05, frame)
    assert second.scene is not None and len(second.scene) > 1000
    assert set(second.timings) == {'transform', 'crop', 'voxel', 'mask', 'outliers'}
    later = perception.add_frame(1.055, frame)
    assert later.status == 'done' and later.scene is None and later.robot_points is not None
    perception.configure(static, load_camera_settings().camera_to_base())
    assert perception.add_frame(1.03, frame).scene is None
    assert perception.add_frame(1.04, frame).scene is not None


def test_streaming_scene_from_every_frame_and_stale_states(robot, settings):
    streaming = dataclasses.replace(settings, mode='streaming')
    perception = ScenePerception(robot, streaming, load_camera_settings().camera_to_base())
    frame = synthetic_frame(robot, robot.ready, settings.voxel_size / 2)
    perception.add_joint_state(2.0, robot.ready)
    assert perception.add_frame(2.0, frame).scene is not None
    assert perception.add_frame(2.01, frame).scene is not None
    too_old = perception.add_frame(1.0, frame)
    assert too_old.status == 'no joint state'
    assert too_old.joint_state_gap == pytest.approx(1.0)
    assert perception.add_frame(3.0, frame).status == 'pending'
    assert perception.add_joint_state(3.5, robot.ready).status == 'no joint state'


def test_frames_are_masked_at_the_state_nearest_their_stamp(robot, settings):
    streaming = dataclasses.replace(settings, mode='streaming', outlier_filter='none')
    perception = ScenePerception(robot, streaming, load_camera_settings().camera_to_base())
    moved = robot.ready + np.array([0.8, 0, 0, 0, 0, 0, 0])
    perception.add_joint_state(0.0, moved)
    perception.add_joint_state(1.0, robot.ready)
    perception.add_joint_state(2.0, moved)
    frame = synthetic_frame(robot, robot.ready, settings.voxel_size / 2)
    result = perception.add_frame(1.01, frame)
    centers = perception.body.pose(robot.ready).sphere_centers
    distance = np.linalg.norm(result.scene[:, None] - centers[None], axis=-1)
    assert np.all(distance >= robot.spheres.radius)


def test_mask_against_the_simulated_camera(robot, body, settings):
    """Issue numbers, 20 poses near obstacles: nothing inside the spheres, >= 98 % survives."""
    depth = SimulatedDepth(robot)
    flt = CloudFilter(body, settings, depth.camera_settings.camera_to_base())
    results = [mask_metrics(flt, q, *depth.render(q))
               for q in configurations_near_obstacles(robot, depth.scene, 20)]
    assert max(r['inside'] for r in results) == 0
    assert min(r['survival'] for r in results) >= 0.98
    assert max(r['robot_left'] / r['points'] for r in results) <= 0.002
