"""
``scripts/evaluate balance``: the ball-balancing task of paper section 4.1 (Fig. 2).

One lockstep cell (torque_controller with the tray-and-ball scene,
joint_state_filter, mppi_planner with ``task: balance``; the overrides of
config/balance.yaml, no camera, no pointcloud_filter) runs every episode: reset
the arm to its initial configuration and the ball to a random offset on the
tray (``/torque_controller/reset``), then record the true ball centre in the
tray frame (``/ball/ground_truth``, 30 Hz of sim time) for ``--duration`` s of
sim time. The planner sees only the noisy ``/ball/position``.

Per episode: the ball's start distance from the tray centre, the median
distance over the last ``--window`` s (the paper's 3.9 cm median), the largest
and the final distance, whether it ever left the tray (its centre past an
edge), and the largest tray tilt (from the planner's /storm/ee_pose, the pose
of the filtered joint state). Writes into ``--out``: balance.png (ball x-y trajectories in the tray
frame, one line per episode, as Fig. 2, next to the distance over time),
episodes.csv, trajectories.npz; prints the table. Exit code 0 when every
episode keeps the ball on the tray and the median over all episodes is below
``--target``, else 1.
"""

import argparse
from dataclasses import dataclass
from pathlib import Path
import random
import threading
import time

from geometry_msgs.msg import PointStamped, PoseStamped
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
import numpy as np
from storm_ros import topics
from storm_ros.bag.reaching_metrics import format_table, write_csv
from storm_ros.nodes.messages import pose_to_arrays, stamp_to_seconds
from storm_ros.nodes.qos import RELIABLE
from storm_ros.robot.transforms import quat_xyzw_to_matrix
from storm_ros.settings import parameter_file_values
from storm_ros.tooling.cell_launcher import Cell
from storm_ros.tooling.cell_monitor import CellMonitor
from storm_ros.world.scene import Scene, Tray
from tqdm import tqdm

BALANCE_FILE = 'config/balance.yaml'
BALANCE_NODES = ('torque_controller', 'joint_state_filter', 'mppi_planner')
PAPER_MEDIAN = 0.039
"""The paper's median ball distance from the tray centre on the real robot (m)."""


def balance_parameters() -> dict[str, dict]:
    """
    Return the cell's parameter overrides per node from config/balance.yaml.

    The planner's balance_scene_file is the simulator's sim.scene_file, so
    the planner models the tray the simulator holds.
    """
    parameters = {node: parameter_file_values(BALANCE_FILE, node) for node in
                  ('torque_controller', 'mppi_planner')}
    parameters['mppi_planner']['balance_scene_file'] = (
        parameters['torque_controller']['sim.scene_file'])
    return parameters


@dataclass
class Episode:
    """
    One episode: sample times (T,) s since its start, ball centres (T, 3) m in the tray frame.

    max_tilt: largest tray tilt (rad, angle of its normal from vertical);
    wall_time: wall-clock seconds the episode took.
    """

    time: np.ndarray
    ball: np.ndarray
    max_tilt: float
    wall_time: float

    @property
    def distance(self) -> np.ndarray:
        """Return how far the ball centre is from the tray centre in the tray plane: (T,) m."""
        return np.linalg.norm(self.ball[:, :2], axis=1)

    def median_distance(self, window: float) -> float:
        """Return the median distance (m) over the last ``window`` s of the episode."""
        return float(np.median(self.distance[self.time >= self.time[-1] - window]))

    def left_tray(self, tray: Tray) -> bool:
        """Whether the ball centre was ever off the tray surface."""
        return not bool(np.all(tray.on_surface(self.ball)))


