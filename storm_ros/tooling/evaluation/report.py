"""
``scripts/evaluate report RUN [RUN ...]``: the reaching experiments as one page.

Measures each finished run folder of ``scripts/evaluate reaching`` again from
its bag and writes docs/results.md (figures into docs/figures/): per
experiment of config/evaluation.yaml, in that file's order, its title and
``about`` text, a table of each row's median and interquartile range over its
poses (steps: summed), and a figure of the same with error bars. The page
names every run's command, machine, date and commit. ``scripts/evaluate
reaching`` writes the same page for its own run into its folder.
"""

import argparse
import os
from pathlib import Path

from matplotlib.figure import Figure
import numpy as np
from storm_ros.bag.plots import plot_errors, plot_joint_velocities
from storm_ros.bag.reaching_metrics import ReachingMetrics, SegmentMetrics, write_csv
from storm_ros.bag.reader import CellRecord
from storm_ros.data import load_yaml
from storm_ros.mpc.mppi_settings import MPPISettings, PLANNER_NODE
from storm_ros.sim.simulated_cell import NODE_NAME as SIMULATOR_NODE
from storm_ros.tooling.evaluation.runs import measure_run, node_defaults, Run, Trial

CONFIG = 'config/evaluation.yaml'
TABLE2 = 'table2'
TABLE2_COLUMNS = ['position_error_mm', 'quaternion_error_pct', 'joint_path_length_rad',
                  'ee_path_length_m', 'max_joint_velocity_rad_s', 'time_to_reach_s',
                  'min_clearance_mm']
ABLATION_COLUMNS = ['position_error_mm', 'quaternion_error_pct', 'jerk_rad_s3',
                    'max_joint_velocity_rad_s', 'self_collision_steps', 'joint_limit_steps',
                    'time_to_reach_s', 'overshoot_mm']
PANELS = [('position_error_mm', 'position error (mm)', True),
          ('quaternion_error_pct', 'quaternion error (%)', True),
          ('max_joint_velocity_rad_s', 'max joint velocity (rad/s)', False),
          ('time_to_reach_s', 'time to reach (s), poses reached', False)]
INTRO = """\
Every number here was measured by `scripts/evaluate reaching` in the lockstep
cell (the four nodes as separate processes over DDS, MuJoCo physics at 1 kHz,
the planner defaults of `config/planner.yaml` at the commit named below unless
a row says otherwise) and computed from the bag the run recorded
(`storm_ros/bag/reaching_metrics.py` defines every column). Each trial resets the arm
to the ready pose, sends one goal and runs its experiment's trial duration of
sim time. Errors are medians over the trial's last 0.5 s (the paper's "last 50
timesteps"); "reached" counts the poses inside 1 mm and 0.1 % for 0.2 s.
Cells give the median over a row's poses and, in brackets, the interquartile
range; step counts are sums over the poses. In lockstep the machine's speed
changes a run's wall time, not its numbers. Each reset starts a new episode,
so a trial's numbers do not depend on where it falls in its run ("Repeats",
at the end)."""


def quartiles(values) -> tuple[float, float, float]:
    """Return the median, first and third quartile of the finite values (NaN if none)."""
    values = np.asarray(values, float)
    values = values[np.isfinite(values)]
    if not len(values):
        return (float('nan'),) * 3
    q1, median, q3 = np.percentile(values, [25, 50, 75])
    return float(median), float(q1), float(q3)


def summary_row(label: str, segments: list[SegmentMetrics], columns: list[str]) -> dict:
    """Return a row's poses, reached, each column's median, _q1 and _q3 (steps: their sum)."""
    row = {'row': label, 'poses': len(segments),
           'reached': int(sum(np.isfinite(s.time_to_reach_s) for s in segments))}
    for column in columns:
        values = [getattr(s, column) for s in segments]
        if column.endswith('_steps'):
            row[column] = int(np.sum(values))
        else:
            row[column], row[f'{column}_q1'], row[f'{column}_q3'] = quartiles(values)
    return row


def _number(value) -> str:
    return f'{value:.4g}' if isinstance(value, float) else str(value)


def markdown_table(rows: list[dict], columns: list[str]) -> str:
    """Return rows as a markdown table; a column with _q1/_q3 shows 'median (q1-q3)'."""
    def cell(row, column):
        value = row.get(column, '')
        if f'{column}_q1' in row and np.isfinite(value):
            return f'{_number(value)} ({_number(row[column + "_q1"])}-' \
                   f'{_number(row[column + "_q3"])})'
        return _number(value)
    lines = ['| ' + ' | '.join(columns) + ' |', '|' + '---|' * len(columns)]
    lines += ['| ' + ' | '.join(cell(row, c) for c in columns) + ' |' for row in rows]
    return '\n'.join(lines)


