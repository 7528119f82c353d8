"""
The horizon steps the collision terms check, and a swept margin for the others.

The collision terms (Eq 5, Eq 6) cost most of an MPPI iteration, so they run
on a subset of the horizon: each of the first ``first`` steps, then every
``stride``-th step, and the last one. Every step is assigned the nearest
checked step (ties: the later one), whose cost it takes. So that no contact
slips between checked steps, each checked configuration is inflated by how far
any sphere can be from where it is at the steps assigned to it: by the
triangle inequality along the kinematic chain, a sphere s moves at most

    sum_j lever[j, s] * max_h |q_h,j - q_c,j|     (m)

between the checked configuration q_c and any assigned q_h, with lever[j, s]
the largest distance of s from the axis of joint j (the chain's link lengths
from joint j to s; 0 for a joint that does not move s). The self-collision
inflation counts only the joints that move one sphere of a checked pair
relative to the other (joints above both move them together), with the
largest lever over the pairs.
"""

from dataclasses import dataclass

import numpy as np
from storm_ros.robot.model import KinematicsResult, RobotKinematics
import torch


@dataclass
class CheckedRollout:
    """
    The checked steps of K rollouts: what the collision terms see.

    q (K, C, n) rad; kinematics of the K*C configurations (row k*C + c) with
    sphere centres; sphere_inflation (K*C, S) m and self_inflation (K, C) m:
    the swept margins (a zero scalar when every step is checked).
    """

    q: torch.Tensor
    kinematics: KinematicsResult
    sphere_inflation: torch.Tensor
    self_inflation: torch.Tensor

    @property
    def shape(self) -> tuple[int, int]:
        """(K, C)."""
        return self.q.shape[0], self.q.shape[1]


def _sphere_levers(kinematics: RobotKinematics):
    """
    Return the sphere levers (n, S) m per rad and which joints move each sphere (n, S).

    Also the joint origins (n, 3) and sphere centres (S, 3) at the ready pose
    (m, base frame). The distance between consecutive joint origins along the
    chain and from the last joint to a sphere centre does not depend on q for
    revolute joints, so one configuration gives the bound for all.
    """
    model = kinematics.model
    tree = model.tree
    if any(joint.kind != 'revolute' for joint in tree.joints):
        raise ValueError('the swept collision margin assumes revolute joints')
    exact = model.kinematics(dtype=torch.float64)
    result = exact(torch.as_tensor(model.ready[None]), jacobian=False)
    origins = result.frames.joint_origin[:, :, 0].numpy().T  # (n, 3)
    centres = result.sphere_centers[0].numpy()
    n, count = model.dof, len(centres)
    moves = np.zeros((n, count), bool)
    levers = np.zeros((n, count))
    for s, link in enumerate(model.spheres.link):
        frames_above = tree.frame_ancestors(tree.link_frame[link])
        joints = [j for j in range(n) if j + 1 in frames_above]
        reach = np.linalg.norm(centres[s] - origins[joints[-1]]) if joints else 0.0
        for above, below in zip(reversed(joints[:-1]), reversed(joints[1:])):
            levers[below, s] = reach
            reach += np.linalg.norm(origins[below] - origins[above])
        if joints:
            levers[joints[0], s] = reach
        moves[joints, s] = True
    return levers, moves, origins, centres


def lever_arms(kinematics: RobotKinematics) -> tuple[np.ndarray, np.ndarray]:
    """Return the sphere levers (n, S) and the self-collision levers (n,), m per rad."""
    levers, moves, _, _ = _sphere_levers(kinematics)
    first, second, _ = kinematics.model.spheres.self_collision_sphere_pairs()
    relative = moves[:, first] != moves[:, second]
    pair_levers = np.where(relative, np.maximum(levers[:, first], levers[:, second]), 0.0)
    return levers, pair_levers.max(axis=1, initial=0.0)


