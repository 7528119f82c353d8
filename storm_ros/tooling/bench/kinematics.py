"""FK of every link + EE Jacobian: storm_ros vs pytorch-kinematics on the same batch."""

import contextlib
import io

import numpy as np
from storm_ros.robot.kinematics import LinkPoses
from storm_ros.robot.model import RobotModel
from storm_ros.runtime import configure_torch
from storm_ros.tooling.bench.timing import header, measure, ratio
import torch


def add_arguments(parser) -> None:
    parser.add_argument('--batch', type=int, nargs='+', default=[1000, 15000],
                        help='configurations per call (15000 = 500 particles x 30 steps)')
    parser.add_argument('--repeats', type=int, default=50)


def run(args) -> None:
    import pytorch_kinematics as pk

    configure_torch()
    robot = RobotModel.load()
    ours = robot.kinematics()
    all_links = LinkPoses(ours.chain, robot.tree.link_names)
    with contextlib.redirect_stderr(io.StringIO()):  # pk warns about the <mujoco> tag
        chain = pk.build_chain_from_urdf(robot.tree.path.read_bytes()).to(dtype=torch.float32)
        serial = pk.SerialChain(chain, robot.ee_link).to(dtype=torch.float32)
    print(header())
    print(f'task: FK of all {len(robot.tree.link_names)} links + {robot.ee_link} Jacobian, '
          'float32, CPU')
    rng = np.random.default_rng(0)
    for batch in args.batch:
        q = torch.tensor(rng.uniform(robot.limits.lower, robot.limits.upper,
                                     (batch, robot.dof)), dtype=torch.float32)

        def storm_ros_call():
            result = ours(q, spheres=False)
            all_links.rows(result.frames)

        def pytorch_kinematics_call():
            chain.forward_kinematics(q)
            serial.jacobian(q)

        theirs = measure(pytorch_kinematics_call, args.repeats)
        mine = measure(storm_ros_call, args.repeats)
        print(f'batch {batch:6d}  pytorch-kinematics {theirs}')
        print(f'batch {batch:6d}  storm_ros          {mine}   '
              f'speed-up {ratio(theirs, mine):5.1f}x')