def errorbar_plot(title: str, groups: dict[str, list[SegmentMetrics]], path: Path) -> None:
    """Per row: the median over its poses with interquartile error bars, one panel per metric."""
    fig = Figure(figsize=(12, 3.2))
    labels = list(groups)
    for ax, (column, name, log) in zip(fig.subplots(1, len(PANELS)), PANELS):
        stats = np.array([quartiles([getattr(s, column) for s in groups[label]])
                          for label in labels])
        x = np.arange(len(labels))
        ax.errorbar(x, stats[:, 0], yerr=[stats[:, 0] - stats[:, 1], stats[:, 2] - stats[:, 0]],
                    fmt='o', capsize=4)
        if column == 'position_error_mm':
            ax.axhline(1.0, color='grey', linestyle=':', linewidth=1)
        if log:
            ax.set_yscale('log')
        ax.set_xticks(x, labels, rotation=30, fontsize=8)
        ax.set_xlim(-0.5, len(labels) - 0.5)
        ax.set_title(name, fontsize=9)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def _groups(runs: list[Run], experiment: str) -> dict[str, list[SegmentMetrics]]:
    groups: dict[str, list[SegmentMetrics]] = {}
    for run in runs:
        for trial, segment in zip(run.trials, run.segments):
            if trial.experiment == experiment:
                groups.setdefault(trial.row, []).append(segment)
    return groups


def ablation_rows(runs: list[Run], experiment: str) -> list[dict]:
    """Return one summary_row per row of an ablation, in the order the rows ran."""
    return [summary_row(label, group, ABLATION_COLUMNS)
            for label, group in _groups(runs, experiment).items()]


def table2_rows(runs: list[Run], config: dict) -> list[dict]:
    """Return Table 2: one row per goal, the median (interquartile range) and the paper's."""
    pairs = [(t, s) for run in runs for t, s in zip(run.trials, run.segments)
             if t.experiment == TABLE2]
    return [*({'row': f'goal {t.goal_index}', **s.row()} for t, s in pairs),
            summary_row('storm_ros (median)', [s for _, s in pairs], TABLE2_COLUMNS),
            {'row': 'paper STORM (real robot)', **config['paper_table2']}]


def _table2_figures(runs: list[Run], records: list[CellRecord], metrics: ReachingMetrics,
                    figures: Path, link: str) -> list[str]:
    """Plot the EE errors and joint velocities of the Table 2 trials; return their links."""
    run, record = next((run, record) for run, record in zip(runs, records)
                       if any(t.experiment == TABLE2 for t in run.trials))
    indices = [i for i, t in enumerate(run.trials) if t.experiment == TABLE2]
    after = indices[-1] + 1  # trial i is the bag's goal i
    end = record.goals[after].time if after < len(record.goals) else np.inf
    part = record.between(record.goals[indices[0]].time, end)
    errors, velocities = figures / 'table2_ee_error.png', figures / 'table2_joint_velocities.png'
    plot_errors(part, metrics, errors)
    plot_joint_velocities(part, metrics.clearance.robot, MPPISettings.defaults(), velocities)
    return [f'![EE error against time]({link}{errors.name})',
            f'![joint velocities]({link}{velocities.name})']


REPEATS_ABOUT = """\
The same trial (goal, planner and simulator parameters, duration) as a row of
several experiments, at other places of their runs. Each reset starts a new
episode (planner and simulator noise start over, docs/lockstep.md), so
repeats agree to about 0.01 mm: two rows differ only by more than this."""


def _hashable(value):
    return tuple(_hashable(v) for v in value) if isinstance(value, (list, tuple)) else value


def _trial_key(trial: Trial, defaults: dict) -> tuple:
    """Return what makes two trials the same trial: goal, effective parameters, duration."""
    planner = {**defaults[PLANNER_NODE], **trial.parameters}
    simulator = {**defaults[SIMULATOR_NODE], **trial.simulator_parameters}
    return (trial.position, trial.orientation, trial.duration,
            *(tuple(sorted((k, _hashable(v)) for k, v in p.items()))
              for p in (planner, simulator)))


