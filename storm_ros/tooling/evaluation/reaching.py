"""
``scripts/evaluate reaching``: paper Table 2 and the section 5 ablations in the cell.

One lockstep cell (the four nodes and a bag_recorder) runs every trial: set the
row's planner parameters live (``ros2 param set``; a row's ``torque_controller``
ones too, e.g. the emulated latency), reset the arm to the ready pose, send the
goal stamped GOAL_LEAD after the reset (so it takes effect at the same tick in
every run), wait its experiment's ``trial_duration`` s of sim time from then.
Afterwards the bag is read back and every trial measured by
storm_ros.bag.reaching_metrics. The experiments (goal sets, ablation rows, the paper's
printed row) are config/evaluation.yaml. Writes into ``--out`` the run
(storm_ros.tooling.evaluation.runs), table2.csv, ablation_<name>.csv and .png (medians
with interquartile error bars), trials.csv (every trial), the plots of the
whole run and results.md (storm_ros.tooling.evaluation.report's page of this run).
"""

import argparse
from datetime import datetime
from pathlib import Path
import random
import sys

from storm_ros.bag.plots import plot_record
from storm_ros.bag.reaching_metrics import COLUMNS, format_table
from storm_ros.data import load_yaml
from storm_ros.mpc.mppi_settings import MPPISettings, PLANNER_NODE
from storm_ros.sim.simulated_cell import NODE_NAME as SIMULATOR_NODE
from storm_ros.tooling.cell_launcher import Cell
from storm_ros.tooling.cell_monitor import CellMonitor, GOAL_LEAD
from storm_ros.tooling.evaluation.report import CONFIG, render, TABLE2, write_tables
from storm_ros.tooling.evaluation.runs import measure_run, node_defaults, run_info, save_run, Trial
from tqdm import tqdm


def goal_set(config: dict, name: str, poses: int | None) -> list[tuple[int, dict]]:
    """Return (index in its file, goal) of a goal set, the first ``poses`` of it."""
    spec = config['goal_sets'][name]
    goals = load_yaml(spec['file'])[spec['key']]
    indices = spec['indices'][:poses]
    return [(i, {'position': goals[i]['position'],
                 'orientation': goals[i].get('orientation', goals[i].get('quaternion_xyzw'))})
            for i in indices]


def plan_trials(config: dict, poses: int | None, experiments: list[str],
                max_rows: int | None, duration: float | None = None) -> list[Trial]:
    """
    Table 2 (planner defaults) if asked for, then each ablation's rows.

    Each lasts ``duration`` s of sim time if given, else its experiment's
    ``trial_duration`` or the config's.
    """
    def trials(spec, experiment, row, parameters, simulator=None):
        length = duration or spec.get('trial_duration', config['trial_duration'])
        return [Trial(experiment, row, i, tuple(g['position']), tuple(g['orientation']),
                      parameters, length, simulator or {})
                for i, g in goal_set(config, spec['goals'], poses)]
    plan = trials(config[TABLE2], TABLE2, 'defaults', {}) if TABLE2 in experiments else []
    for name in [e for e in experiments if e != TABLE2]:
        ablation = config['ablations'][name]
        for row in ablation['rows'][:max_rows]:
            plan += trials(ablation, name, row['label'],
                           {**ablation.get('common', {}), **row.get('parameters', {})},
                           row.get(SIMULATOR_NODE))
    return plan


