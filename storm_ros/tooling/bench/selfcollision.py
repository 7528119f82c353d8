"""
Self-collision latency vs batch size: learned jointNERF vs analytic spheres (paper Fig. 9a).

Besides the paper's two, the pruned analytic model (the sphere pairs that
decide, storm_ros.collision.pruned), which the planner feeds with the sphere
centres its scene term computes anyway.
"""

from pathlib import Path

import numpy as np
from storm_ros.collision.factory import make_self_collision
from storm_ros.robot.model import RobotModel
from storm_ros.runtime import configure_torch
from storm_ros.tooling.bench.timing import header, machine, measure, ratio
import torch

METHODS = {
    'learned': 'jointNERF(q)',
    'analytic': 'FK of the spheres + sphere-pair distances',
    'analytic_centres': 'sphere-pair distances from precomputed sphere centres',
    'pruned_centres': 'the pruned sphere pairs from precomputed sphere centres',
}


def add_arguments(parser) -> None:
    parser.add_argument('--batch', type=int, nargs='+',
                        default=[1000, 2400, 5000, 10000, 15000, 50000, 100000],
                        help='configurations per call (15000 = 500 particles x 30 steps, '
                             '2400 = 200 particles x the 12 checked steps)')
    parser.add_argument('--repeats', type=int, default=20)
    parser.add_argument('--threads', type=int, default=None,
                        help='torch intra-op threads (default: torch chooses); 1 gives steadier '
                             'numbers while other processes load the cores')
    parser.add_argument('--plot', type=Path, default=Path('runs/bench/selfcollision.png'),
                        help='PNG of latency vs batch size')


def plot(path: Path, batches: list[int], timings: dict) -> None:
    """Save median latency (with p95 as error bar) against batch size, log-log."""
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot

    figure, axes = pyplot.subplots(figsize=(6.4, 4.2))
    for name, series in timings.items():
        median = np.array([t.median_ms for t in series])
        p95 = np.array([t.p95_ms for t in series])
        axes.errorbar(batches, median, yerr=[np.zeros_like(median), p95 - median],
                      marker='o', capsize=3, label=f'{name}: {METHODS[name]}')
    axes.set(xscale='log', yscale='log', xlabel='configurations per call',
             ylabel='latency (ms): median, bar to p95',
             title='Self-collision on CPU, float32')
    axes.grid(True, which='both', alpha=0.3)
    axes.legend(fontsize=7)
    figure.text(0.01, 0.01, machine(), fontsize=6)
    figure.tight_layout(rect=(0, 0.03, 1, 1))
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=120)


def run(args) -> None:
    configure_torch(args.threads)
    robot = RobotModel.load()
    learned = make_self_collision('learned', robot, fallback_to_analytic=False)
    analytic = make_self_collision('analytic', robot)
    pruned = make_self_collision('pruned', robot, fallback_to_analytic=False)
    print(header())
    print('task: self-collision penetration of a batch, float32, CPU; '
          'ratio = analytic / learned (by median; > 1: learned faster)')
    rng = np.random.default_rng(0)
    timings = {name: [] for name in METHODS}
    for batch in args.batch:
        q = torch.tensor(rng.uniform(robot.limits.lower, robot.limits.upper,
                                     (batch, robot.dof)), dtype=torch.float32)
        centres = analytic.sphere_centers(q)
        calls = {'learned': lambda: learned.penetration(q),
                 'analytic': lambda: analytic.penetration(q),
                 'analytic_centres': lambda: analytic.penetration(q, centres),
                 'pruned_centres': lambda: pruned.penetration(q, centres)}
        for name, call in calls.items():
            timings[name].append(measure(call, args.repeats))
        fast = timings['learned'][-1]
        print(f'batch {batch:6d}  learned           {fast}')
        for name in ('analytic', 'analytic_centres', 'pruned_centres'):
            print(f'batch {batch:6d}  {name:17s} {timings[name][-1]}   '
                  f'ratio {ratio(timings[name][-1], fast):5.2f}')
    plot(args.plot, args.batch, timings)
    print(f'plot: {args.plot}')
