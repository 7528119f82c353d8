"""
Point-cloud filter on one 848x480 frame of the simulated camera, by stage; joint-state filter.

The frame is rendered once at full resolution (camera downsample 1) with the
arm at the ready pose, in the simulated cell and in the cell on a floor (the
cell alone has nothing beyond the table, so most rays return nothing; with
the floor nearly every pixel has a point, as a real room would give). Every
repeat then runs the pointcloud_filter work on it: PointCloud2 decoding (node
side), the arm's pose, and the five stages of storm_ros.perception.cloud_filter.
'filter CPU' is the process CPU time of pose + stages (all threads): on a
machine shared with other work it shows the cost without the waiting. The
joint-state filter is timed alone and with the node's message conversions.
"""

import dataclasses
import time

import numpy as np
from storm_ros.camera_settings import load_camera_settings
from storm_ros.estimation.predictive_ema import JointStateFilterSettings, PredictiveEmaFilter
from storm_ros.nodes.cdr import JointStateDecoder, JointStateEncoder
from storm_ros.nodes.messages import (
    cloud_to_xyz, joint_state_arrays, seconds_to_stamp, xyz_to_cloud)
from storm_ros.perception.cloud_filter import CloudFilter, PointCloudFilterSettings, STAGES
from storm_ros.perception.mask_accuracy import SimulatedDepth
from storm_ros.perception.robot_body import RobotBody
from storm_ros.robot.model import RobotModel
from storm_ros.tooling.bench.timing import header, measure, Timing
from storm_ros.world.scene import Primitive, Scene

WARMUP = 5
FLOOR_HEIGHT = -0.75
"""Floor below the table top (m), about a table's height; a 10 cm slab (MuJoCo planes of
the scene format compile with size 0, which MuJoCo refuses)."""


def add_arguments(parser) -> None:
    parser.add_argument('--repeats', type=int, default=50)
    parser.add_argument('--state-repeats', type=int, default=5000)


def statistics(samples_ms) -> Timing:
    """Return median and p95 of samples (ms)."""
    samples = np.asarray(samples_ms)
    return Timing(float(np.median(samples)), float(np.percentile(samples, 95)), len(samples))


def time_frame(robot: RobotModel, points: np.ndarray, frame_id: str,
               cloud_filter: CloudFilter, repeats: int) -> None:
    """Print median/p95 of decoding, posing and every filter stage for one frame."""
    message = xyz_to_cloud(points, frame_id, seconds_to_stamp(0.0))
    rows = {name: [] for name in ('decode', 'pose', *STAGES, 'filter total', 'filter CPU')}
    for repeat in range(repeats + WARMUP):
        start = time.perf_counter()
        decoded = cloud_to_xyz(message)
        decode_ms = (time.perf_counter() - start) * 1e3
        start, cpu = time.perf_counter(), time.process_time()
        body = cloud_filter.body.pose(robot.ready)
        pose_ms = (time.perf_counter() - start) * 1e3
        scene = cloud_filter.finish(cloud_filter.frame_points(decoded, body))
        cpu_ms = (time.process_time() - cpu) * 1e3
        if repeat < WARMUP:
            continue
        rows['decode'].append(decode_ms)
        rows['pose'].append(pose_ms)
        for stage in STAGES:
            rows[stage].append(cloud_filter.timings[stage])
        rows['filter total'].append(pose_ms + sum(cloud_filter.timings.values()))
        rows['filter CPU'].append(cpu_ms)
    print(f'{len(points)} points in, {len(scene)} scene points out')
    for name, samples in rows.items():
        print(f'  {name:14s} {statistics(samples)}')


def run(args) -> None:
    robot = RobotModel.load()
    camera = dataclasses.replace(load_camera_settings(), downsample=1)
    settings = dataclasses.replace(PointCloudFilterSettings.defaults(), mode='streaming')
    cloud_filter = CloudFilter(RobotBody(robot, settings.robot_point_spacing), settings,
                               camera.camera_to_base())
    print(header())
    print(f'frame {camera.width}x{camera.height}; voxel {settings.voxel_size} m, '
          f'{settings.outlier_filter} outliers, mask margin {settings.mask_margin} m')
    cell = SimulatedDepth(robot, camera)
    floor = Primitive('floor', 'box', np.array([0.0, 0.0, FLOOR_HEIGHT - 0.05]),
                      np.array([0.0, 0.0, 0.0, 1.0]), np.array([20.0, 20.0, 0.1]))
    on_floor = SimulatedDepth(robot, camera, Scene(cell.scene.table,
                                                   (*cell.scene.obstacles, floor)))
    for label, depth in (('cell', cell), ('cell on a floor', on_floor)):
        print(f'{label}: ', end='', flush=True)
        time_frame(robot, depth.render(robot.ready)[0], camera.frame_id, cloud_filter,
                   args.repeats)

    names = robot.joint_names
    flt = PredictiveEmaFilter(JointStateFilterSettings.defaults(), robot.dof)
    flt.set_command(0.0, np.ones(robot.dof))
    rng = np.random.default_rng(0)
    q, qd = robot.ready + 1e-4 * rng.standard_normal(robot.dof), rng.standard_normal(robot.dof)
    tick = iter(range(1, 10 ** 9))

    def update():
        flt.update(next(tick) * 1e-3, q, qd)

    encode, decode = JointStateEncoder(names), JointStateDecoder()

    def node_path():
        msg = decode(encode(next(tick) * 1e-3, q, qd))
        position, velocity, _ = joint_state_arrays(msg, names)
        state = flt.update(msg.stamp, position, velocity)
        encode(msg.header_stamp, state.position, state.velocity)

    print(f'joint-state filter update          {measure(update, args.state_repeats)}')
    print(f'  + JointState bytes read, written {measure(node_path, args.state_repeats)}')
