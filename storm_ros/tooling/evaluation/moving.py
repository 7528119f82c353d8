"""
``scripts/evaluate moving``: a box crosses the arm's path while it holds a goal.

The paper's qualitative dynamic-obstacle demo (and its "future work"),
measured. Per speed of the box and goal of config/evaluation.yaml's
``moving_obstacle`` section one trial in a fresh lockstep cell (the four nodes
with the overrides of config/moving_obstacle.yaml: the scene
config/scene_moving.yaml with the box's speed replaced, a streaming
point-cloud filter): the goal stamped FRESH_GOAL_STAMP, the box crosses (its
script runs from start-up), then ``settle`` s of sim time to be back at the
goal. A fresh cell, not a reset: a reset lands at a tick set by the wall clock,
and what the filter and planner carry over it (micro-radians) grows into a
different give-way when the box comes (docs/lockstep.md); a fresh cell plans
the same in every run.

Per trial: the physics steps in contact with an obstacle (the simulator's
count), the smallest clearance of the commanded states' spheres to the
obstacles where they were at each stamp (negative: the sphere model
penetrates; the real geoms may still be apart), whether and when after the box
stopped the arm was back at its goal (BACK_AT_GOAL), its position error at the
end of the trial, and the age of the
scene clouds when their grid reached the planner (sim time: in lockstep the
perception chain runs between ticks). Writes into ``--out``: trials.csv,
speeds.csv, moving.png (contacts and clearance against speed, median and
interquartile range) and the per-speed scene files and logs.
"""

import argparse
from dataclasses import dataclass
from pathlib import Path
import random

from matplotlib.figure import Figure
import numpy as np
from storm_ros import status_keys
from storm_ros.bag.reaching_metrics import format_table, write_csv
from storm_ros.data import data_path, load_yaml
from storm_ros.settings import parameter_file_values
from storm_ros.tooling.cell_launcher import Cell
from storm_ros.tooling.cell_monitor import CellMonitor, GOAL_LEAD
from storm_ros.world.scene import Scene
from tqdm import tqdm
import yaml

MOVING_FILE = 'config/moving_obstacle.yaml'
EVALUATION_FILE = 'config/evaluation.yaml'
FRESH_GOAL_STAMP = 0.5
"""Sim time (s) at which the goal of a trial in a fresh cell is stamped: the monitor is
ready by 0.01 s here, and the arm is at the goal before the box comes (2 s)."""
BACK_AT_GOAL = {'position_tolerance': 5e-3, 'quaternion_tolerance': 0.5}
"""When the arm counts as back at its goal after the crossing (m, %, held 0.2 s): the
question is the give-way and the return, not the last millimetre (that is Table 2's)."""


def moving_parameters(scene_file: str | None = None) -> dict[str, dict]:
    """Return the cell's overrides per node from config/moving_obstacle.yaml (scene replaced)."""
    parameters = {node: parameter_file_values(MOVING_FILE, node)
                  for node in ('torque_controller', 'pointcloud_filter', 'mppi_planner')}
    if scene_file is not None:
        parameters['torque_controller']['sim.scene_file'] = str(scene_file)
    return parameters


def experiment() -> dict:
    """Return config/evaluation.yaml's moving_obstacle section."""
    return load_yaml(EVALUATION_FILE)['moving_obstacle']


def moving_scene(path: Path, **changes) -> Path:
    """Write the moving scene with ``changes`` to every moving obstacle at path; return it."""
    source = data_path(moving_parameters()['torque_controller']['sim.scene_file'])
    content = yaml.safe_load(Path(source).read_text())
    content['base'] = str(data_path(content['base']))
    content['moving_obstacles'] = [{**item, **changes} for item in content['moving_obstacles']]
    path = path.resolve()
    path.write_text(yaml.safe_dump(content, sort_keys=False))
    return path


def scene_at_speed(speed: float, folder: Path) -> Path:
    """Write the moving scene with every moving obstacle at ``speed`` (m/s); return its path."""
    return moving_scene(folder / f'scene_{speed:g}.yaml', speed=speed)


