"""
``scripts/evaluate reaching``: paper Table 2 and the section 5 ablations in the cell.

One lockstep cell (the four nodes and a bag_recorder) runs every trial: set the
row's planner parameters live (``ros2 param set``; a row's ``torque_controller``
ones too, e.g. the emulated latency), reset the arm to the ready pose, send the
goal stamped GOAL_LEAD after the reset (so it takes effect at the same tick in
every run), wait its experiment's ``trial_duration`` s of sim time from then. Afterwards the bag
is read back and every trial measured by storm_ros.bag.metrics. The
experiments (goal sets, ablation rows, the paper's printed row) are
config/evaluation.yaml. Writes into ``--out``: table2.csv, ablation_<name>.csv
and .png (box plots as the paper's figures), trials.csv (every trial), the
plots of the whole run and results.md (all tables, the command, the machine,
the date).
"""

import argparse
import dataclasses
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
import random
import sys

from matplotlib.figure import Figure
import numpy as np
from storm_ros.bag.metrics import (
    COLUMNS, format_table, ReachingMetrics, SegmentMetrics, write_csv)
from storm_ros.bag.plots import plot_record
from storm_ros.bag.reader import CellRecord
from storm_ros.bench.timing import machine
from storm_ros.cell import Cell
from storm_ros.cell_monitor import CellMonitor, GOAL_LEAD
from storm_ros.data import load_yaml
from storm_ros.evaluation.metrics import read_for_metrics
from storm_ros.mpc.settings import MPPISettings, PLANNER_FILE, PLANNER_NODE
from storm_ros.settings import parameter_file_values
from storm_ros.sim.cell import NODE_NAME as SIMULATOR_NODE, PARAMETER_FILE as SIMULATOR_FILE
from tqdm import tqdm
import yaml

CONFIG = 'config/evaluation.yaml'
TABLE2 = 'table2'
TABLE2_COLUMNS = ['position_error_mm', 'quaternion_error_pct', 'joint_path_length_rad',
                  'ee_path_length_m', 'max_joint_velocity_rad_s']
ABLATION_COLUMNS = ['position_error_mm', 'quaternion_error_pct', 'jerk_rad_s3',
                    'max_joint_velocity_rad_s', 'self_collision_steps', 'joint_limit_steps',
                    'time_to_reach_s', 'overshoot_mm']


@dataclass(frozen=True)
class Trial:
    """One goal from the ready pose with one row's planner (and simulator) parameters."""

    experiment: str
    row: str
    goal_index: int
    position: tuple
    orientation: tuple
    parameters: dict
    duration: float
    simulator_parameters: dict = dataclasses.field(default_factory=dict)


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
        self.defaults = {PLANNER_NODE: parameter_file_values(PLANNER_FILE, PLANNER_NODE),
                         SIMULATOR_NODE: parameter_file_values(SIMULATOR_FILE, SIMULATOR_NODE)}
        self._current: dict[str, dict] = {node: {} for node in self.defaults}

    def start(self) -> None:
        self.monitor.wait_until_ready(timeout=300.0, cell=self.cell)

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


def measure(bag: Path, trials: list[Trial], ends: list[float],
            planner: MPPISettings) -> tuple[list[SegmentMetrics], ReachingMetrics, CellRecord]:
    """Read the bag back and measure every trial."""
    metrics, record = read_for_metrics(bag, planner)
    if len(record.goals) != len(trials):
        raise RuntimeError(f'{bag} holds {len(record.goals)} goals for {len(trials)} trials')
    return [metrics.segment(record, i, end) for i, end in enumerate(ends)], metrics, record


def _median_row(label: str, segments: list[SegmentMetrics], columns: list[str]) -> dict:
    """Medians over the poses (steps: sums); time to reach over the poses that reached."""
    row = {'row': label, 'poses': len(segments)}
    for column in columns:
        values = np.array([getattr(s, column) for s in segments], float)
        finite = values[np.isfinite(values)]
        if column.endswith('_steps'):
            row[column] = int(values.sum())
        else:
            row[column] = float(np.median(finite)) if len(finite) else float('nan')
    row['reached'] = int(sum(np.isfinite(s.time_to_reach_s) for s in segments))
    return row


