"""
Restarts after ``kill -9``: how often the restarted pointcloud_filter is never heard.

Starts a lockstep cell, then ``--restarts`` times: sends a goal, kills the
pointcloud_filter (SIGKILL) mid-motion, starts it again 1.6 s later (as
test/test_cell_faults.py does) and waits ``--timeout`` s of wall time for the
planner to build a grid from the scene it captures again. A restart whose
scene never comes is a miss; the filter is then killed and started once more.
``--transport udp`` runs every node on Fast DDS's UDP transport alone
(storm_ros.tooling.cell_launcher.UDP_ONLY), ``shm`` on the default (shared memory and UDP).
``--hogs`` busy loops share the cores meanwhile: misses need a loaded machine.
Prints each restart and the miss count (docs/reliability.md).
"""

import random
import time

from storm_ros import topics
from storm_ros.nodes.diagnostics import INPUT_CHECK_PERIOD, INPUT_TIMEOUT
from storm_ros.tooling.bench.starvation import start_hog
from storm_ros.tooling.bench.timing import header
from storm_ros.tooling.cell_launcher import Cell, UDP_ONLY
from storm_ros.tooling.cell_monitor import CellMonitor
from storm_ros.tooling.demo import load_goals

RESTART_DELAY = INPUT_TIMEOUT + INPUT_CHECK_PERIOD + 1.0
"""Wall time (s) from the kill to the restart: the loss report is due, and 1 s more
(as in test/test_cell_faults.py)."""
NODE = 'pointcloud_filter'


def add_arguments(parser) -> None:
    parser.add_argument('--restarts', type=int, default=40)
    parser.add_argument('--transport', choices=('shm', 'udp'), default='shm')
    parser.add_argument('--hogs', type=int, default=2, help='busy loops beside the cell')
    parser.add_argument('--timeout', type=float, default=60.0,
                        help='wall s to wait for the scene after a restart')


def restart(cell: Cell, monitor: CellMonitor, timeout: float) -> float | None:
    """Kill and restart the filter; return the wall s until its scene is in, None: never."""
    scenes = monitor.scene_clouds()
    cell.kill(NODE)
    time.sleep(RESTART_DELAY)
    cell.start(NODE, Cell.time_parameters(NODE, lockstep=True))
    start = time.monotonic()
    try:
        monitor.wait_for_scene(timeout, after=scenes)
    except TimeoutError:
        return None
    return time.monotonic() - start


def run(args) -> int:
    domain = random.randint(1, 200)
    env = UDP_ONLY if args.transport == 'udp' else None
    print(header())
    print(f'task: {args.restarts} restarts of the {NODE} after kill -9, lockstep cell, '
          f'transport {args.transport}, {args.hogs} busy loops beside it')
    hogs = [start_hog(core=None) for _ in range(args.hogs)]
    cell = Cell(domain, lockstep=True, env=env)
    monitor = CellMonitor(domain)
    misses = 0
    try:
        monitor.wait_until_ready(timeout=240.0, cell=cell)
        monitor.wait_for_scene(args.timeout)  # the first capture is counted before a kill
        goals = load_goals()
        for index in range(args.restarts):
            goal = goals[index % len(goals)]
            monitor.send_goal_until_accepted(goal['position'], goal['orientation'])
            moving_from = monitor.sim_time()
            monitor.wait_for(lambda: monitor.sim_time() > moving_from + 0.3, 120.0, 'motion')
            seconds = restart(cell, monitor, args.timeout)
            if seconds is not None:
                print(f'restart {index + 1}: scene after {seconds:.1f} s', flush=True)
                continue
            misses += 1
            print(f'restart {index + 1}: MISS, no scene within {args.timeout:.0f} s; camera '
                  f'subscribers {monitor.subscribers(topics.CAMERA_POINTS)}, the filter says '
                  f'{monitor.status_values("/" + NODE)}', flush=True)
            again = restart(cell, monitor, args.timeout)
            print(f'restart {index + 1}: killed and started again: '
                  + ('MISS again' if again is None else f'scene after {again:.1f} s'),
                  flush=True)
    finally:
        monitor.close()
        cell.stop()
        for hog in hogs:
            hog.kill()
            hog.wait()
    print(f'misses: {misses} of {args.restarts} restarts ({args.transport})')
    return 0
