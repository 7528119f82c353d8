"""
Simulator + Eq 8 torque law + 1 kHz JointState publishing: real-time factor.

Two measurements, each with the camera off and streaming at 15 Hz, each on an
idle machine and with one other core kept busy by a spinning process:

- free-running: the torque_controller step in-process (SimulatedCell.step,
  then JointState + Clock published with rclpy as the node does, the camera
  rendered and published at its rate of simulation time), unpaced: the
  headroom, median and p95 of the real-time factor over 0.5 s windows;
- node: the real torque_controller node in realtime mode in a subprocess,
  its achieved physics rate and real-time factor read from /diagnostics.

Plus the cost of one ray-cast frame at several downsampling factors.
"""

import dataclasses
import os
import subprocess
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
import mujoco
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, PointCloud2
from storm_ros import status_keys, topics
from storm_ros.camera_settings import load_camera_settings
from storm_ros.nodes.messages import seconds_to_stamp, xyz_to_cloud
from storm_ros.nodes.qos import RELIABLE, SENSOR
from storm_ros.sim.simulated_cell import SimulatedCell
from storm_ros.tooling.bench.timing import header, measure

NODE_MODULE = 'storm_ros.nodes.torque_controller'
WINDOW = 0.5
"""Seconds of wall time per real-time-factor sample of the free-running loop."""


def add_arguments(parser) -> None:
    parser.add_argument('--seconds', type=float, default=5.0,
                        help='wall time per configuration (s)')
    parser.add_argument('--camera-rate', type=float, default=15.0,
                        help='camera frames per second of simulation time (Hz)')
    parser.add_argument('--skip-node', action='store_true',
                        help='only the in-process free-running measurement')


class BusyCore:
    """Context manager: one fresh Python process spinning on a core for the duration."""

    def __init__(self, enabled: bool):
        self.enabled = enabled
        self.process = None

    def __enter__(self):
        if self.enabled:
            self.process = subprocess.Popen([sys.executable, '-c', 'while True: pass'])
        return self

    def __exit__(self, *_):
        if self.process is not None:
            self.process.kill()
            self.process.wait()


def free_running(node, seconds: float, camera_rate: float | None) -> np.ndarray:
    """Step the cell unpaced for ``seconds``; return real-time factors per window."""
    cell = SimulatedCell.from_files()
    frame_id = load_camera_settings().frame_id
    state_pub = node.create_publisher(JointState, topics.JOINT_STATES, SENSOR)
    clock_pub = node.create_publisher(Clock, topics.CLOCK, RELIABLE)
    cloud_pub = node.create_publisher(PointCloud2, topics.CAMERA_POINTS, SENSOR)
    msg, clock = JointState(name=cell.robot.joint_names), Clock()
    frame_steps = round(1.0 / camera_rate / cell.simulator.timestep) if camera_rate else 0
    factors, end = [], time.perf_counter() + seconds
    window_start, window_sim = time.perf_counter(), cell.time
    while time.perf_counter() < end:
        cell.step()
        stamp = seconds_to_stamp(cell.time)
        position, velocity = cell.simulator.measure()
        msg.header.stamp = stamp
        msg.position, msg.velocity = position.tolist(), velocity.tolist()
        msg.effort = cell.simulator.torque.tolist()
        state_pub.publish(msg)
        clock.clock = stamp
        clock_pub.publish(clock)
        if frame_steps and cell.simulator.steps % frame_steps == 0:
            cloud_pub.publish(xyz_to_cloud(cell.render().points, frame_id, stamp))
        now = time.perf_counter()
        if now - window_start >= WINDOW:
            factors.append((cell.time - window_sim) / (now - window_start))
            window_start, window_sim = now, cell.time
    for publisher in (state_pub, clock_pub, cloud_pub):
        node.destroy_publisher(publisher)
    return np.array(factors)


