"""``scripts/bench <name>``: run one benchmark; ``scripts/bench --help`` lists them."""

import argparse
import importlib

BENCHMARKS = {
    'kinematics': 'FK of every link + EE Jacobian vs pytorch-kinematics',
    'selfcollision': 'self-collision latency, learned vs analytic, vs batch size (Fig. 9a)',
    'mppi': 'one MPPI iteration vs pytorch_mppi',
    'sim': 'real-time factor of MuJoCo + Eq 8 torque law + 1 kHz JointState, camera on/off',
    'perception': 'point-cloud filter per 848x480 frame, by stage; joint-state filter update',
    'scene': 'scene distance grid: build time and sphere queries, nearest vs trilinear',
    'messages': "the nodes' CDR codec for JointState and JointTrajectory vs rclpy",
    'loop': 'the whole cell in realtime: planner rate, command latency, particles at 100 Hz',
    'recorder': 'bag_recorder during the realtime demo: messages received, written, lost',
    'starvation': 'the realtime cell while a busy process takes one core for 10 s mid-motion',
    'restarts': 'restarts after kill -9: a restarted node never heard, shared memory vs UDP',
}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog='scripts/bench', description=__doc__)
    commands = parser.add_subparsers(dest='name', required=True)
    for name, summary in BENCHMARKS.items():
        module = importlib.import_module(f'storm_ros.tooling.bench.{name}')
        module.add_arguments(commands.add_parser(name, help=summary, description=summary))
    args = parser.parse_args(argv)
    raise SystemExit(importlib.import_module(f'storm_ros.tooling.bench.{args.name}').run(args))


if __name__ == '__main__':
    main()
