"""
The paper's reaching metrics (Table 2 and section 5) per goal segment of a cell record.

A segment runs from one goal to the next (the last to the end of the record).
The arm's motion is the filtered joint state taken once per control period
(at 1 kHz its noise would add up into the path lengths). Per segment:

- position / quaternion error: medians over the last ``final_window`` s (the
  paper's "last 50 timesteps" of 10 ms), mm and 100 (1 - |<q, q_goal>|) %;
- joint path length sum_k |q_k+1 - q_k|_2 (rad), EE path length (m);
- max joint velocity: largest |qd| of any joint (rad/s);
- time to reach: first time both errors are inside the tolerances and stay
  there for ``hold`` s (s after the goal; NaN if never);
- overshoot: the largest distance the end effector regains after its closest
  approach so far (mm; ``overshoot``, issue 3's stop-cost measure);
- min clearance between the robot's spheres and the obstacles (mm), steps in
  self-collision (largest sphere penetration > 0) and steps outside the soft
  joint limits (the joint-limit cost's range: paper Tables 3 and 4);
- jerk: median over steps of |d qdd / dt|_2 of the commanded accelerations
  (rad/s^3), the smoothness the sampler controls;
- planner latency median / p95 (ms) of the iterations in the segment.
"""

import csv
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np
from storm_ros.bag.reader import CellRecord
from storm_ros.collision.clearance import Clearance
from storm_ros.mpc.costs.joint_limits import soft_bounds
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.robot.transforms import matrix_to_quat_xyzw, quaternion_error_percent
import torch


def goal_errors(position, quaternion, goal_position, goal_quaternion):
    """
    Return the errors of EE poses to a goal: position (...) m, quaternion (...) %.

    position (..., 3) m and quaternion (..., 4) x, y, z, w in the base frame;
    goal_position (3,), goal_quaternion (4,) likewise.
    """
    distance = np.linalg.norm(np.asarray(position) - goal_position, axis=-1)
    return distance, quaternion_error_percent(quaternion, goal_quaternion)


def overshoot(distance) -> float:
    """
    Return the largest distance regained after the closest approach so far.

    distance (T,): distance to the goal over time (any unit; the result has
    it). Past the goal this is the classic overshoot. It also counts a curved
    approach that recedes for a while on its way; a projection on the
    start-goal line would instead count a curve that crosses the goal plane
    off to the side, though it never came closer and went back.
    """
    distance = np.asarray(distance, float)
    return float((distance - np.minimum.accumulate(distance)).max())


@dataclass(frozen=True)
class MetricSettings:
    """
    How segments are measured.

    control_period (s) and joint_limit_margin (share of the range) are the
    planner's; final_window (s), reach tolerances (m, %: the targets of the
    reaching tests) and hold (s) are the evaluation's.
    """

    control_period: float
    joint_limit_margin: float
    final_window: float = 0.5
    position_tolerance: float = 1e-3
    quaternion_tolerance: float = 0.1
    hold: float = 0.2

    @classmethod
    def for_planner(cls, planner: MPPISettings, **changes) -> 'MetricSettings':
        """Take the control period and the joint-limit margin from the planner's settings."""
        return cls(planner.control_period, planner.cost.joint_limits.margin, **changes)


@dataclass
class SegmentMetrics:
    """Metrics of one goal segment (units in the field names)."""

    goal: int
    start_s: float
    duration_s: float
    position_error_mm: float
    quaternion_error_pct: float
    joint_path_length_rad: float
    ee_path_length_m: float
    max_joint_velocity_rad_s: float
    time_to_reach_s: float
    overshoot_mm: float
    min_clearance_mm: float
    self_collision_steps: int
    joint_limit_steps: int
    jerk_rad_s3: float
    latency_median_ms: float
    latency_p95_ms: float

    def row(self) -> dict:
        """Return the columns as a dict."""
        return asdict(self)


COLUMNS = [f.name for f in fields(SegmentMetrics)]