def node_realtime(seconds: float, camera_rate: float | None, domain: int) -> list[dict]:
    """Run the node in realtime mode; return its simulator statuses, each with 'wall' (s)."""
    camera = ['-p', 'camera_mode:=disabled'] if camera_rate is None else [
        '-p', 'camera_mode:=stream', '-p', f'camera_rate:={camera_rate}']
    args = [sys.executable, '-m', NODE_MODULE, '--ros-args', '-p', 'mode:=realtime', *camera,
            '-p', 'diagnostics_period:=0.5', '--log-level', 'warn']
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    process = subprocess.Popen(args, env=env, stdout=subprocess.DEVNULL)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node('sim_bench_listener', context=context)
    readings = []

    def on_diagnostics(msg: DiagnosticArray) -> None:
        readings.extend({'wall': time.monotonic(), **{kv.key: kv.value for kv in status.values}}
                        for status in msg.status if status.name.endswith(status_keys.SIMULATOR))

    node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, on_diagnostics, RELIABLE)
    if camera_rate is not None:  # the node renders only for a subscriber
        node.create_subscription(PointCloud2, topics.CAMERA_POINTS, lambda _: None, SENSOR,
                                 raw=True)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        start = time.monotonic()
        while not readings and time.monotonic() - start < 60.0:
            executor.spin_once(timeout_sec=0.1)
        readings.clear()
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)
        process.terminate()
        process.wait(10.0)
    return readings


def ray_cast_costs() -> None:
    """Print the cost of one frame at several downsampling factors, cached and uncached."""
    cell = SimulatedCell.from_files()
    model, data = cell.simulator.model, cell.simulator.data
    base = load_camera_settings()
    for downsample in (2, 4, 8):
        camera = dataclasses.replace(base, downsample=downsample)
        cell.camera.configure(camera, cell.camera.noise)
        rays = camera.ray_directions().reshape(-1, 3) @ camera.camera_to_base()[:3, :3].T
        count = len(rays)
        geom, distance = np.zeros(count, np.int32), np.zeros(count)

        def full_cast():
            mujoco.mj_multiRay(model, data, np.array(camera.position), rays.ravel(), None, True,
                               -1, geom, distance, None, count, camera.max_range * 2)

        print(f'{cell.camera.rows}x{cell.camera.cols} = {count:6d} rays '
              f'(downsample {downsample}):  mj_multiRay of every ray against every geom '
              f'{measure(full_cast, repeats=30)}', flush=True)
        print(f'{" " * 38}DepthCamera.render (scene cached, robot rays only, noise) '
              f'{measure(lambda: cell.render(), repeats=30)}', flush=True)
    cell.camera.configure(base, cell.camera.noise)
    frame = cell.render()
    timing = measure(lambda: xyz_to_cloud(frame.points, base.frame_id, seconds_to_stamp(0.0)))
    print(f'PointCloud2 of {cell.camera.ray_count} points: {timing}', flush=True)


def summary(values: np.ndarray) -> str:
    """Return the median, p5 and p95 of the samples, with their count."""
    if values.size == 0:
        return 'no samples'
    p5, median, p95 = np.percentile(values, [5, 50, 95])
    return f'median {median:8.3f}  p5 {p5:8.3f}  p95 {p95:8.3f}  ({values.size} samples)'


def label(busy: bool, camera_rate: float | None) -> str:
    """Describe one configuration."""
    camera = f'{camera_rate:g} Hz' if camera_rate else 'off'
    return f'camera {camera:6s} other core {"busy" if busy else "idle"}'


def run(args) -> None:
    print(f'{header()}\nload average {os.getloadavg()[0]:.1f}', flush=True)
    ray_cast_costs()
    rclpy.init()
    node = rclpy.create_node('sim_bench')
    cases = [(busy, rate) for busy in (False, True) for rate in (None, args.camera_rate)]
    try:
        for busy, rate in cases:
            with BusyCore(busy):
                factors = free_running(node, args.seconds, rate)
            print(f'free-running  {label(busy, rate)}  real-time factor {summary(factors)}',
                  flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    if args.skip_node:
        return
    for domain, (busy, rate) in enumerate(cases, start=150 + os.getpid() % 40):
        with BusyCore(busy):
            readings = node_realtime(args.seconds, rate, domain)
        rates = np.array([float(r[status_keys.PHYSICS_RATE]) for r in readings])
        first, last = readings[0], readings[-1]
        overall = ((float(last[status_keys.SIM_TIME]) - float(first[status_keys.SIM_TIME]))
                   / (last['wall'] - first['wall']))
        print(f'node realtime {label(busy, rate)}  physics rate (Hz) {summary(rates)}')
        print(f'node realtime {label(busy, rate)}  real-time factor over '
              f'{last["wall"] - first["wall"]:.1f} s {overall:.4f}, time dropped '
              f'{last["realtime_dropped_s"]} s, camera frame {last["camera_render_ms"]} ms',
              flush=True)
