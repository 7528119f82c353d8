"""Show the robot model: FK of the ready pose and a picture of the collision spheres."""

import argparse
from pathlib import Path

import matplotlib
import numpy as np
from storm_ros.robot.model import RobotModel
from storm_ros.robot.transforms import matrix_to_quat_xyzw
import torch


def render_spheres(robot: RobotModel, q: np.ndarray, path: Path) -> None:
    """Save a PNG of the sphere model at q (three orthographic views)."""
    matplotlib.use('Agg')
    from matplotlib import pyplot

    kinematics = robot.kinematics(dtype=torch.float64)
    centres = kinematics(torch.tensor(q[None]), jacobian=False).sphere_centers[0].numpy()
    radii = robot.spheres.radius
    links = robot.spheres.links
    colours = pyplot.get_cmap('tab20')(np.linspace(0, 1, len(links)))
    figure, axes = pyplot.subplots(1, 3, figsize=(15, 5))
    views = [(0, 2, 'side (x-z)'), (1, 2, 'front (y-z)'), (0, 1, 'top (x-y)')]
    for ax, (i, j, title) in zip(axes, views):
        for centre, radius, link in zip(centres, radii, robot.spheres.link):
            ax.add_patch(pyplot.Circle((centre[i], centre[j]), radius, alpha=0.35,
                                       color=colours[links.index(link)]))
        ax.set_aspect('equal')
        ax.set_xlim(-0.4, 0.8)
        ax.set_ylim(-0.4, 1.1) if j == 2 else ax.set_ylim(-0.6, 0.6)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
    figure.suptitle(f'{len(radii)} collision spheres at the ready pose')
    figure.savefig(path, dpi=80)
    pyplot.close(figure)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--output', type=Path, default=Path('runs/model'),
                        help='folder for the picture')
    args = parser.parse_args(argv)
    robot = RobotModel.load()
    q = robot.ready
    rotation, position = robot.kinematics(dtype=torch.float64).link_poses(
        torch.tensor(q[None]))
    print(f'URDF: {robot.tree.path}')
    print(f'joints: {", ".join(robot.joint_names)}')
    print(f'ready pose q = {np.array2string(q, precision=4)}')
    for link, r, p in zip(robot.tree.link_names, rotation[0].numpy(), position[0].numpy()):
        quat = matrix_to_quat_xyzw(r)
        print(f'  {link:18s} p = {np.array2string(p, precision=4, suppress_small=True):28s}'
              f' q_xyzw = {np.array2string(quat, precision=4, suppress_small=True)}')
    args.output.mkdir(parents=True, exist_ok=True)
    picture = args.output / 'ready_pose_spheres.png'
    render_spheres(robot, q, picture)
    print(f'picture: {picture}')


if __name__ == '__main__':
    main()
