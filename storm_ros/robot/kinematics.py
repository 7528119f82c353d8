"""
Batched forward kinematics and geometric Jacobian in torch.

A pose is stored as a 12-vector, ``pose12 = [R00 R01 R02 R10 R11 R12 R20 R21 R22
px py pz]`` (row-major rotation, then position; base frame, m). Composing a pose
with a constant transform on the right is linear in that vector, so every
constant part of the kinematics is one small matrix product of a (B, 12) batch.
A revolute joint is

    child = parent * A * Rz(q) * Q^T,    Rz(q) = cos q * Cz + sin q * Sz + Kz

(A = joint origin * Q, Q turns the joint axis onto z), which makes one joint
one (B, 12) @ (12, 42) product plus two fused multiply-adds: no small batched
matrix multiplications, which are slow on CPUs. Fixed links are constant
offsets of their moving frame (see urdf_tree).

Every function takes joint positions ``q`` (B, n) rad in the tree's joint order.
"""

from dataclasses import dataclass

import numpy as np
from storm_ros.robot.urdf_tree import KinematicTree
from storm_ros.runtime import warm_up_thread_pool
import torch

warm_up_thread_pool()  # before any kinematics runs: see warm_up_thread_pool

POSE12_IDENTITY = np.array([1.0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0])


def compose_map(rotation: np.ndarray, translation: np.ndarray, keep_position: bool = True):
    """
    (12, 12) matrix W with pose12(T * X) = pose12(T) @ W for X = (rotation, translation).

    ``rotation`` may be any 3x3 matrix (the pieces Cz, Sz, Kz of Rz(q) are not
    rotations). With keep_position False the parent position is dropped
    (used for the cos/sin parts, so the position is counted once).
    """
    w = np.zeros((12, 12))
    for i in range(3):
        w[3 * i:3 * i + 3, 3 * i:3 * i + 3] = rotation
        w[3 * i:3 * i + 3, 9 + i] = translation
        w[9 + i, 9 + i] = float(keep_position)
    return w


def points_map(points: np.ndarray) -> np.ndarray:
    """(12, 3P) matrix W with (pose12(T) @ W).view(P, 3) = points (P, 3) mapped by T."""
    w = np.zeros((12, 3 * len(points)))
    for s, point in enumerate(points):
        for i in range(3):
            w[3 * i:3 * i + 3, 3 * s + i] = point
            w[9 + i, 3 * s + i] = 1.0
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


_COS_Z = np.diag([1.0, 1.0, 0.0])
_SIN_Z = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
_ONE_Z = np.diag([0.0, 0.0, 1.0])


def joint_map(origin: np.ndarray, axis: np.ndarray, revolute: bool) -> np.ndarray:
    """
    (12, 42) map of a parent pose to [cos part, sin part, constant part, axis, joint origin].

    child pose12 = const + cos(q) * cos_part + sin(q) * sin_part for a revolute
    joint; const + q * cos_part (a pure translation along the axis) for a
    prismatic one. axis (3) is the world joint axis; joint origin (3) a point on it.
    """
    turn = _frame_turning_z_onto(axis)
    to_joint = compose_map(origin[:3, :3] @ turn, origin[:3, 3])
    if revolute:
        parts = [compose_map(_COS_Z @ turn.T, np.zeros(3), keep_position=False),
                 compose_map(_SIN_Z @ turn.T, np.zeros(3), keep_position=False),
                 compose_map(_ONE_Z @ turn.T, np.zeros(3))]
    else:
        slide = np.zeros((12, 12))
        slide[[2, 5, 8], [9, 10, 11]] = 1.0  # position += R * e_z * q
        parts = [slide, np.zeros((12, 12)), compose_map(turn.T, np.zeros(3))]
    maps = [to_joint @ part for part in parts]
    return np.concatenate(maps + [to_joint[:, [2, 5, 8]], to_joint[:, 9:12]], axis=1)


@dataclass
class FramePoses:
    """
    Moving-frame poses of a batch, stored component-major (batch last, contiguous).

    pose12: list of F tensors (12, B) (frame 0 = root); axis: (3, n, B) world
    joint axes; joint_origin: (3, n, B) points on the joint axes (base frame, m).
    Batch-last storage keeps every elementwise operation on contiguous rows of
    length B, which is what makes CPU evaluation fast.
    """

    pose12: list[torch.Tensor]
    axis: torch.Tensor | None
    joint_origin: torch.Tensor | None

    def columns(self, index: torch.Tensor) -> 'FramePoses':
        """
        Return the poses of the configurations ``index`` (B',) of the batch, in that order.

        Only pose12 is selected (enough for points on links); axis and
        joint_origin, which only Jacobians read, are None.
        """
        return FramePoses([pose.index_select(1, index) for pose in self.pose12], None, None)


