"""
Batched forward kinematics and geometric Jacobian in torch.

A frame pose is stored by its columns, batch last: ``pose`` (4, 3, B) holds
the x, y and z axes and the origin of the frame, each a (3, B) vector in the
base frame (m), so ``pose[c, i, b]`` is element (i, c) of the top 3x4 of the
homogeneous transform T. Composing with a constant transform X on the right,
T' = T X, mixes columns only:

    pose(T X).view(4, 3B) = X^T @ pose(T).view(4, 3B),

one (4, 4) @ (4, 3B) product for the whole batch. A revolute joint is

    child = parent * A * Rz(q) * Q^T

(A = joint origin * Q, Q turns the joint axis onto z). J = parent * A is one
such product; Rz(q) then turns J's x and y columns in place,

    x' = cos q * x + sin q * y,    y' = cos q * y - sin q * x,

with z' = z the world joint axis and the origin a point on it; Q^T is one
more product where the axis is not z (a prismatic joint adds q * z to the
origin instead). So a joint costs one small product and four fused
multiply-adds over the batch rows: no small batched matrix multiplications,
which are slow on CPUs. Fixed links are constant offsets of their moving
frame (see urdf_tree).

``pose12 = [R00 R01 R02 R10 R11 R12 R20 R21 R22 px py pz]`` (row-major
rotation, then position) is the format of the link poses handed to the costs
(LinkPoses: the moving frame's pose reordered, or one (12, 12) product for a
link offset from it).

Every function takes joint positions ``q`` (B, n) rad in the tree's joint order.
"""

from dataclasses import dataclass

import numpy as np
from storm_ros.robot.urdf_tree import KinematicTree
from storm_ros.runtime import warm_up_thread_pool
import torch

warm_up_thread_pool()  # before any kinematics runs: see warm_up_thread_pool

IDENTITY_POSE = np.eye(4)[:, :3]
"""The pose (4, 3) of the base frame itself: axes e_x, e_y, e_z, origin 0."""