def sphere_reach(kinematics: RobotKinematics) -> tuple[np.ndarray, np.ndarray]:
    """
    Return a fixed point (S, 3) m per sphere and how far (S,) m its centre can get from it.

    The point (base frame) is the origin of the first joint that moves the
    sphere, which stays put when that joint hangs off the root frame; the
    reach is the sphere's lever about that joint. A sphere that no joint moves is at its
    own centre, reach 0; one whose first joint hangs off a moving frame can
    be anywhere (reach inf).
    """
    levers, moves, origins, centres = _sphere_levers(kinematics)
    joints = kinematics.model.tree.joints
    anchors, reach = centres.copy(), np.zeros(len(centres))
    for s in range(len(centres)):
        if moves[:, s].any():
            first = int(np.argmax(moves[:, s]))
            anchors[s] = origins[first]
            reach[s] = levers[first, s] if joints[first].parent_frame == 0 else np.inf
    return anchors, reach


class CollisionSteps:
    """Choose the checked steps of a horizon and build their CheckedRollout."""

    def __init__(self, kinematics: RobotKinematics):
        self.kinematics = kinematics
        levers, self_levers = lever_arms(kinematics)
        self._levers = kinematics.chain.tensor(levers)
        self._self_levers = kinematics.chain.tensor(self_levers)
        self._layout = None

    @staticmethod
    def checked(horizon: int, first: int, stride: int) -> np.ndarray:
        """Return the checked step indices (C,), ascending."""
        steps = set(range(min(first, horizon))) | set(range(first + stride - 1, horizon, stride))
        return np.array(sorted(steps | {horizon - 1}))

    def layout(self, horizon: int, first: int, stride: int) -> tuple[torch.Tensor, torch.Tensor]:
        """Return the checked steps (C,) and each step's nearest checked step's index (H,)."""
        key = (horizon, first, stride)
        if self._layout is None or self._layout[0] != key:
            checked = self.checked(horizon, first, stride)
            distance = np.abs(np.arange(horizon)[:, None] - checked[None, :])
            # Ties go to the later checked step: argmin picks the first minimum.
            owner = distance.shape[1] - 1 - np.argmin(distance[:, ::-1], axis=1)
            device = self._levers.device
            self._layout = key, (torch.as_tensor(checked, device=device),
                                 torch.as_tensor(owner, device=device))
        return self._layout[1]

    def __call__(self, rollout, first: int, stride: int) -> tuple[CheckedRollout, torch.Tensor]:
        """
        Return the CheckedRollout of a Rollout and the owner map (H,).

        A cost (K, C) of the checked steps becomes the cost (K, H) of every
        step as ``cost[:, owner]``.
        """
        k, h = rollout.shape
        checked, owner = self.layout(h, first, stride)
        whole = rollout.kinematics
        if len(checked) == h:
            if whole.sphere_centers is None:
                whole = self._with_centres(whole.frames)
            zero = torch.zeros((), dtype=rollout.q.dtype, device=rollout.q.device)
            return CheckedRollout(rollout.q, whole, zero, zero), owner
        # On the joints-first storage (n, K, H) under a Rollout's q (see integrate): its
        # (K, C, n) views cannot be flattened to one row per configuration.
        rows = rollout.q.permute(2, 0, 1)
        n = rows.shape[0]
        checked_rows = rows.index_select(2, checked)
        swing = (rows - checked_rows.index_select(2, owner)).abs_()
        largest = torch.zeros_like(checked_rows).scatter_reduce_(
            2, owner.expand(n, k, h), swing, 'amax')
        flat = largest.view(n, -1)
        sphere_inflation = (self._levers.t() @ flat).t()
        self_inflation = (self._self_levers @ flat).view(k, -1)
        kinematics = self._with_centres(whole.frames.steps(k, h, checked))
        q = checked_rows.permute(1, 2, 0)
        return CheckedRollout(q, kinematics, sphere_inflation, self_inflation), owner

    def _with_centres(self, frames) -> KinematicsResult:
        """Return the kinematics of FramePoses holding only them and their sphere centres."""
        return KinematicsResult(None, None, self.kinematics.sphere_centers(frames), frames)
