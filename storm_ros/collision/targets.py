"""
End-effector goals that can only be reached in self-collision (paper Table 3).

``solve_ik`` is a batched damped-least-squares IK on the package kinematics.
``python -m storm_ros.collision.targets`` regenerates
config/self_collision_targets.yaml: it samples configurations whose hand,
fingers or wrist penetrate the base, shoulder or upper arm (links 0-4) by 2-8
cm with the tool above the floor, takes their end-effector poses as candidate
goals (those of configurations nearest the ready pose first, so that a local
controller starting there finds them), solves IK for each from the ready pose
and from random starts, and keeps goals for which every solution found
penetrates; of those it picks goals with different colliding link pairs and
positions at least 15 cm apart.
"""

import argparse
from pathlib import Path

import numpy as np
from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.robot.model import RobotKinematics, RobotModel
from storm_ros.robot.transforms import matrix_to_quat_xyzw, quat_xyzw_to_matrix
import torch
import yaml

POSITION_TOLERANCE = 1e-3  # m: an IK solution reaches the goal within this
ROTATION_TOLERANCE = 1e-2  # rad
TOOL_LINKS = ('panda_link7', 'panda_hand', 'panda_leftfinger', 'panda_rightfinger')
BODY_LINKS = ('panda_link0', 'panda_link1', 'panda_link2', 'panda_link3', 'panda_link4')
DEFAULT_OUTPUT = Path('config/self_collision_targets.yaml')


def solve_ik(kinematics: RobotKinematics, position, rotation, q0: torch.Tensor,
             iterations: int = 400, damping: float = 0.05, max_step: float = 0.2):
    """
    Move q0 (B, n) rad toward the end-effector goal by damped least squares.

    position (3,) m and rotation (3, 3) of the goal in the base frame. Returns q
    (B, n) within the joint limits and its position error (B,) m and rotation
    error (B,) rad (angle of R_goal R^T).
    """
    tensor = kinematics.chain.tensor
    goal_p, goal_r = tensor(position), tensor(rotation)
    lower, upper = tensor(kinematics.model.limits.lower), tensor(kinematics.model.limits.upper)
    eye = damping ** 2 * torch.eye(6, dtype=kinematics.dtype, device=kinematics.device)
    q = q0.clone()
    for _ in range(iterations + 1):
        result = kinematics(q, jacobian=True, spheres=False)
        rot = result.ee_rotation
        error = torch.cat([goal_p - result.ee_position,
                           0.5 * torch.cross(rot, goal_r.expand_as(rot), dim=1).sum(-1)], 1)
        jac = result.jacobian.contiguous()
        step = (jac.transpose(1, 2) @ torch.linalg.solve(jac @ jac.transpose(1, 2) + eye,
                                                         error[..., None]))[..., 0]
        scale = (max_step / step.norm(dim=1, keepdim=True).clamp_min(1e-12)).clamp(max=1.0)
        q = torch.minimum(torch.maximum(q + scale * step, lower), upper)
    cos_angle = ((goal_r @ rot.transpose(1, 2)).diagonal(dim1=1, dim2=2).sum(-1) - 1) / 2
    return q, error[:, :3].norm(dim=1), torch.arccos(cos_angle.clamp(-1.0, 1.0))


def ik_solutions(kinematics: RobotKinematics, position, rotation, starts: torch.Tensor):
    """Return the IK solutions (M, n) rad from starts (B, n) that reach the goal."""
    q, position_error, rotation_error = solve_ik(kinematics, position, rotation, starts)
    reached = (position_error < POSITION_TOLERANCE) & (rotation_error < ROTATION_TOLERANCE)
    return q[reached]


def _link_pair_penetration(robot: RobotModel, centers: np.ndarray) -> dict:
    first, second, pair = robot.spheres.self_collision_sphere_pairs()
    radius = robot.spheres.radius
    value = radius[first] + radius[second] - np.linalg.norm(
        centers[:, first] - centers[:, second], axis=-1)
    return {link_pair: value[:, pair == k].max(1)
            for k, link_pair in enumerate(robot.spheres.self_collision_link_pairs())}