@dataclass(frozen=True)
class CrossingTrial:
    """What one crossing of the box did (see the module docstring)."""

    speed: float
    goal: int
    contact_steps: int
    min_clearance_mm: float
    reached_after_s: float
    final_error_mm: float
    scene_age_median_ms: float
    scene_age_p95_ms: float

    def row(self) -> dict:
        return dict(self.__dict__)


class CrossingCell:
    """A lockstep cell of the moving scene, and the monitor that runs its trials."""

    def __init__(self, domain: int, scene_file: Path | str | None = None,
                 log_dir: Path | None = None, parameters: dict | None = None):
        """Start the cell; scene_file replaces config/moving_obstacle.yaml's, parameters add."""
        overrides = moving_parameters(scene_file)
        for node, values in (parameters or {}).items():
            overrides[node] = {**overrides.get(node, {}), **values}
        self.cell = Cell(domain, lockstep=True, parameters=overrides, log_dir=log_dir)
        self.scene = Scene.load(overrides['torque_controller']['sim.scene_file'])
        self.monitor = CellMonitor(domain, self.scene)
        (self.box,) = self.scene.moving_obstacles

    def start(self, timeout: float = 240.0) -> None:
        self.monitor.wait_until_ready(timeout, self.cell)

    def contact_steps(self, at_least: float) -> int:
        """Return the simulator's obstacle-contact steps (diagnostics of sim time >= at_least)."""
        def fresh():
            values = self.monitor.status_values(status_keys.SIMULATOR)
            return values if float(values.get(status_keys.SIM_TIME, -1.0)) >= at_least else None
        return int(self.monitor.wait_for(fresh, 60.0, 'simulator diagnostics')[
            status_keys.STEPS % 'obstacle_contact'])

    def cross(self, goal: dict, settle: float, index: int = 0,
              reset: bool = True) -> CrossingTrial:
        """
        Hold goal ``index`` while the box crosses, then allow settle s to be back at it.

        reset: first reset the arm (and the box's script), the goal stamped
        GOAL_LEAD after it; else (a fresh cell) from start-up, the goal stamped
        FRESH_GOAL_STAMP, which raises RuntimeError if the goal took effect
        at another tick.
        """
        monitor = self.monitor
        start = monitor.reset_arm() if reset else 0.0
        before = self.contact_steps(start)
        stamp = start + GOAL_LEAD if reset else FRESH_GOAL_STAMP
        monitor.send_goal(goal['position'], goal['orientation'], stamp=stamp)
        passed = start + self.box.motion_start + self.box.motion_duration
        monitor.wait_for(lambda: self.cell.dead() or monitor.sim_time() >= passed,
                         60.0 * (passed - start) + 60.0, 'the box to pass')
        if self.cell.dead():
            raise RuntimeError(f'cell nodes exited: {self.cell.dead()} (logs: '
                               f'{self.cell.log_dir})')
        reached = monitor.wait_until_reached(goal, settle, **BACK_AT_GOAL)
        end = monitor.sim_time()
        position_error = monitor.goal_errors(goal)[0]
        planner = monitor.status_values(status_keys.PLANNER)
        if not reset and planner.get(status_keys.GOAL_APPLIED_AT) != f'{stamp:.3f}':
            raise RuntimeError(f'the goal stamped {stamp} s took effect at '
                               f'{planner.get(status_keys.GOAL_APPLIED_AT)} s')
        speed = round(float(np.linalg.norm(self.box.velocity)), 6)
        return CrossingTrial(
            speed, index, self.contact_steps(end) - before,
            1e3 * monitor.min_clearance_since(start),
            float('nan') if reached is None else max(reached - passed, 0.0),
            1e3 * position_error,
            float(planner.get(status_keys.SCENE_AGE % 'median', 'nan')),
            float(planner.get(status_keys.SCENE_AGE % 'p95', 'nan')))

    def close(self) -> None:
        self.monitor.close()
        self.cell.stop()


