"""
Plots of a cell record (matplotlib, PNG): errors, joints against limits, latency.

Vertical grey lines mark the goals. The stop-cost bound drawn with the joint
velocities is the velocity from which the stop cost's deceleration
(cost.stop.acceleration_fraction x the acceleration limit) stops the joint within
the horizon: above it, the first step of a rollout is penalised (paper Eq 2).
"""

from pathlib import Path

from matplotlib.figure import Figure
import numpy as np
from storm_ros.bag.reaching_metrics import ReachingMetrics
from storm_ros.bag.reader import CellRecord
from storm_ros.mpc.costs.joint_limits import soft_bounds
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.mpc.schedule import time_steps, time_to_end
from storm_ros.robot.model import RobotModel
from storm_ros.robot.transforms import quaternion_error_percent


def _goal_lines(axes, record: CellRecord) -> None:
    for ax in np.atleast_1d(axes).ravel():
        for goal in record.goals:
            ax.axvline(goal.time, color='0.7', lw=0.8, zorder=0)


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def plot_errors(record: CellRecord, metrics: ReachingMetrics, path: Path) -> Path:
    """EE position (mm) and quaternion (%) error to the active goal against time."""
    fig = Figure(figsize=(9, 5))
    top, bottom = fig.subplots(2, 1, sharex=True)
    step = max(1, round(metrics.settings.control_period / np.median(np.diff(record.state_time))))
    t, q = record.state_time[::step], record.position[::step]
    position, quaternion = metrics.ee_poses(q)
    goal_times = np.array([g.time for g in record.goals])
    active = np.searchsorted(goal_times, t, side='right') - 1
    for i, goal in enumerate(record.goals):
        mask = active == i
        top.semilogy(t[mask], 1e3 * np.linalg.norm(position[mask] - goal.position, axis=1),
                     color='C0')
        bottom.semilogy(t[mask], quaternion_error_percent(quaternion[mask], goal.quaternion),
                        color='C1')
    top.axhline(1e3 * metrics.settings.position_tolerance, color='k', ls='--', lw=0.8)
    bottom.axhline(metrics.settings.quaternion_tolerance, color='k', ls='--', lw=0.8)
    top.set_ylabel('position error (mm)')
    bottom.set_ylabel('quaternion error (%)')
    bottom.set_xlabel('time (s)')
    _goal_lines((top, bottom), record)
    return _save(fig, path)


def _joint_grid(robot: RobotModel):
    fig = Figure(figsize=(9, 1.4 * robot.dof))
    axes = fig.subplots(robot.dof, 1, sharex=True)
    axes[-1].set_xlabel('time (s)')
    return fig, axes


def plot_joint_positions(record: CellRecord, robot: RobotModel, planner: MPPISettings,
                         path: Path) -> Path:
    """Joint positions against the hard limits (red) and the soft limits (dashed)."""
    fig, axes = _joint_grid(robot)
    limits = robot.limits
    soft = soft_bounds(limits.lower, limits.upper, planner.cost.joint_limits.margin)
    for j, ax in enumerate(axes):
        ax.plot(record.state_time, record.position[:, j], lw=1)
        ax.axhline(limits.lower[j], color='r', lw=0.8)
        ax.axhline(limits.upper[j], color='r', lw=0.8)
        for bound in soft:
            ax.axhline(bound[j], color='r', ls='--', lw=0.8)
        ax.set_ylabel(f'q{j + 1} (rad)')
    _goal_lines(axes, record)
    return _save(fig, path)


def plot_joint_velocities(record: CellRecord, robot: RobotModel, planner: MPPISettings,
                          path: Path) -> Path:
    """|qd| against the velocity limits (red) and the stop-cost bound at step 0 (dashed)."""
    fig, axes = _joint_grid(robot)
    dt = time_steps(planner.horizon, planner.base_dt, planner.uniform_steps, planner.max_dt)
    horizon = float(time_to_end(dt)[0])
    stop_bound = planner.cost.stop.acceleration_fraction * robot.limits.acceleration * horizon
    for j, ax in enumerate(axes):
        ax.plot(record.state_time, np.abs(record.velocity[:, j]), lw=0.6)
        ax.axhline(robot.limits.velocity[j], color='r', lw=0.8)
        ax.axhline(stop_bound[j], color='r', ls='--', lw=0.8)
        ax.set_ylabel(f'|qd{j + 1}| (rad/s)')
    _goal_lines(axes, record)
    return _save(fig, path)


def plot_latency(record: CellRecord, path: Path) -> Path:
    """Histogram of the planner's per-iteration compute time."""
    fig = Figure(figsize=(6, 3.5))
    ax = fig.subplots()
    values = record.latency_ms
    if len(values):
        ax.hist(values, bins=50, color='C2')
        for q, style in ((50, '-'), (95, '--')):
            ax.axvline(np.percentile(values, q), color='k', ls=style, lw=0.8,
                       label=f'p{q} {np.percentile(values, q):.1f} ms')
        ax.legend()
    ax.set_xlabel('planner iteration (ms)')
    ax.set_ylabel('iterations')
    return _save(fig, path)


def plot_record(record: CellRecord, metrics: ReachingMetrics, planner: MPPISettings,
                folder: str | Path) -> list[Path]:
    """Write the four plots of a record into ``folder``; return their paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    robot = metrics.clearance.robot
    return [plot_errors(record, metrics, folder / 'ee_error.png'),
            plot_joint_positions(record, robot, planner, folder / 'joint_positions.png'),
            plot_joint_velocities(record, robot, planner, folder / 'joint_velocities.png'),
            plot_latency(record, folder / 'planner_latency.png')]
