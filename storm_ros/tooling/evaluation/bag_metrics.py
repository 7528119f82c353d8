"""``scripts/evaluate metrics BAG``: the paper's reaching metrics and plots of one bag."""

import argparse
from pathlib import Path

from storm_ros.bag.plots import plot_record
from storm_ros.bag.reaching_metrics import (
    COLUMNS, format_table, MetricSettings, ReachingMetrics, write_csv)
from storm_ros.bag.reader import CellRecord, read_cell_bag
from storm_ros.collision.clearance import Clearance
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.robot.model import RobotModel
from storm_ros.world.scene import Scene


def read_for_metrics(bag: Path, planner: MPPISettings) -> tuple[ReachingMetrics, CellRecord]:
    """Return the metrics of the default cell (robot, scene, planner) and the bag's record."""
    robot = RobotModel.load()
    metrics = ReachingMetrics(Clearance(robot, Scene.load()), MetricSettings.for_planner(planner))
    return metrics, read_cell_bag(bag, robot.joint_names)


def bag_metrics(bag: Path, out: Path, planner: MPPISettings | None = None) -> list[dict]:
    """Write metrics.csv and the plots of ``bag`` into ``out``; return the metric rows."""
    planner = planner or MPPISettings.defaults()
    metrics, record = read_for_metrics(bag, planner)
    if not record.goals:
        raise ValueError(f'{bag}: no goals on /goal_pose, so no segments to measure')
    rows = [segment.row() for segment in metrics.segments(record)]
    out.mkdir(parents=True, exist_ok=True)
    write_csv(rows, out / 'metrics.csv')
    plot_record(record, metrics, planner, out)
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog='scripts/evaluate metrics', description=__doc__)
    parser.add_argument('bag', type=Path, help='bag folder (bag_recorder or ros2 bag record)')
    parser.add_argument('--out', type=Path, default=None,
                        help='folder for metrics.csv and the plots (default: <bag>_metrics)')
    args = parser.parse_args(argv)
    out = args.out or args.bag.with_name(args.bag.name + '_metrics')
    rows = bag_metrics(args.bag, out)
    print(format_table(rows, COLUMNS))
    print(f'wrote {out}/metrics.csv and the plots ee_error, joint_positions, joint_velocities, '
          'planner_latency (.png)')
    return 0