def repeat_rows(runs: list[Run]) -> list[dict]:
    """Return, per trial run more than once, the spread of its final position error."""
    defaults = node_defaults()
    groups: dict[tuple, list[tuple[Trial, SegmentMetrics]]] = {}
    for run in runs:
        for trial, segment in zip(run.trials, run.segments):
            groups.setdefault(_trial_key(trial, defaults), []).append((trial, segment))
    rows = []
    for repeats in groups.values():
        if len(repeats) < 2:
            continue
        errors = np.array([s.position_error_mm for _, s in repeats])
        first = repeats[0][0]
        rows.append({
            'goal': f'{first.goal_index} ({first.position[0]:.2f}, {first.position[1]:.2f}, '
                    f'{first.position[2]:.2f})',
            'repeats': len(repeats),
            'reached': int(sum(np.isfinite(s.time_to_reach_s) for _, s in repeats)),
            'position_error_mm min': float(errors.min()),
            'median': float(np.median(errors)), 'max': float(errors.max()),
            'rows': ', '.join(f'{t.experiment} {t.row}' for t, _ in repeats)})
    return rows


def render(runs: list[Run], records: list[CellRecord], metrics: ReachingMetrics, config: dict,
           figures: Path, link: str = '') -> str:
    """
    Return the page of ``runs`` (markdown) and write its figures into ``figures``.

    records: each run's CellRecord (for the Table 2 figures); metrics: the
    ReachingMetrics they were measured with; link: the figures folder as the
    page links it (relative to the page).
    """
    done = {t.experiment for run in runs for t in run.trials}
    text = ["# Results: the paper's experiments in simulation", '', INTRO, '',
            '| run | command | machine | date | commit | note |', '|---|---|---|---|---|---|']
    text += [f'| {run.folder.name} | `{run.info["command"]}` | {run.info["machine"]} | '
             f'{run.info["date"]} | {run.info["commit"]} | {run.info.get("note", "")} |'
             for run in runs]
    for name in [TABLE2, *config['ablations']]:
        if name not in done:
            continue
        spec = config[TABLE2] if name == TABLE2 else config['ablations'][name]
        text += ['', f'## {spec["title"]}', '', spec['about'].strip(), '']
        if name == TABLE2:
            columns = ['row', *TABLE2_COLUMNS, 'reached']
            text += [markdown_table(table2_rows(runs, config), columns), '',
                     *_table2_figures(runs, records, metrics, figures, link)]
            continue
        errorbar_plot(spec['title'], _groups(runs, name), figures / f'ablation_{name}.png')
        text += [markdown_table(ablation_rows(runs, name),
                                ['row', 'poses', 'reached', *ABLATION_COLUMNS]), '',
                 f'![{name}]({link}ablation_{name}.png)']
    repeats = repeat_rows(runs)
    if repeats:
        text += ['', '## Repeats', '', REPEATS_ABOUT, '',
                 markdown_table(repeats, list(repeats[0]))]
    return '\n'.join(text) + '\n'


def write_tables(run: Run, config: dict) -> None:
    """Write trials.csv, table2.csv and ablation_<name>.csv into the run's folder."""
    write_csv([{'experiment': t.experiment, 'row': t.row, 'goal': t.goal_index, **s.row()}
               for t, s in zip(run.trials, run.segments)], run.folder / 'trials.csv')
    for name in dict.fromkeys(t.experiment for t in run.trials):
        if name == TABLE2:
            write_csv(table2_rows([run], config), run.folder / 'table2.csv')
        else:
            write_csv(ablation_rows([run], name), run.folder / f'ablation_{name}.csv')


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog='scripts/evaluate report', description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('runs', type=Path, nargs='+', help='run folders of scripts/evaluate '
                        'reaching; an experiment in two of them is an error')
    parser.add_argument('--page', type=Path, default=Path('docs/results.md'))
    parser.add_argument('--figures', type=Path, default=Path('docs/figures'))
    args = parser.parse_args(argv)
    runs, all_metrics, records = zip(*(measure_run(folder) for folder in args.runs))
    seen: dict[str, Path] = {}
    for run in runs:
        for experiment in dict.fromkeys(t.experiment for t in run.trials):
            if experiment in seen:
                parser.error(f'{experiment} is in {seen[experiment]} and {run.folder}')
            seen[experiment] = run.folder
    args.figures.mkdir(parents=True, exist_ok=True)
    link = os.path.relpath(args.figures, args.page.parent)
    args.page.write_text(render(list(runs), list(records), all_metrics[0], load_yaml(CONFIG),
                                args.figures, f'{link}/'))
    print(f'wrote {args.page} and its figures in {args.figures}')
    return 0