class BallRecorder:
    """
    Records on a monitor's node the true ball and the tray tilt.

    /ball/ground_truth: (stamp s, tray-frame centre (3,) m); /storm/ee_pose:
    (stamp s, tilt rad) of the tray held as ``tray`` says.
    """

    def __init__(self, monitor: CellMonitor, tray: Tray):
        self._lock = threading.Lock()
        self._samples: list[tuple[float, np.ndarray]] = []
        self._tilts: list[tuple[float, float]] = []
        self._tray = tray
        monitor.node.create_subscription(PointStamped, topics.BALL_GROUND_TRUTH, self._on_ball,
                                         RELIABLE)
        monitor.node.create_subscription(PoseStamped, topics.EE_POSE, self._on_pose,
                                         RELIABLE)

    def _on_pose(self, msg: PoseStamped) -> None:
        position, quaternion = pose_to_arrays(msg.pose)
        rotation, _ = self._tray.pose(quat_xyzw_to_matrix(quaternion), position)
        tilt = float(np.arccos(np.clip(rotation[2, 2], -1.0, 1.0)))
        with self._lock:
            self._tilts.append((stamp_to_seconds(msg.header.stamp), tilt))

    def max_tilt(self, start: float, end: float) -> float:
        """Return the largest tray tilt (rad) stamped in [start, end] (0 if none)."""
        with self._lock:
            return max((a for t, a in self._tilts if start <= t <= end), default=0.0)

    def _on_ball(self, msg: PointStamped) -> None:
        point = np.array([msg.point.x, msg.point.y, msg.point.z])
        with self._lock:
            self._samples.append((stamp_to_seconds(msg.header.stamp), point))

    def latest(self) -> float | None:
        """Return the stamp (s) of the newest sample, None before the first."""
        with self._lock:
            return self._samples[-1][0] if self._samples else None

    def since(self, start: float, end: float) -> tuple[np.ndarray, np.ndarray]:
        """Return times (T,) s relative to start and centres (T, 3) of stamps in [start, end]."""
        with self._lock:
            samples = [(t, p) for t, p in self._samples if start - 1e-9 <= t <= end + 1e-9]
        if not samples:
            return np.zeros(0), np.zeros((0, 3))
        return (np.array([t for t, _ in samples]) - start, np.array([p for _, p in samples]))


def run_episodes(domain: int, episodes: int, duration: float, log_dir: Path | None = None,
                 progress=None, startup_timeout: float = 240.0,
                 wall_per_sim_second: float = 60.0, during=None) -> list[Episode]:
    """
    Run episodes of ``duration`` s of sim time in one lockstep balance cell (ROS domain).

    progress(sim_seconds) is called as the episodes advance; during(monitor,
    episode index) right after each reset (tests use it to inject bad input).
    Raises RuntimeError when a node dies, TimeoutError when the cell stalls.
    """
    cell = Cell(domain, lockstep=True, parameters=balance_parameters(), log_dir=log_dir,
                nodes=BALANCE_NODES)
    scene = Scene.load(balance_parameters()['torque_controller']['sim.scene_file'])
    monitor = CellMonitor(domain, scene)
    recorder = BallRecorder(monitor, scene.tray)
    results = []
    try:
        monitor.wait_until_ready(startup_timeout, cell)
        for index in range(episodes):
            started = time.monotonic()
            start = monitor.reset_arm()
            if during is not None:
                during(monitor, index)
            end = start + duration
            reported = 0.0
            deadline = time.monotonic() + 30.0 + wall_per_sim_second * duration
            while (recorder.latest() or -1.0) < end:
                if cell.dead():
                    raise RuntimeError(f'cell nodes exited: {cell.dead()} (logs: '
                                       f'{cell.log_dir})')
                if time.monotonic() > deadline:
                    raise TimeoutError(f'episode {index} stalled at sim time '
                                       f'{recorder.latest()} (logs: {cell.log_dir})')
                now = max(0.0, min((recorder.latest() or start) - start, duration))
                if progress is not None and now > reported:
                    progress(now - reported)
                    reported = now
                time.sleep(0.05)
            if progress is not None:
                progress(duration - reported)
            results.append(Episode(*recorder.since(start, end), recorder.max_tilt(start, end),
                                   time.monotonic() - started))
    finally:
        monitor.close()
        cell.stop()
    return results