class Kinematics:
    """Forward kinematics of a KinematicTree on one torch device (float32 by default)."""

    def __init__(self, tree: KinematicTree, device: str | torch.device = 'cpu',
                 dtype: torch.dtype = torch.float32):
        self.tree = tree
        self.device = torch.device(device)
        self.dtype = dtype
        self._parent = [joint.parent_frame for joint in tree.joints]
        self._revolute = [joint.kind == 'revolute' for joint in tree.joints]
        maps = [joint_map(j.origin, j.axis, rev) for j, rev in zip(tree.joints, self._revolute)]
        self._map_t = [self.tensor(m.T) for m in maps]
        # Joints on the root frame: their parent pose is the identity, so the map is constant.
        self._root_value = [self.tensor(POSE12_IDENTITY @ m)[:, None] for m in maps]
        self._identity = self.tensor(POSE12_IDENTITY)[:, None]

    def tensor(self, array) -> torch.Tensor:
        return torch.as_tensor(np.asarray(array), dtype=self.dtype, device=self.device)

    @property
    def dof(self) -> int:
        return len(self.tree.joints)

    def frames(self, q: torch.Tensor) -> FramePoses:
        """Poses of all moving frames for q (B, n)."""
        batch = q.shape[0]
        q_rows = q.t().contiguous()
        cos, sin = torch.cos(q_rows), torch.sin(q_rows)
        poses = [self._identity.expand(12, batch)]
        axis = torch.empty(3, self.dof, batch, dtype=self.dtype, device=self.device)
        origin = torch.empty_like(axis)
        for i in range(self.dof):
            parent = self._parent[i]
            y = self._root_value[i] if parent == 0 else self._map_t[i] @ poses[parent]
            if self._revolute[i]:
                pose = torch.addcmul(y[24:36], y[0:12], cos[i])
                pose.addcmul_(y[12:24], sin[i])
            else:
                pose = torch.addcmul(y[24:36], y[0:12], q_rows[i])
            poses.append(pose)
            axis[:, i] = y[36:39]
            origin[:, i] = y[39:42]
        return FramePoses(poses, axis, origin)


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
                         joint_map(joint.origin, joint.axis, joint.kind == 'revolute').T)
                        for i, joint in enumerate(tree.joints) if i + 1 in on_path]
        offset = tree.link_offset[link]
        self._offset_t = compose_map(offset[:3, :3], offset[:3, 3]).T

    def __call__(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Return the link's rotation (3, 3) and position (3,) m, base frame, at q (n,) rad."""
        poses = {0: POSE12_IDENTITY}
        for i, parent, revolute, map_t in self._joints:
            y = map_t @ poses[parent]
            poses[i + 1] = (y[24:36] + y[0:12] * np.cos(q[i]) + y[12:24] * np.sin(q[i])
                            if revolute else y[24:36] + y[0:12] * q[i])
        pose = self._offset_t @ poses[self._frame]
        return pose[:9].reshape(3, 3), pose[9:]


class LinkPoses:
    """Poses (pose12) of chosen links, from FramePoses and constant offsets."""

    def __init__(self, kinematics: Kinematics, links: list[str]):
        tree = kinematics.tree
        unknown = [link for link in links if link not in tree.link_frame]
        if unknown:
            raise KeyError(f'links {unknown} are not in URDF {tree.path}')
        self.links = list(links)
        self._frame = [tree.link_frame[link] for link in links]
        self._map_t = []
        for link in links:
            offset = tree.link_offset[link]
            identity = np.allclose(offset, np.eye(4))
            self._map_t.append(None if identity else
                               kinematics.tensor(compose_map(offset[:3, :3], offset[:3, 3]).T))

    def rows(self, frames: FramePoses) -> list[torch.Tensor]:
        """Link poses as a list of L component-major tensors (12, B)."""
        return [frames.pose12[f] if m is None else m @ frames.pose12[f]
                for f, m in zip(self._frame, self._map_t)]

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
        local = np.array([tree.link_offset[link][:3, :3] @ point + tree.link_offset[link][:3, 3]
                          for link, point in zip(links, points)]).reshape(-1, 3)
        self._groups = [(int(f), kinematics.tensor(points_map(local[frame == f]).T))
                        for f in np.unique(frame)]
        self.count = len(points)

    def rows(self, frames: FramePoses) -> torch.Tensor:
        """Base-frame points, component-major (P, 3, B)."""
        parts = [m @ frames.pose12[f] for f, m in self._groups]
        flat = parts[0] if len(parts) == 1 else torch.cat(parts, dim=0)
        return flat.view(self.count, 3, -1)

    def __call__(self, frames: FramePoses) -> torch.Tensor:
        """Base-frame points (B, P, 3), a batch-first view."""
        return self.rows(frames).permute(2, 0, 1)


def cross_rows(a: torch.Tensor, b: torch.Tensor, out: torch.Tensor) -> torch.Tensor:
    """Cross product over the first axis of component-major (3, ...) tensors, into out."""
    torch.sub(a[1] * b[2], a[2] * b[1], out=out[0])
    torch.sub(a[2] * b[0], a[0] * b[2], out=out[1])
    torch.sub(a[0] * b[1], a[1] * b[0], out=out[2])
    return out


def geometric_jacobian(frames: FramePoses, point: torch.Tensor,
                       moves_point: torch.Tensor, revolute: torch.Tensor) -> torch.Tensor:
    """
    Geometric Jacobian (B, 6, n) of a point: rows linear (m/s) then angular (rad/s).

    point: (3, B) base frame, component-major; moves_point: (n,) float, 1 for
    joints on the path from the root to the point; revolute: (n,) float, 1
    revolute, 0 prismatic. Returns a batch-first view of (6, n, B) storage.
    """
    axis = frames.axis
    jac = torch.empty((6,) + axis.shape[1:], dtype=axis.dtype, device=axis.device)
    cross_rows(axis, point[:, None, :] - frames.joint_origin, out=jac[:3])
    rev = (revolute * moves_point)[:, None]
    jac[:3].mul_(rev).addcmul_(axis, ((1.0 - revolute) * moves_point)[:, None])
    torch.mul(axis, rev, out=jac[3:])
    return jac.permute(2, 0, 1)