def find_targets(robot: RobotModel, count: int = 5, seed: int = 0, candidates: int = 100_000,
                 starts: int = 32) -> list[dict]:
    """Return ``count`` goals (see the module docstring) as dicts for the YAML file."""
    rng = np.random.default_rng(seed)
    analytic = AnalyticSelfCollision(robot, dtype=torch.float64)
    kinematics = analytic.kinematics
    q = torch.tensor(rng.uniform(robot.limits.lower, robot.limits.upper,
                                 (candidates, robot.dof)))
    result = kinematics(q, jacobian=False)
    by_pair = _link_pair_penetration(robot, result.sphere_centers.numpy())
    tool_body = [p for p in by_pair if p[0] in BODY_LINKS and p[1] in TOOL_LINKS]
    worst = np.stack([by_pair[p] for p in tool_body], 1)
    overall = analytic.penetration(q).numpy()
    height = result.ee_position[:, 2].numpy()
    keep = np.flatnonzero((worst.max(1) > 0.02) & (worst.max(1) < 0.08)
                          & (overall == worst.max(1)) & (height > 0.15))
    keep = keep[np.argsort(np.linalg.norm(q[keep].numpy() - robot.ready, axis=1))]
    lower, upper = robot.limits.lower, robot.limits.upper
    ready = torch.tensor(robot.ready)[None]
    chosen, pairs_used = [], set()
    for index in keep:
        pair = tool_body[int(worst[index].argmax())]
        position = result.ee_position[index].numpy().round(3)
        if pair in pairs_used and len(pairs_used) < count:
            continue
        if any(np.linalg.norm(position - np.array(c['position'])) < 0.15 for c in chosen):
            continue
        quat = matrix_to_quat_xyzw(result.ee_rotation[index].numpy()).round(4)
        rotation = quat_xyzw_to_matrix(quat)
        from_ready = ik_solutions(kinematics, position, rotation, ready)
        if not len(from_ready):
            continue
        random_starts = torch.tensor(rng.uniform(lower, upper, (starts, robot.dof)))
        solutions = torch.cat([from_ready, ik_solutions(kinematics, position, rotation,
                                                        random_starts)])
        depth = analytic.penetration(solutions)
        if depth.min() <= 0.005:
            continue
        pairs_used.add(pair)
        chosen.append({
            'position': [float(x) for x in position],
            'quaternion_xyzw': [float(x) for x in quat / np.linalg.norm(quat)],
            'ik_from_ready': [round(float(x), 4) for x in from_ready[0]],
            'penetration_from_ready_m': round(float(depth[0]), 4),
            'colliding_link_pair': list(pair),
            'ik_solutions_found': len(solutions),
            'min_penetration_of_solutions_m': round(float(depth.min()), 4),
        })
        if len(chosen) == count:
            return chosen
    raise RuntimeError(f'found only {len(chosen)} of {count} targets; sample more candidates')


def main(argv=None) -> None:
    """Write the target file (see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--output', type=Path, default=DEFAULT_OUTPUT)
    args = parser.parse_args(argv)
    robot = RobotModel.load()
    targets = find_targets(robot, seed=args.seed)
    header = (f'# Generated by python -m storm_ros.collision.targets --seed {args.seed}\n'
              '# End-effector goals (pose of link in frame), m and (x, y, z, w),\n'
              '# whose IK solutions all penetrate (analytic sphere model): see that module.\n')
    content = {'frame': robot.base_link, 'link': robot.ee_link, 'targets': targets}
    text = yaml.safe_dump(content, sort_keys=False, default_flow_style=None)
    args.output.write_text(header + text)
    print(args.output.read_text())


if __name__ == '__main__':
    main()