class CellSession:
    """A lockstep cell with a bag recorder that runs trials one after the other."""

    def __init__(self, folder: Path, topics: list[str], domain: int):
        self.bag = folder / 'bag'
        self.cell = Cell(domain, lockstep=True, log_dir=folder / 'logs', bag=self.bag,
                         parameters={'bag_recorder': {'topics': topics}})
        self.monitor = CellMonitor(domain)
        self.defaults = node_defaults()
        self._current: dict[str, dict] = {node: {} for node in self.defaults}

    def start(self) -> None:
        self.monitor.wait_until_ready(timeout=300.0, cell=self.cell)
        # The static scene is captured once; a grid that came in during the first trial
        # would make that trial differ from the same one later in the run.
        self.monitor.wait_for_scene(timeout=60.0)

    def _set(self, node: str, parameters: dict) -> None:
        """Give ``node`` these parameters, and its defaults back for those set before."""
        defaults, current = self.defaults[node], self._current[node]
        wanted = {**{k: defaults[k] for k in current}, **parameters}
        changes = {k: v for k, v in wanted.items() if current.get(k, defaults[k]) != v}
        if changes:
            for name, result in zip(changes, self.monitor.set_parameters(node, changes)):
                if not result.successful:
                    raise RuntimeError(f'{node} {name} = {changes[name]!r} refused: '
                                       f'{result.reason}')
            current.update(changes)

    def run(self, trial: Trial) -> float:
        """Run one trial; return the sim time it ended at."""
        duration = trial.duration
        self._set(PLANNER_NODE, trial.parameters)
        self._set(SIMULATOR_NODE, trial.simulator_parameters)
        start = self.monitor.reset_arm()
        self.monitor.send_goal(trial.position, trial.orientation, stamp=start + GOAL_LEAD)
        end = start + GOAL_LEAD + duration
        self.monitor.wait_for(lambda: self.cell.dead() or self.monitor.sim_time() >= end,
                              120.0 * duration + 60.0, f'{duration} s of sim time')
        if self.cell.dead():
            raise RuntimeError(f'cell nodes exited: {self.cell.dead()} '
                               f'(logs: {self.cell.log_dir})')
        return self.monitor.sim_time()

    def close(self) -> None:
        self.monitor.close()
        self.cell.stop()


def run_trials(args, config: dict, trials: list[Trial], info: dict) -> None:
    """Run every trial in one cell; keep them, their end times and ``info`` in ``--out``."""
    args.out.mkdir(parents=True, exist_ok=False)
    domain = args.domain_id if args.domain_id is not None else random.randint(1, 200)
    print(f'{len(trials)} trials, {sum(t.duration for t in trials):.0f} s of sim time in a '
          f'lockstep cell (ROS_DOMAIN_ID={domain}); output in {args.out}')
    session = CellSession(args.out, config['topics'], domain)
    ends = []
    try:
        session.start()
        for trial in tqdm(trials, desc='trials', unit='trial'):
            ends.append(session.run(trial))
    finally:
        session.close()
        save_run(args.out, info, trials, ends)


def main(argv=None) -> int:
    config = load_yaml(CONFIG)
    parser = argparse.ArgumentParser(prog='scripts/evaluate reaching', description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--out', type=Path,
                        default=Path(datetime.now().strftime('results/reaching_%Y%m%d_%H%M%S')))
    parser.add_argument('--poses', type=int, default=None, help='first N goals of each set')
    experiments = [TABLE2, *config['ablations']]
    parser.add_argument('--experiments', nargs='+', default=experiments, choices=experiments,
                        help='default: all')
    parser.add_argument('--max-rows', type=int, default=None, help='first N rows of each')
    parser.add_argument('--duration', type=float, default=None,
                        help="sim seconds per trial (default: each experiment's)")
    parser.add_argument('--domain-id', type=int, default=None)
    parser.add_argument('--measure', action='store_true',
                        help='measure the finished run in --out again instead of running')
    args = parser.parse_args(argv)
    if not args.measure:
        command = 'scripts/evaluate reaching ' + ' '.join(sys.argv[1:] if argv is None else argv)
        trials = plan_trials(config, args.poses, args.experiments, args.max_rows, args.duration)
        run_trials(args, config, trials, run_info(command.strip()))
    run, metrics, record = measure_run(args.out)
    plot_record(record, metrics, MPPISettings.defaults(), args.out)
    write_tables(run, config)
    page = render([run], [record], metrics, config, args.out)
    (args.out / 'results.md').write_text(page)
    print(page)
    print(format_table([s.row() for s in run.segments], COLUMNS))
    return 0