class ReachingMetrics:
    """Computes SegmentMetrics for the goal segments of cell records."""

    def __init__(self, clearance: Clearance, settings: MetricSettings):
        self.clearance = clearance
        self.settings = settings
        limits = clearance.robot.limits
        self._soft_lower, self._soft_upper = soft_bounds(limits.lower, limits.upper,
                                                         settings.joint_limit_margin)

    def ee_poses(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Return EE positions (N, 3) m and quaternions (N, 4) x, y, z, w of q (N, n) rad."""
        result = self.clearance.kinematics(torch.as_tensor(np.asarray(q, float)),
                                           jacobian=False, spheres=False)
        return result.ee_position.numpy(), matrix_to_quat_xyzw(result.ee_rotation.numpy())

    def segments(self, record: CellRecord) -> list[SegmentMetrics]:
        """Return the metrics of every goal segment of ``record``."""
        ends = [g.time for g in record.goals[1:]] + [record.state_time[-1] + 1e-9]
        return [self.segment(record, i, end) for i, end in enumerate(ends)]

    def segment(self, record: CellRecord, index: int, end: float) -> SegmentMetrics:
        """Return the metrics of goal ``index`` over [its time, end) s."""
        s = self.settings
        goal = record.goals[index]
        inside = np.flatnonzero((record.state_time >= goal.time) & (record.state_time < end))
        if len(inside) < 2:
            raise ValueError(f'goal {index} at {goal.time:.3f} s has fewer than two states')
        t = record.state_time[inside]
        _, first = np.unique(np.floor((t - t[0]) / s.control_period + 1e-6), return_index=True)
        steps = inside[first]
        t, q = record.state_time[steps], record.position[steps]
        position, quaternion = self.ee_poses(q)
        position_error, quaternion_error = goal_errors(position, quaternion, goal.position,
                                                       goal.quaternion)
        window = t >= t[-1] - s.final_window
        return SegmentMetrics(
            goal=index, start_s=float(goal.time), duration_s=float(t[-1] - goal.time),
            position_error_mm=float(1e3 * np.median(position_error[window])),
            quaternion_error_pct=float(np.median(quaternion_error[window])),
            joint_path_length_rad=float(np.linalg.norm(np.diff(q, axis=0), axis=1).sum()),
            ee_path_length_m=float(np.linalg.norm(np.diff(position, axis=0), axis=1).sum()),
            max_joint_velocity_rad_s=float(np.abs(record.velocity[inside]).max()),
            time_to_reach_s=self._time_to_reach(t, position_error, quaternion_error) - goal.time,
            overshoot_mm=1e3 * overshoot(position_error),
            min_clearance_mm=float(1e3 * self.clearance.obstacles(q).min()),
            self_collision_steps=int(np.sum(self.clearance.self_penetration(q) > 0)),
            joint_limit_steps=int(np.sum(np.any((q < self._soft_lower) |
                                                (q > self._soft_upper), axis=1))),
            jerk_rad_s3=self._jerk(record, goal.time, end),
            **self._latency(record, goal.time, end))

    def _time_to_reach(self, t, position_error, quaternion_error) -> float:
        s = self.settings
        ok = (position_error < s.position_tolerance) & (quaternion_error < s.quaternion_tolerance)
        since = None
        for time, inside in zip(t, ok):
            since = (time if since is None else since) if inside else None
            if since is not None and time - since >= s.hold:
                return float(since)
        return float('nan')

    @staticmethod
    def _jerk(record: CellRecord, start: float, end: float) -> float:
        inside = (record.command_time >= start) & (record.command_time < end)
        # A command re-sent for a waiting lockstep tick repeats its stamp: keep the first.
        t, first = np.unique(record.command_time[inside], return_index=True)
        qdd = record.command_acceleration[inside][first]
        if len(t) < 2:
            return float('nan')
        jerk = np.diff(qdd, axis=0) / np.diff(t)[:, None]
        return float(np.median(np.linalg.norm(jerk, axis=1)))

    @staticmethod
    def _latency(record: CellRecord, start: float, end: float) -> dict:
        values = record.latency_ms[(record.latency_time >= start) & (record.latency_time < end)]
        if not len(values):
            return {'latency_median_ms': float('nan'), 'latency_p95_ms': float('nan')}
        return {'latency_median_ms': float(np.median(values)),
                'latency_p95_ms': float(np.percentile(values, 95))}


def format_table(rows: list[dict], columns: list[str] | None = None) -> str:
    """Return rows of equal keys as an aligned plain-text table."""
    columns = columns or list(rows[0])
    text = [list(columns)] + [[_cell(row[c]) for c in columns] for row in rows]
    widths = [max(len(line[i]) for line in text) for i in range(len(columns))]
    return '\n'.join('  '.join(v.rjust(w) for v, w in zip(line, widths)) for line in text)


def _cell(value) -> str:
    if isinstance(value, float):
        return f'{value:.4g}'
    return str(value)


def write_csv(rows: list[dict], path: str | Path) -> None:
    """Write rows as CSV; the columns are every key in order of appearance."""
    columns = list(dict.fromkeys(key for row in rows for key in row))
    with open(path, 'w', newline='') as stream:
        writer = csv.DictWriter(stream, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