def summary(trials: list[CrossingTrial]) -> list[dict]:
    """Return one row per speed: contacts, clearance quartiles, goals reached, scene age."""
    rows = []
    for speed in dict.fromkeys(t.speed for t in trials):
        group = [t for t in trials if t.speed == speed]
        clearance = np.percentile([t.min_clearance_mm for t in group], [25, 50, 75])
        after = [t.reached_after_s for t in group if np.isfinite(t.reached_after_s)]
        rows.append({
            'speed_m_s': speed, 'trials': len(group),
            'trials_with_contact': sum(t.contact_steps > 0 for t in group),
            'contact_steps': sum(t.contact_steps for t in group),
            'min_clearance_q25_mm': clearance[0], 'min_clearance_median_mm': clearance[1],
            'min_clearance_q75_mm': clearance[2], 'reached': len(after),
            'reached_after_median_s': float(np.median(after)) if after else float('nan'),
            'final_error_median_mm': float(np.median([t.final_error_mm for t in group])),
            'scene_age_median_ms': float(np.median([t.scene_age_median_ms for t in group]))})
    return rows


def plot(rows: list[dict], path: Path) -> Path:
    """Contacts and clearance (median, interquartile range) against the box's speed."""
    figure = Figure(figsize=(9, 3.4), layout='constrained')
    contacts, clearance = figure.subplots(1, 2)
    speeds = [r['speed_m_s'] for r in rows]
    contacts.bar(speeds, [r['contact_steps'] for r in rows], width=0.05)
    contacts.set(xlabel='box speed (m/s)', ylabel='physics steps in contact (all trials)',
                 title='Contacts')
    median = np.array([r['min_clearance_median_mm'] for r in rows])
    spread = np.array([[m - r['min_clearance_q25_mm'], r['min_clearance_q75_mm'] - m]
                       for m, r in zip(median, rows)]).T
    clearance.errorbar(speeds, median, yerr=spread, fmt='o-', capsize=4)
    clearance.axhline(0.0, color='r', lw=1, ls='--')
    clearance.set(xlabel='box speed (m/s)', ylabel='smallest sphere clearance (mm)',
                  title='Clearance (median, interquartile range)')
    figure.savefig(path, dpi=120)
    return path


def main(argv=None) -> int:
    """Run the moving-obstacle rows; return 0."""
    config = experiment()
    parser = argparse.ArgumentParser(prog='scripts/evaluate moving', description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--speeds', type=float, nargs='+', default=config['speeds'],
                        help='box speeds (m/s), one cell each')
    parser.add_argument('--goals', type=int, default=len(config['goals']),
                        help='first N goals (trials per speed)')
    parser.add_argument('--out', type=Path, default=Path('results/moving'))
    parser.add_argument('--domain-id', type=int, default=None)
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    goals = config['goals'][:args.goals]
    domain = args.domain_id if args.domain_id is not None else random.randint(1, 200)
    trials = []
    with tqdm(total=len(args.speeds) * len(goals), desc='crossings', unit='trial') as bar:
        for speed in args.speeds:
            scene = scene_at_speed(speed, args.out)
            for index, goal in enumerate(goals):
                crossing = CrossingCell(domain, scene, args.out / f'logs_{speed:g}_{index}')
                try:
                    crossing.start()
                    trials.append(crossing.cross(goal, config['settle'], index, reset=False))
                finally:
                    crossing.close()
                bar.set_postfix(speed=speed, contacts=trials[-1].contact_steps)
                bar.update()
    rows = summary(trials)
    write_csv([t.row() for t in trials], args.out / 'trials.csv')
    write_csv(rows, args.out / 'speeds.csv')
    figure = plot(rows, args.out / 'moving.png')
    print(format_table([t.row() for t in trials], list(trials[0].row())))
    print(format_table(rows, list(rows[0])))
    print(f'wrote {args.out / "trials.csv"}, {args.out / "speeds.csv"}, {figure}')
    return 0
