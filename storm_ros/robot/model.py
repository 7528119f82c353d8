"""
The robot model: URDF kinematic tree, joint limits, collision spheres, named poses.

Everything is read from the package data files (urdf/panda.urdf,
config/robot.yaml, config/spheres.yaml); nothing about the Panda is written
here. ``RobotModel.load()`` is the one way the rest of the package gets it.
"""

from dataclasses import dataclass, field
from itertools import combinations
from pathlib import Path

import numpy as np
from storm_ros.data import data_path
from storm_ros.robot.kinematics import (
    FramePoses, jacobian_rows, Kinematics, LinkPose, LinkPoses, PointsOnLinks,
    pose12_to_matrix)
from storm_ros.robot.transforms import matrix_to_quat_xyzw
from storm_ros.robot.urdf_tree import KinematicTree, read_kinematic_tree
import torch
import yaml

DEFAULT_URDF = 'urdf/panda.urdf'
DEFAULT_ROBOT_CONFIG = 'config/robot.yaml'
DEFAULT_SPHERES = 'config/spheres.yaml'


@dataclass(frozen=True)
class JointLimits:
    """Per-joint limits (n,), in joint order: rad, rad/s, rad/s^2, rad/s^3, Nm, Nm/s."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    effort: np.ndarray
    effort_rate: np.ndarray

    def within_position(self, q, tolerance: float = 0.0) -> np.ndarray:
        """Whether each configuration in q (..., n) is inside the position limits."""
        q = np.asarray(q)
        return ((q >= self.lower - tolerance) & (q <= self.upper + tolerance)).all(axis=-1)

    def within(self, q, qd) -> bool:
        """Whether q (n,) rad and qd (n,) rad/s are inside the position and velocity limits."""
        return bool((q >= self.lower).all() and (q <= self.upper).all()
                    and (abs(qd) <= self.velocity).all())


@dataclass(frozen=True)
class SphereModel:
    """
    Collision spheres: link (S,), centre (S, 3) in the link frame (m), radius (S,) (m).

    ignored_link_pairs: unordered link pairs left out of self-collision.
    mask_extra_margin: per link, how much more than the point-cloud filter's
    margin its spheres grow for body masking (m), where the link's body reaches
    further out of its spheres than that margin covers.
    """

    link: tuple[str, ...]
    center: np.ndarray
    radius: np.ndarray
    ignored_link_pairs: frozenset[frozenset[str]]
    mask_extra_margin: dict[str, float] = field(default_factory=dict)

    @property
    def links(self) -> list[str]:
        """Links that carry spheres, in file order."""
        return list(dict.fromkeys(self.link))

    def self_collision_link_pairs(self) -> list[tuple[str, str]]:
        """Link pairs (with spheres) checked for self-collision."""
        return [(a, b) for a, b in combinations(self.links, 2)
                if frozenset((a, b)) not in self.ignored_link_pairs]

    def self_collision_sphere_pairs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Sphere index pairs (i, j) and their link-pair index for every checked link pair."""
        link = np.array(self.link)
        first, second, pair_id = [], [], []
        for k, (a, b) in enumerate(self.self_collision_link_pairs()):
            ia, ib = np.flatnonzero(link == a), np.flatnonzero(link == b)
            grid_a, grid_b = np.meshgrid(ia, ib, indexing='ij')
            first.append(grid_a.ravel())
            second.append(grid_b.ravel())
            pair_id.append(np.full(grid_a.size, k))
        return np.concatenate(first), np.concatenate(second), np.concatenate(pair_id)


def _read_yaml(path: Path) -> dict:
    try:
        with open(path) as stream:
            content = yaml.safe_load(stream)
    except (OSError, yaml.YAMLError) as exc:
        raise ValueError(f'cannot read {path}: {exc}') from exc
    if not isinstance(content, dict):
        raise ValueError(f'{path} must hold a mapping')
    return content


