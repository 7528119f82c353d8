"""
CPU starvation in real time: a competing process takes one core mid-motion.

Starts the realtime demo cell (config/realtime.yaml), sends a goal, and while
the arm moves starts a busy loop pinned to core 0 at raised priority (nice
``--nice``) for ``--seconds`` of wall time, sending the next goal as it starts.
Prints, before / during / after the hog: the command rate at the controller,
the commands accepted and those past their usable end (stale), the
watchdog's brakes, the real-time factor, the planner's worker step and particle
count; then whether the goal sent after the hog was reached. Exits 1 on a
contact, a joint-limit violation or an unreached goal (generous bounds: this
is a script, not a test).
"""

import os
import random
import subprocess
import sys
import time

import numpy as np
from storm_ros import status_keys
from storm_ros.control.torque_law import ACCEPTED, STALE
from storm_ros.settings import parameter_file_values
from storm_ros.sim.simulated_cell import STEP_COUNTERS
from storm_ros.tooling.bench.timing import header
from storm_ros.tooling.cell_launcher import Cell
from storm_ros.tooling.cell_monitor import CellMonitor
from storm_ros.tooling.demo import load_goals, REALTIME_FILE


COUNTERS = (status_keys.COMMANDS % ACCEPTED, status_keys.COMMANDS % STALE,
            status_keys.WATCHDOG_BRAKES)
"""The simulator's counters each phase reports the increase of."""
WARM_UP = 2.0
"""Wall time (s) between the first goal and the first phase: the start-up is not measured."""


def add_arguments(parser) -> None:
    parser.add_argument('--seconds', type=float, default=10.0, help='wall time of the hog')
    parser.add_argument('--nice', type=int, default=-10, help='niceness of the hog')
    parser.add_argument('--reach-timeout', type=float, default=20.0,
                        help='s of sim time for the goal sent after the hog')
    parser.add_argument('--adaptive-particles', action='store_true',
                        help="turn the planner's rate governor on")


def start_hog(nice: int = 0, core: int | None = 0) -> subprocess.Popen:
    """
    Start a busy loop at niceness ``nice`` (root may raise its priority).

    core: the core it is pinned to; None: any, as the scheduler likes.
    """
    def pin():
        if core is not None:
            os.sched_setaffinity(0, {core})
        os.nice(nice)
    return subprocess.Popen([sys.executable, '-c', 'while True: pass'], preexec_fn=pin)


class PhaseMeter:
    """What the cell did over one wall-clock phase, from the monitor's records."""

    def __init__(self, monitor: CellMonitor):
        self.monitor = monitor
        self.wall, self.sim = time.monotonic(), monitor.sim_time()
        self.counters = self._counters()

    def _counters(self) -> dict:
        values = self.monitor.status_values(status_keys.SIMULATOR)
        return {key: int(values.get(key, 0)) for key in COUNTERS}

    def line(self, name: str) -> str:
        wall, sim = time.monotonic() - self.wall, self.monitor.sim_time() - self.sim
        stamps = np.array([t for t, _ in self.monitor.commands()
                           if self.sim <= t <= self.sim + sim])
        rate = (len(stamps) - 1) / (stamps[-1] - stamps[0]) if len(stamps) > 1 else 0.0
        counters = {k: v - self.counters[k] for k, v in self._counters().items()}
        accepted, stale, brakes = (counters[key] for key in COUNTERS)
        planner = self.monitor.status_values(status_keys.PLANNER)
        step = status_keys.reported_median_and_p95(planner, status_keys.WORKER_STEP)
        return (f'{name:7s} {wall:5.1f} s wall  real-time factor {sim / wall:5.2f}  commands '
                f'{rate:5.1f} Hz  accepted {accepted:5d}  stale {stale:4d}  brakes {brakes:3d}'
                f'  worker step median {step[0]} ms p95 {step[1]} ms  particles '
                f'{planner.get(status_keys.PARTICLES_IN_USE, "n/a")}')


def run_phase(monitor: CellMonitor, name: str, seconds: float) -> None:
    meter = PhaseMeter(monitor)
    time.sleep(seconds)
    print(meter.line(name), flush=True)


def run(args) -> int:
    domain = random.randint(1, 200)
    planner = parameter_file_values(REALTIME_FILE, 'mppi_planner')
    planner['adaptive_particles'] = args.adaptive_particles
    print(header())
    cell = Cell(domain, lockstep=False, parameters={'mppi_planner': planner})
    monitor = CellMonitor(domain)
    goals = load_goals()
    print(f'task: the realtime cell, {planner["num_particles"]} particles, adaptive particles '
          f'{args.adaptive_particles}; a busy loop on core 0 (nice {args.nice}) for '
          f'{args.seconds} s mid-motion')
    try:
        monitor.wait_until_ready(timeout=240.0, cell=cell)
        monitor.send_goal(goals[0]['position'], goals[0]['orientation'])
        time.sleep(WARM_UP)
        run_phase(monitor, 'before', 4.0)
        hog = start_hog(args.nice)
        try:
            monitor.send_goal(goals[1]['position'], goals[1]['orientation'])
            run_phase(monitor, 'during', args.seconds)
        finally:
            hog.kill()
            hog.wait()
        goal = goals[2]
        monitor.send_goal(goal['position'], goal['orientation'])
        meter = PhaseMeter(monitor)
        reached = monitor.wait_until_reached(goal, args.reach_timeout, 2e-3, 0.2)
        print(meter.line('after'))
        position_error, quaternion_error = monitor.goal_errors(goal)
        print(f'goal after the hog ({goal["name"]}): '
              + (f'reached in {reached - meter.sim:.2f} s of sim time' if reached is not None
                 else 'not reached') + f', {1e3 * position_error:.2f} mm, '
              f'{quaternion_error:.3f} %')
        time.sleep(1.5)  # the simulator's diagnostics come once per second
        values = monitor.status_values(status_keys.SIMULATOR)
        faults = {key: int(values[key])
                  for key in (status_keys.STEPS % name for name in STEP_COUNTERS)}
        print('safety: ' + ', '.join(f'{key} {n}' for key, n in faults.items()))
        return 0 if reached is not None and not any(faults.values()) else 1
    finally:
        monitor.close()
        cell.stop()
