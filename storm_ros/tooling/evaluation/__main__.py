"""
``scripts/evaluate``: the paper's experiments and the metrics of a recorded bag.

    scripts/evaluate metrics BAG      Table 2 columns per goal of a bag, CSV, plots
    scripts/evaluate reaching         Table 2 analogue and the section 5 ablations
    scripts/evaluate balance          the ball-balancing task (paper section 4.1)
    scripts/evaluate moving           a box crossing the arm's path at several speeds
    scripts/evaluate report RUN...    docs/results.md from finished reaching runs

``scripts/evaluate <command> --help`` lists each one's options.
"""

import importlib
import sys

COMMANDS = {
    'metrics': 'storm_ros.tooling.evaluation.bag_metrics',
    'reaching': 'storm_ros.tooling.evaluation.reaching',
    'balance': 'storm_ros.tooling.evaluation.balance',
    'moving': 'storm_ros.tooling.evaluation.moving',
    'report': 'storm_ros.tooling.evaluation.report',
}


def main(argv=None) -> int:
    """Run one evaluation command; return its exit code."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] not in COMMANDS:
        print(__doc__.strip())
        return 0 if argv[:1] in (['-h'], ['--help']) else 2
    return importlib.import_module(COMMANDS[argv[0]]).main(argv[1:])


if __name__ == '__main__':
    raise SystemExit(main())