def plot(episodes: list[Episode], tray: Tray, window: float, path: Path) -> Path:
    """Write Fig. 2 (ball x-y in the tray frame per episode) and distance over time as PNG."""
    figure = Figure(figsize=(11, 5), layout='constrained')
    trajectories, distances = figure.subplots(1, 2, width_ratios=[1, 1.3])
    half = 100 * tray.half_extent
    trajectories.add_patch(Rectangle(
        (-half[0], -half[1]), 2 * half[0], 2 * half[1], fill=False, color='0.3', lw=1.5))
    for i, episode in enumerate(episodes):
        xy = 100 * episode.ball[:, :2]
        line, = trajectories.plot(xy[:, 0], xy[:, 1], lw=1, label=f'episode {i + 1}')
        trajectories.plot(*xy[0], 'o', color=line.get_color(), ms=5)
        distances.plot(episode.time, 100 * episode.distance, lw=1, color=line.get_color())
    trajectories.plot(0, 0, 'k+', ms=12)
    trajectories.set(xlabel='x in the tray frame (cm)', ylabel='y in the tray frame (cm)',
                     aspect='equal', xlim=(-1.1 * half[0], 1.1 * half[0]),
                     ylim=(-1.1 * half[1], 1.1 * half[1]),
                     title='Ball trajectories (dots: start)')
    median = np.median([e.median_distance(window) for e in episodes])
    last = episodes[0].time[-1] - window if episodes else 0.0
    distances.axvspan(last, episodes[0].time[-1] if episodes else 1.0, color='0.92')
    distances.axhline(100 * PAPER_MEDIAN, color='r', ls='--', lw=1, label='paper median 3.9 cm')
    distances.set(xlabel='time (s)', ylabel='distance from the tray centre (cm)',
                  title=f'Median over the last {window:g} s (grey): {100 * median:.2f} cm')
    distances.legend(loc='upper right')
    figure.savefig(path, dpi=120)
    return path


COLUMNS = ('episode', 'start_cm', 'median_last_cm', 'max_cm', 'final_cm', 'left_tray',
           'max_tilt_deg', 'samples', 'wall_s')


def rows(episodes: list[Episode], tray: Tray, window: float) -> list[dict]:
    """Return one table row per episode (COLUMNS)."""
    return [{'episode': i + 1, 'start_cm': 100 * e.distance[0],
             'median_last_cm': 100 * e.median_distance(window), 'max_cm': 100 * e.distance.max(),
             'final_cm': 100 * e.distance[-1], 'left_tray': e.left_tray(tray),
             'max_tilt_deg': float(np.degrees(e.max_tilt)), 'samples': len(e.time),
             'wall_s': e.wall_time} for i, e in enumerate(episodes)]


def main(argv=None) -> int:
    """Run the balance evaluation; return 0 when it meets the target, 1 otherwise."""
    parser = argparse.ArgumentParser(prog='scripts/evaluate balance', description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--episodes', type=int, default=10, help='episodes (default 10)')
    parser.add_argument('--duration', type=float, default=30.0,
                        help='sim seconds per episode (default 30)')
    parser.add_argument('--window', type=float, default=20.0,
                        help='the median distance is taken over the last WINDOW s (default 20)')
    parser.add_argument('--target', type=float, default=100 * PAPER_MEDIAN,
                        help='median distance to beat, cm (default: the paper, 3.9)')
    parser.add_argument('--out', type=Path, default=Path('results/balance'),
                        help='output folder (default results/balance)')
    parser.add_argument('--domain-id', type=int, default=None,
                        help='ROS_DOMAIN_ID of the cell (default: random in 1-200)')
    args = parser.parse_args(argv)
    if args.episodes < 1 or not 0 < args.window <= args.duration:
        parser.error('need --episodes >= 1 and 0 < --window <= --duration')
    args.out.mkdir(parents=True, exist_ok=True)
    tray = Scene.load(balance_parameters()['torque_controller']['sim.scene_file']).tray
    with tqdm(total=args.episodes * args.duration, unit='sim s', desc='balance',
              bar_format='{l_bar}{bar}| {n:.0f}/{total:.0f} sim s [{elapsed}<{remaining}]'
              ) as bar:
        domain = args.domain_id if args.domain_id is not None else random.randint(1, 200)
        episodes = run_episodes(domain, args.episodes, args.duration, args.out / 'logs',
                                bar.update)
    table = rows(episodes, tray, args.window)
    write_csv(table, args.out / 'episodes.csv')
    np.savez(args.out / 'trajectories.npz',
             **{f'episode_{i + 1}_time': e.time for i, e in enumerate(episodes)},
             **{f'episode_{i + 1}_ball': e.ball for i, e in enumerate(episodes)})
    figure = plot(episodes, tray, args.window, args.out / 'balance.png')
    median = float(np.median([r['median_last_cm'] for r in table]))
    left = sum(r['left_tray'] for r in table)
    print(format_table(table, list(COLUMNS)))
    print(f'median distance over the last {args.window:g} s: {median:.2f} cm '
          f'(target < {args.target:g} cm); ball left the tray in {left} of '
          f'{len(table)} episodes')
    print(f'wrote {figure}, {args.out / "episodes.csv"}, {args.out / "trajectories.npz"}')
    return 0 if median < args.target and left == 0 else 1
