"""
The simulated cell doing its main job: reaching goal poses around obstacles.

Starts torque_controller (MuJoCo, realtime unless --lockstep), joint_state_filter,
pointcloud_filter, mppi_planner and bag_recorder as separate processes, sends the goals of
config/demo_goals.yaml one after the other on /goal_pose, and prints per goal
the position / orientation error, time to reach, smallest clearance between the
robot's spheres and the scene obstacles, and the planner's latency. A realtime
run whose commands mostly arrived after their usable end (the watchdog's
trajectory_timeout) says so.
"""

import argparse
from dataclasses import dataclass
from datetime import datetime
import random
import time

from storm_ros import status_keys
from storm_ros.control.torque_law import ACCEPTED, STALE
from storm_ros.data import load_yaml
from storm_ros.settings import parameter_file_values
from storm_ros.tooling.cell_launcher import Cell
from storm_ros.tooling.cell_monitor import CellMonitor

REALTIME_FILE = 'config/realtime.yaml'
"""Overrides of a realtime run on a CPU-only machine (fewer particles)."""


@dataclass
class GoalResult:
    """Outcome of one goal: errors (m, %), time to reach (s sim, None if not), clearance (m)."""

    name: str
    position_error: float
    quaternion_error: float
    time_to_reach: float | None
    min_clearance: float
    latency_ms: str


def load_goals() -> list[dict]:
    """Read config/demo_goals.yaml."""
    return load_yaml('config/demo_goals.yaml')['goals']


def run_goals(monitor: CellMonitor, goals, timeout: float, position_tolerance: float,
              quaternion_tolerance: float, log=print) -> list[GoalResult]:
    """Send each goal, wait until it is reached (or timeout s of sim time), measure."""
    results = []
    for goal in goals:
        monitor.send_goal(goal['position'], goal['orientation'])
        start = monitor.sim_time()
        reached = monitor.wait_until_reached(goal, timeout, position_tolerance,
                                             quaternion_tolerance)
        position_error, quaternion_error = monitor.goal_errors(goal)
        result = GoalResult(goal['name'], position_error, quaternion_error,
                            None if reached is None else reached - start,
                            monitor.min_clearance_since(start), monitor.planner_latency())
        results.append(result)
        log(format_result(result))
    return results


def format_result(r: GoalResult) -> str:
    reach = 'not reached' if r.time_to_reach is None else f'{r.time_to_reach:5.2f} s'
    return (f'{r.name:18s} position error {1e3 * r.position_error:6.2f} mm  '
            f'orientation error {r.quaternion_error:6.3f} %  time to reach {reach}  '
            f'min clearance {1e3 * r.min_clearance:6.1f} mm  planner latency {r.latency_ms}')


def stale_command_hint(simulator: dict[str, str]) -> str | None:
    """
    Explain a realtime run whose commands mostly came too late, or return None.

    simulator: the torque_controller's diagnostic values (commands_stale,
    commands_accepted, command_latency_median_ms, ...).
    """
    stale = int(simulator.get(status_keys.COMMANDS % STALE, 0))
    accepted = int(simulator.get(status_keys.COMMANDS % ACCEPTED, 0))
    if stale <= accepted:
        return None
    return (f'{stale} of {stale + accepted} well-formed commands arrived past their usable '
            f"end (the controller's trajectory_timeout; median latency "
            f'{simulator.get(status_keys.COMMAND_LATENCY % "median", "n/a")} ms): the planner '
            'cannot keep up in real time here; try fewer num_particles or scripts/demo '
            '--lockstep')


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--lockstep', action='store_true',
                        help='lockstep sim time: runs at whatever speed the machine allows')
    parser.add_argument('--timeout', type=float, default=15.0,
                        help='give up on a goal after this long (s of sim time)')
    parser.add_argument('--domain-id', type=int, default=None)
    parser.add_argument('--split-cores', action='store_true',
                        help="give the planner's worker the last CPU to itself, the nodes "
                        'the others')
    parser.add_argument('--bag', default=None,
                        help='record the run into this bag folder (default: '
                        'bags/demo_<date>_<time>)')
    args = parser.parse_args(argv)
    domain = args.domain_id if args.domain_id is not None else random.randint(1, 200)
    bag = args.bag or datetime.now().strftime('bags/demo_%Y%m%d_%H%M%S')
    parameters = {} if args.lockstep else {
        'mppi_planner': parameter_file_values(REALTIME_FILE, 'mppi_planner')}
    cell = Cell(domain, lockstep=args.lockstep, parameters=parameters, bag=bag,
                split_cores=args.split_cores)
    print(f'cell started (ROS_DOMAIN_ID={domain}, {"lockstep" if args.lockstep else "realtime"}'
          f'), logs in {cell.log_dir}, recording to {bag}')
    monitor = CellMonitor(domain)
    try:
        monitor.wait_until_ready(timeout=180.0, cell=cell)
        results = run_goals(monitor, load_goals(), args.timeout, 2e-3, 0.2)
        reached = sum(r.time_to_reach is not None for r in results)
        print(f'{reached}/{len(results)} goals reached; smallest clearance '
              f'{1e3 * min(r.min_clearance for r in results):.1f} mm')
        hint = stale_command_hint(monitor.status_values(status_keys.SIMULATOR))
        if hint is not None:
            print(hint)
        return 0 if reached == len(results) else 1
    except KeyboardInterrupt:
        print('interrupted')
        return 130
    finally:
        monitor.close()
        cell.stop()
        time.sleep(0.1)
        print(f'cell stopped; the metrics of the run: scripts/evaluate metrics {bag}')


if __name__ == '__main__':
    raise SystemExit(main())
