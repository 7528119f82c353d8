"""
A run folder of ``scripts/evaluate reaching``: its trials, how it was made, its metrics.

The folder holds the cell's bag (bag/), trials.yaml (every trial and the sim
time it ended at) and run.yaml (command, machine, date, commit, and an optional note), so that
``scripts/evaluate report`` and ``--measure`` measure a run again from its bag.
A run cut short keeps the trials it finished (its bag also holds the goal of
the trial it was in); a run's trials may also be cut to a prefix by hand.
"""

import dataclasses
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
import subprocess

import numpy as np
from storm_ros.bag.reaching_metrics import ReachingMetrics, SegmentMetrics
from storm_ros.bag.reader import CellRecord
from storm_ros.mpc.mppi_settings import MPPISettings, PLANNER_FILE, PLANNER_NODE
from storm_ros.settings import parameter_file_values
from storm_ros.sim.simulated_cell import (
    NODE_NAME as SIMULATOR_NODE, PARAMETER_FILE as SIMULATOR_FILE)
from storm_ros.tooling.bench.timing import machine
from storm_ros.tooling.evaluation.bag_metrics import read_for_metrics
import yaml

TRIALS_FILE = 'trials.yaml'
INFO_FILE = 'run.yaml'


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


@dataclass
class Run:
    """A measured run: its folder, info (INFO_FILE), trials and their metrics."""

    folder: Path
    info: dict
    trials: list[Trial]
    segments: list[SegmentMetrics]


def node_defaults() -> dict[str, dict]:
    """Return the parameter files' values of the nodes a trial sets (planner, simulator)."""
    return {PLANNER_NODE: parameter_file_values(PLANNER_FILE, PLANNER_NODE),
            SIMULATOR_NODE: parameter_file_values(SIMULATOR_FILE, SIMULATOR_NODE)}


def run_info(command: str) -> dict:
    """Return the command, machine, date and commit of a run starting now."""
    try:
        commit = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'],
                                cwd=Path(__file__).resolve().parent, capture_output=True,
                                text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        commit = 'unknown'
    return {'command': command, 'machine': machine(),
            'date': f'{datetime.now():%Y-%m-%d %H:%M}', 'commit': commit}


def save_run(folder: Path, info: dict, trials: list[Trial], ends: list[float]) -> None:
    """Keep what was run next to the bag."""
    (folder / INFO_FILE).write_text(yaml.safe_dump(info, sort_keys=False))
    runs = [{**dataclasses.asdict(t), 'position': list(t.position),
             'orientation': list(t.orientation), 'end': end} for t, end in zip(trials, ends)]
    (folder / TRIALS_FILE).write_text(yaml.safe_dump(runs, sort_keys=False))


def load_run(folder: Path) -> tuple[dict, list[Trial], list[float]]:
    """Return the info, trials and end times (s, sim) that save_run kept."""
    runs = yaml.safe_load((folder / TRIALS_FILE).read_text())
    trials = [Trial(r['experiment'], r['row'], r['goal_index'], tuple(r['position']),
                    tuple(r['orientation']), r['parameters'], r['duration'],
                    r.get('simulator_parameters', {}))
              for r in runs]
    info = yaml.safe_load((folder / INFO_FILE).read_text())
    return info, trials, [r['end'] for r in runs]


def measure(bag: Path, trials: list[Trial], ends: list[float],
            planner: MPPISettings) -> tuple[list[SegmentMetrics], ReachingMetrics, CellRecord]:
    """Read the bag back and measure every trial: trial i is the bag's goal i."""
    metrics, record = read_for_metrics(bag, planner)
    sent = [goal.position for goal in record.goals[:len(trials)]]
    if len(sent) < len(trials) or not np.allclose(sent, [t.position for t in trials],
                                                  atol=1e-6):
        raise RuntimeError(f"the goals in {bag} are not the {len(trials)} trials' goals")
    return [metrics.segment(record, i, end) for i, end in enumerate(ends)], metrics, record


def measure_run(folder: Path) -> tuple[Run, ReachingMetrics, CellRecord]:
    """Measure a finished run folder from its bag (planner defaults for the metrics)."""
    info, trials, ends = load_run(folder)
    segments, metrics, record = measure(folder / 'bag', trials, ends, MPPISettings.defaults())
    return Run(folder, info, trials, segments), metrics, record
