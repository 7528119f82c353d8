"""
The whole cell in realtime mode: achieved planner rate and command latency.

Starts the four nodes (torque_controller realtime), keeps the arm moving
between two goals, and for each particle count (set live with a parameter
client, as ``ros2 param set`` would) measures over a window of sim time: the
rate of commands the controller accepts (its own counter, between two of its
status reports), the latency from the state stamp to the command's arrival at
the controller (median / p95), and the worker's compute time; and the CPU
share of every process over the window (the planner's worker process apart
from the rest, the plumbing). Its monitor hears neither /clock nor poses nor
commands, so the measurement takes little of what it measures. Prints the
largest particle count that sustains the control rate.
"""

import os
import random
import time

from storm_ros import status_keys
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.tooling.bench.cpu import CpuWindow
from storm_ros.tooling.bench.timing import header
from storm_ros.tooling.cell_launcher import Cell
from storm_ros.tooling.cell_monitor import CellMonitor
from storm_ros.tooling.demo import load_goals


def add_arguments(parser) -> None:
    parser.add_argument('--particles', type=int, nargs='+', default=[100, 200, 300, 500])
    parser.add_argument('--window', type=float, default=4.0, help='s of sim time per count')
    parser.add_argument('--worker-threads', type=int, default=None,
                        help='torch threads of the planner worker (default: config/planner.yaml)')
    parser.add_argument('--split-cores', action='store_true',
                        help="the planner's worker on the last CPU, the nodes on the others")


def run(args) -> None:
    domain = random.randint(1, 200)
    planner = {'num_particles': args.particles[0]}
    if args.worker_threads is not None:
        planner['worker_threads'] = args.worker_threads
    print(header())
    cell = Cell(domain, lockstep=False, parameters={'mppi_planner': planner},
                split_cores=args.split_cores)
    monitor = CellMonitor(domain, motion=False)
    period = MPPISettings.defaults().control_period
    goals = load_goals()
    print(f'task: the four cell nodes, realtime, full cost stack, horizon '
          f'{MPPISettings.defaults().horizon}; target {1 / period:.0f} Hz')
    sustained = None
    try:
        monitor.wait_until_ready(timeout=240.0, cell=cell)
        cpu = CpuWindow({**{name: p.process.pid for name, p in cell.processes.items()},
                         'benchmark monitor': os.getpid()}, with_children=['mppi_planner'])
        for index, count in enumerate(args.particles):
            result = monitor.set_parameters('mppi_planner', {'num_particles': count})[0]
            assert result.successful, f'num_particles {count} refused: {result.reason}'
            goal = goals[index % len(goals)]
            monitor.send_goal(goal['position'], goal['orientation'])
            after = monitor.sim_time() + 1.0
            start, first = monitor.wait_for(lambda: monitor.accepted_commands(after), 60.0,
                                            'the window start')
            cpu.start()
            end, last = monitor.wait_for(lambda: monitor.accepted_commands(start + args.window),
                                         60.0 + 10 * args.window, 'the measuring window')
            shares = cpu.shares()
            rate = (last - first) / (end - start)
            time.sleep(1.5)  # diagnostics are published once per second
            controller = monitor.status_values(status_keys.SIMULATOR)
            planner = monitor.status_values(status_keys.PLANNER)
            latency, step, start_error = (
                status_keys.reported_median_and_p95(values, key)
                for values, key in ((controller, status_keys.COMMAND_LATENCY),
                                    (planner, status_keys.WORKER_STEP),
                                    (controller, status_keys.START_ERROR)))
            print(f'particles {count:5d}  commands accepted {rate:6.1f} Hz  latency '
                  'state->controller '
                  f'median {latency[0]} ms p95 {latency[1]} ms  worker step median {step[0]} '
                  f'ms p95 {step[1]} ms  real-time factor '
                  f'{controller.get(status_keys.REAL_TIME_FACTOR, "n/a")}  start delay '
                  f'{planner.get(status_keys.START_DELAY, "n/a")} ms, start error median '
                  f'{start_error[0]} mm p95 {start_error[1]} mm', flush=True)
            plumbing = sum(v for k, v in shares.items() if k != 'mppi_planner child')
            print('    CPU % of one core: ' + ', '.join(
                f'{name} {100 * share:.0f}' for name, share in shares.items())
                + f'; all but the worker {100 * plumbing:.0f}', flush=True)
            if rate >= 0.98 / period:
                sustained = count
        print(f'largest particle count sustaining {1 / period:.0f} Hz: {sustained}')
    finally:
        monitor.close()
        cell.stop()