def load_spheres(path: Path, links: list[str]) -> SphereModel:
    """Read a sphere file; every link it names must be in ``links``."""
    content = _read_yaml(path)
    names, centres, radii = [], [], []
    for link, spheres in content.get('spheres', {}).items():
        for sphere in spheres:
            if len(sphere) != 4 or sphere[3] <= 0:
                raise ValueError(f'{path}: sphere {sphere} of {link} is not [x, y, z, r>0]')
            names.append(link)
            centres.append(sphere[:3])
            radii.append(sphere[3])
    ignored = set()
    for link, partners in content.get('self_collision_ignore', {}).items():
        for partner in partners:
            ignored.add(frozenset((link, partner)))
    extra = {link: float(value) for link, value in
             (content.get('mask_extra_margin') or {}).items()}
    if any(not value >= 0 for value in extra.values()):
        raise ValueError(f'{path}: mask_extra_margin values must be >= 0')
    unknown = sorted(set(names + [n for p in ignored for n in p] + list(extra)) - set(links))
    if unknown:
        raise ValueError(f'{path} names links that are not in the URDF: {unknown}')
    return SphereModel(tuple(names), np.array(centres, float), np.array(radii, float),
                       frozenset(ignored), extra)


class RobotModel:
    """URDF tree + limits + spheres + named configurations of one robot (numpy)."""

    def __init__(self, tree: KinematicTree, limits: JointLimits, spheres: SphereModel,
                 base_link: str, ee_link: str, named_configurations: dict[str, np.ndarray]):
        self.tree = tree
        self.limits = limits
        self.spheres = spheres
        self.base_link = base_link
        self.ee_link = ee_link
        self.named_configurations = named_configurations
        self._ee_pose = None  # LinkPose of the end effector, built on first use

    @classmethod
    def load(cls, urdf: str | Path | None = None, robot_config: str | Path | None = None,
             spheres: str | Path | None = None) -> 'RobotModel':
        """Load from files; defaults are the package's Panda files."""
        tree = read_kinematic_tree(urdf or data_path(DEFAULT_URDF))
        config_path = Path(robot_config or data_path(DEFAULT_ROBOT_CONFIG))
        config = _read_yaml(config_path)
        extra = config.get('joint_limits', {})
        missing = [name for name in tree.joint_names if name not in extra]
        if missing:
            raise ValueError(f'{config_path}: joint_limits missing for {missing}')

        def column(key):
            return np.array([float(extra[name][key]) for name in tree.joint_names])

        limits = JointLimits(
            lower=np.array([joint.lower for joint in tree.joints]),
            upper=np.array([joint.upper for joint in tree.joints]),
            velocity=np.array([joint.velocity for joint in tree.joints]),
            acceleration=column('max_acceleration'),
            jerk=column('max_jerk'),
            effort=np.array([joint.effort for joint in tree.joints]),
            effort_rate=column('max_effort_rate'))
        sphere_model = load_spheres(Path(spheres or data_path(DEFAULT_SPHERES)), tree.link_names)
        for key in ('base_link', 'end_effector_link'):
            if config.get(key) not in tree.link_frame:
                raise ValueError(f'{config_path}: {key} {config.get(key)!r} is not a URDF link')
        named = {name: np.array(q, float) for name, q in config.get('named_configurations',
                                                                    {}).items()}
        for name, q in named.items():
            if q.shape != (len(tree.joints),):
                raise ValueError(f'{config_path}: configuration {name!r} needs '
                                 f'{len(tree.joints)} values')
        return cls(tree, limits, sphere_model, config['base_link'], config['end_effector_link'],
                   named)

    @property
    def joint_names(self) -> list[str]:
        return self.tree.joint_names

    @property
    def dof(self) -> int:
        return len(self.tree.joints)

    @property
    def ready(self) -> np.ndarray:
        """Return the ready configuration (n,) rad."""
        return self.named_configurations['ready'].copy()

    def kinematics(self, device: str | torch.device = 'cpu',
                   dtype: torch.dtype = torch.float32) -> 'RobotKinematics':
        return RobotKinematics(self, device, dtype)

    def ee_frame(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Return the end-effector rotation (3, 3), position (3,) m, base frame, at q (n,) rad."""
        if self._ee_pose is None:
            self._ee_pose = LinkPose(self.tree, self.ee_link)
        return self._ee_pose(np.asarray(q, float))

    def ee_pose(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Return the end-effector position (3,) m and quaternion (4,) x y z w at q (n,) rad."""
        rotation, position = self.ee_frame(q)
        return position, matrix_to_quat_xyzw(rotation)


@dataclass
class KinematicsResult:
    """
    Batched kinematics of a robot for q (B, n), base frame, float tensors.

    ee_pose12 (B, 12): end-effector pose as [row-major R, p] (see kinematics);
    jacobian (B, 6, n) or None; sphere_centers (B, S, 3) m or None; frames: the
    moving-frame poses. All are batch-first views of batch-last storage: fast
    elementwise, but call .contiguous() before handing them to a matmul.
    """

    ee_pose12: torch.Tensor
    jacobian: torch.Tensor | None
    sphere_centers: torch.Tensor | None
    frames: FramePoses

    @property
    def ee_rotation(self) -> torch.Tensor:
        """(B, 3, 3)."""
        return pose12_to_matrix(self.ee_pose12)[0]

    @property
    def ee_position(self) -> torch.Tensor:
        """(B, 3) m."""
        return self.ee_pose12[:, 9:]


class RobotKinematics:
    """Torch kinematics of a RobotModel on one device: EE pose, Jacobian, sphere centres."""

    def __init__(self, model: RobotModel, device: str | torch.device = 'cpu',
                 dtype: torch.dtype = torch.float32):
        self.model = model
        self.chain = Kinematics(model.tree, device, dtype)
        self.device, self.dtype = self.chain.device, dtype
        self._ee = LinkPoses(self.chain, [model.ee_link])
        self._spheres = PointsOnLinks(self.chain, list(model.spheres.link), model.spheres.center)
        self.sphere_radius = self.chain.tensor(model.spheres.radius)
        ee_frames = model.tree.frame_ancestors(model.tree.link_frame[model.ee_link])
        moves_ee = np.array([i + 1 in ee_frames for i in range(model.dof)])
        revolute = np.array([j.kind == 'revolute' for j in model.tree.joints])
        # (n, 1): 1 for the revolute (prismatic) joints that move the end effector.
        self.ee_turning = self.chain.tensor((moves_ee & revolute)[:, None])
        self.ee_sliding = self.chain.tensor((moves_ee & ~revolute)[:, None])

    def __call__(self, q: torch.Tensor, jacobian: bool = True,
                 spheres: bool = True) -> KinematicsResult:
        """Kinematics of q (B, n) rad."""
        frames = self.chain.frames(q)
        ee = self._ee.rows(frames)[0]
        jac = (jacobian_rows(frames.axis, frames.joint_origin, ee[9:], self.ee_turning,
                             self.ee_sliding).permute(2, 0, 1) if jacobian else None)
        centers = self.sphere_centers(frames) if spheres else None
        return KinematicsResult(ee.t(), jac, centers, frames)

    def sphere_centers(self, frames: FramePoses) -> torch.Tensor:
        """Sphere centres (B, S, 3) m of frame poses, a batch-first view of (S, 3, B) storage."""
        return self._spheres(frames)

    def link_poses(self, q: torch.Tensor, links: list[str] | None = None):
        """Rotations (B, L, 3, 3) and positions (B, L, 3) of links (default: all URDF links)."""
        poses = LinkPoses(self.chain, links or self.model.tree.link_names)
        return pose12_to_matrix(poses(self.chain.frames(q)))