def homogeneous(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    """Return the 4x4 transform [[rotation (3, 3), translation (3,)], [0, 1]]."""
    x = np.zeros((4, 4))
    x[:3, :3] = rotation
    x[:3, 3] = translation
    x[3, 3] = 1.0
    return x


POSE12_FROM_COLUMNS = [0, 3, 6, 1, 4, 7, 2, 5, 8, 9, 10, 11]
"""Element k of pose12 is element POSE12_FROM_COLUMNS[k] of a pose (4, 3) flattened."""


def pose12_map(offset: np.ndarray) -> np.ndarray:
    """(12, 12) matrix W with pose12(T * offset) = W @ pose(T).view(12), offset 4x4."""
    w = np.zeros((12, 12))
    for k in range(12):
        column = np.zeros(12)
        column[k] = 1.0
        w[:, k] = (offset.T @ column.reshape(4, 3)).reshape(12)[POSE12_FROM_COLUMNS]
    return w


def pose12_to_matrix(pose12: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Rotation (..., 3, 3) and position (..., 3) of poses (..., 12)."""
    return pose12[..., :9].unflatten(-1, (3, 3)), pose12[..., 9:]


def _frame_turning_z_onto(axis: np.ndarray) -> np.ndarray:
    """Rotation Q (3, 3) with Q @ e_z = axis."""
    z = axis / np.linalg.norm(axis)
    if np.allclose(z, (0, 0, 1)):
        return np.eye(3)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z], axis=1)


JOINT_ROWS = 5
"""Rows of a joint's frame J in ``joint_rows``: its x, y, z axes, origin, and x once more."""


def joint_rows(origin: np.ndarray, axis: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """
    Return the map (5, 4) of a parent pose onto joint frame J = parent * origin * Q, and Q's undo.

    With y = rows @ parent, both as (., 3B) views: y[0:4] is pose(J), y[4]
    a copy of its x axis (the rotation by q needs the old x once x is
    overwritten). The undo (4, 4) maps pose(J Rz(q)) onto the child frame's
    pose, pose(J Rz(q) Q^T); None where the axis is z (Q = I).
    """
    turn = _frame_turning_z_onto(axis)
    to_joint = homogeneous(origin[:3, :3] @ turn, origin[:3, 3])
    undo = None if np.allclose(turn, np.eye(3)) else homogeneous(turn.T, np.zeros(3)).T
    return np.concatenate([to_joint.T, to_joint.T[:1]]), undo


def cos_sin(angles: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """
    Return cos and sin of angles (any shape), on the angles' device.

    On the CPU numpy's float32 sine and cosine are 2.5-3x faster than torch's
    (42,000 angles: 30 against 80-90 us each, measured on the 2-core AMD EPYC
    of docs/compute.md), so CPU tensors outside autograd go through numpy.
    """
    if angles.device.type != 'cpu' or angles.requires_grad:
        return torch.cos(angles), torch.sin(angles)
    values = angles.numpy()
    return torch.from_numpy(np.cos(values)), torch.from_numpy(np.sin(values))


@dataclass
class FramePoses:
    """
    Moving-frame poses of a batch, stored by columns, batch last.

    pose: list of F contiguous tensors (4, 3, B) (frame 0 = root; see the
    module docstring); axis: (3, n, B) world joint axes; joint_origin: (3, n,
    B) points on the joint axes (base frame, m); both are views of the joint
    frames Kinematics.frames computes. Batch-last storage keeps every
    elementwise operation on contiguous rows of length B, which is what makes
    CPU evaluation fast.
    """

    pose: list[torch.Tensor]
    axis: torch.Tensor | None
    joint_origin: torch.Tensor | None

    def steps(self, particles: int, horizon: int, checked: torch.Tensor) -> 'FramePoses':
        """
        Return the poses of the steps ``checked`` (C,) of a batch of rollouts.

        The batch holds particles x horizon configurations, row k * horizon + h
        (a Rollout's order); the result holds particles x C, row k * C + c. Only
        the poses are selected (enough for points on links); axis and
        joint_origin, which only Jacobians read, are None. Selecting along the
        horizon axis of a (4, 3, K, H) view is what keeps it cheap (measured,
        200 x 30, 16 of 30 steps, 8 frames: 0.96 ms against 3.61 ms for the
        same columns picked from the flat batch), and ``gather`` does it 3x
        faster than ``index_select`` (one frame, 500 x 30, 17 steps, one
        thread: 80 against 235 us, family 25 model 1 EPYC).
        """
        index = checked.expand(4, 3, particles, len(checked))
        return FramePoses([torch.gather(pose.view(4, 3, particles, horizon), 3, index)
                           .view(4, 3, -1) for pose in self.pose], None, None)

    def matrices(self) -> tuple[torch.Tensor, torch.Tensor]:
        """Return every frame's rotation (F, B, 3, 3) and position (F, B, 3), as views."""
        stacked = torch.stack(self.pose)
        return stacked[:, :3].permute(0, 3, 2, 1), stacked[:, 3].permute(0, 2, 1)


class Kinematics:
    """Forward kinematics of a KinematicTree on one torch device (float32 by default)."""

    def __init__(self, tree: KinematicTree, device: str | torch.device = 'cpu',
                 dtype: torch.dtype = torch.float32):
        self.tree = tree
        self.device = torch.device(device)
        self.dtype = dtype
        self._parent = [joint.parent_frame for joint in tree.joints]
        self._revolute = [joint.kind == 'revolute' for joint in tree.joints]
        rows, undo = zip(*(joint_rows(joint.origin, joint.axis) for joint in tree.joints))
        self._rows = [self.tensor(r) for r in rows]
        self._undo = [None if u is None else self.tensor(u) for u in undo]
        # Joints on the root frame: their parent pose is the identity, so the map is constant.
        self._root_value = [self.tensor(r @ IDENTITY_POSE)[..., None] for r in rows]
        self._identity = self.tensor(IDENTITY_POSE)[..., None]

    def tensor(self, array) -> torch.Tensor:
        return torch.as_tensor(np.asarray(array), dtype=self.dtype, device=self.device)

    @property
    def dof(self) -> int:
        return len(self.tree.joints)

    def frames(self, q: torch.Tensor) -> FramePoses:
        """Poses of all moving frames for q (B, n)."""
        batch = q.shape[0]
        q_rows = q.t().contiguous()
        cos, sin = cos_sin(q_rows)
        minus_sin = sin.neg()
        poses = [self._identity.expand(4, 3, batch)]
        # Every joint frame J (joint_rows), turned by q in place: axis and origin stay views.
        joints = torch.empty(self.dof, JOINT_ROWS, 3, batch, dtype=self.dtype, device=self.device)
        angles = zip(q_rows.unbind(), cos.unbind(), sin.unbind(), minus_sin.unbind())
        for i, (joint, angle) in enumerate(zip(joints.unbind(), angles)):
            q_i, cos_i, sin_i, minus_sin_i = angle
            parent = self._parent[i]
            if parent == 0:
                joint.copy_(self._root_value[i].expand(JOINT_ROWS, 3, batch))
            else:
                torch.mm(self._rows[i], poses[parent].view(4, -1), out=joint.view(JOINT_ROWS, -1))
            x, y, z, origin, old_x = joint.unbind()
            if self._revolute[i]:
                x.mul_(cos_i).addcmul_(y, sin_i)
                y.mul_(cos_i).addcmul_(old_x, minus_sin_i)
            else:
                origin.addcmul_(z, q_i)
            pose = joint[:4]
            if self._undo[i] is not None:
                pose = (self._undo[i] @ pose.reshape(4, -1)).view(4, 3, batch)
            poses.append(pose)
        return FramePoses(poses, joints[:, 2].transpose(0, 1), joints[:, 3].transpose(0, 1))


class LinkPose:
    """
    The pose of one link for one configuration, in numpy.

    The same maps as Kinematics and LinkPoses, for a node that needs one pose
    per message: torch spends about 0.4 ms on the end effector of one
    configuration in per-operation overhead, this 0.045 ms (measured quiet).
    """

    def __init__(self, tree: KinematicTree, link: str):
        if link not in tree.link_frame:
            raise KeyError(f'link {link!r} is not in URDF {tree.path}')
        self._frame = tree.link_frame[link]
        on_path = tree.frame_ancestors(self._frame)
        self._joints = [(i, joint.parent_frame, joint.kind == 'revolute',
                         *joint_rows(joint.origin, joint.axis))
                        for i, joint in enumerate(tree.joints) if i + 1 in on_path]
        self._offset_t = tree.link_offset[link].T

    def __call__(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Return the link's rotation (3, 3) and position (3,) m, base frame, at q (n,) rad."""
        poses = {0: IDENTITY_POSE}
        for i, parent, revolute, rows, undo in self._joints:
            x, y, z, origin, _ = rows @ poses[parent]
            if revolute:
                cos, sin = np.cos(q[i]), np.sin(q[i])
                x, y = cos * x + sin * y, cos * y - sin * x
            else:
                origin = origin + q[i] * z
            pose = np.stack([x, y, z, origin])
            poses[i + 1] = pose if undo is None else undo @ pose
        pose = self._offset_t @ poses[self._frame]
        return pose[:3].T, pose[3]


class LinkPoses:
    """Poses of chosen links, from FramePoses and constant offsets."""

    def __init__(self, kinematics: Kinematics, links: list[str]):
        tree = kinematics.tree
        unknown = [link for link in links if link not in tree.link_frame]
        if unknown:
            raise KeyError(f'links {unknown} are not in URDF {tree.path}')
        self.links = list(links)
        self._frame = [tree.link_frame[link] for link in links]
        self._maps = [None if np.allclose(tree.link_offset[link], np.eye(4)) else
                      kinematics.tensor(pose12_map(tree.link_offset[link])) for link in links]
        self._order = torch.as_tensor(POSE12_FROM_COLUMNS, device=kinematics.device)

    def rows(self, frames: FramePoses) -> list[torch.Tensor]:
        """Link poses as a list of L pose12 tensors (12, B), one column per configuration."""
        return [frames.pose[f].reshape(12, -1).index_select(0, self._order) if m is None
                else m @ frames.pose[f].reshape(12, -1) for f, m in zip(self._frame, self._maps)]

    def __call__(self, frames: FramePoses) -> torch.Tensor:
        """Link poses (B, L, 12), a batch-first view."""
        return torch.stack(self.rows(frames), 0).permute(2, 0, 1)


class PointsOnLinks:
    """Points fixed in link frames (e.g. sphere centres), expressed in the base frame."""

    def __init__(self, kinematics: Kinematics, links: list[str], points: np.ndarray):
        """
        Take links (P,) naming each point's link and points (P, 3) in those link frames.

        Points must be ordered by moving frame (links listed root to tip) so the
        output needs no reordering.
        """
        tree = kinematics.tree
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        frame = np.array([tree.link_frame[link] for link in links], dtype=int)
        if np.any(np.diff(frame) < 0):
            raise ValueError('points must be grouped by moving frame, root to tip')
        local = np.array([tree.link_offset[link] @ np.append(point, 1.0)
                          for link, point in zip(links, points)]).reshape(-1, 4)
        self._groups = []
        for f in np.unique(frame):
            rows = np.flatnonzero(frame == f)
            self._groups.append((int(f), slice(rows[0], rows[-1] + 1),
                                 kinematics.tensor(local[rows])))
        self.count = len(points)
        self._dtype, self._device = kinematics.dtype, kinematics.device

    def rows(self, frames: FramePoses) -> torch.Tensor:
        """Base-frame points, component-major (P, 3, B): pose columns times (point, 1)."""
        batch = frames.pose[0].shape[-1]
        out = torch.empty(self.count, 3 * batch, dtype=self._dtype, device=self._device)
        points = out.view(self.count, 3, batch)
        for f, rows, local in self._groups:
            if f == 0:  # the root frame is the base frame: constant points
                points[rows] = local[:, :3, None]
            else:
                torch.mm(local, frames.pose[f].view(4, -1), out=out[rows])
        return points

    def __call__(self, frames: FramePoses) -> torch.Tensor:
        """Base-frame points (B, P, 3), a batch-first view."""
        return self.rows(frames).permute(2, 0, 1)


def jacobian_rows(axis: torch.Tensor, joint_origin: torch.Tensor, point: torch.Tensor,
                  turning: torch.Tensor, sliding: torch.Tensor) -> torch.Tensor:
    """
    Geometric Jacobian (6, n, B) of a point, rows linear (m/s) then angular (rad/s).

    axis, joint_origin (3, n, B): FramePoses' world joint axes and points on
    them; point (3, B) m, base frame, component-major; turning, sliding (n, 1):
    1 for a revolute (prismatic) joint on the path from the root to the point,
    else 0. Without in-place operations, so that torch.compile fuses it into
    the kernel that reads it (storm_ros.mpc.costs.manipulability).
    """
    lever = point[:, None] - joint_origin
    cross = torch.stack([axis[1] * lever[2] - axis[2] * lever[1],
                         axis[2] * lever[0] - axis[0] * lever[2],
                         axis[0] * lever[1] - axis[1] * lever[0]])
    return torch.cat([cross * turning + axis * sliding, axis * turning])