def box_plot(name: str, groups: dict[str, list[SegmentMetrics]], path: Path) -> Path:
    """Box plots per row: final-window errors (pooled), jerk and max joint velocity per pose."""
    fig = Figure(figsize=(11, 3.2))
    axes = fig.subplots(1, 4)
    labels = list(groups)
    panels = [
        ('position error (mm), last 0.5 s', lambda s: s.window_position_errors_mm),
        ('quaternion error (%), last 0.5 s', lambda s: s.window_quaternion_errors_pct),
        ('jerk (rad/s^3)', lambda s: [s.jerk_rad_s3]),
        ('max joint velocity (rad/s)', lambda s: [s.max_joint_velocity_rad_s])]
    for ax, (title, values) in zip(axes, panels):
        data = [np.concatenate([np.atleast_1d(values(s)) for s in groups[label]])
                for label in labels]
        data = [d[np.isfinite(d)] for d in data]
        ax.boxplot(data, showfliers=False)
        ax.set_xticks(range(1, len(labels) + 1), labels, rotation=30)
        ax.set_title(title, fontsize=9)
    fig.suptitle(name.replace('_', ' '))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def markdown_table(rows: list[dict], columns: list[str]) -> str:
    """Return rows as a markdown table of ``columns``."""
    def cell(value):
        return f'{value:.4g}' if isinstance(value, float) else str(value)
    lines = ['| ' + ' | '.join(columns) + ' |', '|' + '---|' * len(columns)]
    lines += ['| ' + ' | '.join(cell(row.get(c, '')) for c in columns) + ' |' for row in rows]
    return '\n'.join(lines)


def report(out: Path, config: dict, trials: list[Trial], segments: list[SegmentMetrics],
           command: str) -> str:
    """Write the CSVs, box plots and results.md; return results.md's text."""
    rows = [{'experiment': t.experiment, 'row': t.row, 'goal': t.goal_index, **s.row()}
            for t, s in zip(trials, segments)]
    write_csv(rows, out / 'trials.csv')
    text = [f'# Reaching results\n\nCommand: `{command}`  \nMachine: {machine()}  \n'
            f'Date: {datetime.now():%Y-%m-%d %H:%M}\n']
    table2 = [(t, s) for t, s in zip(trials, segments) if t.experiment == TABLE2]
    if table2:
        columns = [*TABLE2_COLUMNS, 'time_to_reach_s', 'min_clearance_mm']
        pose_rows = [{'row': f'goal {t.goal_index}', **s.row()} for t, s in table2]
        summary = [_median_row('storm_ros (median)', [s for _, s in table2], columns),
                   {'row': 'paper STORM (real robot)', **config['paper_table2']}]
        write_csv(pose_rows + summary, out / 'table2.csv')
        columns = ['row', *columns, 'reached']
        text += ['## Table 2 analogue: hard poses from the ready pose\n',
                 markdown_table(pose_rows + summary, columns), '',
                 '![errors](ee_error.png)', '']
    for name in dict.fromkeys(t.experiment for t in trials if t.experiment != TABLE2):
        groups: dict[str, list[SegmentMetrics]] = {}
        for t, s in zip(trials, segments):
            if t.experiment == name:
                groups.setdefault(t.row, []).append(s)
        summary = [_median_row(label, group, ABLATION_COLUMNS) for label, group in groups.items()]
        write_csv(summary, out / f'ablation_{name}.csv')
        box_plot(name, groups, out / f'ablation_{name}.png')
        text += [f'## Ablation: {name.replace("_", " ")}\n',
                 markdown_table(summary, ['row', 'poses', 'reached', *ABLATION_COLUMNS]), '',
                 f'![{name}](ablation_{name}.png)', '']
    result = '\n'.join(text)
    (out / 'results.md').write_text(result)
    return result


def save_run(out: Path, trials: list[Trial], ends: list[float]) -> None:
    """Keep what was run next to the bag, so a run can be measured again (``--measure``)."""
    runs = [{**dataclasses.asdict(t), 'position': list(t.position),
             'orientation': list(t.orientation), 'end': end} for t, end in zip(trials, ends)]
    (out / 'trials.yaml').write_text(yaml.safe_dump(runs, sort_keys=False))


def load_run(out: Path) -> tuple[list[Trial], list[float]]:
    runs = yaml.safe_load((out / 'trials.yaml').read_text())
    trials = [Trial(r['experiment'], r['row'], r['goal_index'], tuple(r['position']),
                    tuple(r['orientation']), r['parameters'], r['duration'],
                    r.get('simulator_parameters', {}))
              for r in runs]
    return trials, [r['end'] for r in runs]


def run_trials(args, config: dict, trials: list[Trial]) -> list[float]:
    """Run every trial in one cell; return their end times (s, sim)."""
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
        save_run(args.out, trials, ends)
    return ends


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
    if args.measure:
        trials, ends = load_run(args.out)
    else:
        trials = plan_trials(config, args.poses, args.experiments, args.max_rows, args.duration)
        ends = run_trials(args, config, trials)
    planner = MPPISettings.defaults()
    segments, metrics, record = measure(args.out / 'bag', trials, ends, planner)
    plot_record(record, metrics, planner, args.out)
    command = 'scripts/evaluate reaching ' + ' '.join(argv if argv is not None else sys.argv[1:])
    print(report(args.out, config, trials, segments, command.strip()))
    print(format_table([s.row() for s in segments], COLUMNS))
    return 0
