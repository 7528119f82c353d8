"""
Read a URDF into a kinematic tree of moving frames (numpy, no torch).

A *moving frame* is the root link or the child link of an actuated joint. Every
other link is rigidly attached (through fixed joints) to exactly one moving
frame, with a constant offset. Forward kinematics then only has to compose one
transform per actuated joint; any link pose is its frame's pose times its offset.
"""

from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree

import numpy as np

SUPPORTED_JOINTS = ('revolute', 'continuous', 'prismatic')


class URDFError(ValueError):
    """The URDF file is missing, malformed, or not a tree this package supports."""


@dataclass(frozen=True)
class JointSpec:
    """
    One actuated joint.

    origin: (4, 4) transform from the parent *moving frame* to the joint frame
    at zero displacement; axis: (3,) unit axis in the joint frame. Limits in
    rad, rad/s, Nm (or m, m/s, N for prismatic joints); inf where unlimited.
    """

    name: str
    kind: str
    parent_frame: int
    child_link: str
    origin: np.ndarray
    axis: np.ndarray
    lower: float
    upper: float
    velocity: float
    effort: float


@dataclass(frozen=True)
class KinematicTree:
    """
    Moving frames of a URDF: frame 0 is the root link, frame i+1 the child of joints[i].

    link_frame maps every link to its moving frame; link_offset to the constant
    (4, 4) transform from that frame to the link.
    """

    path: Path
    root_link: str
    joints: tuple[JointSpec, ...]
    link_frame: dict[str, int]
    link_offset: dict[str, np.ndarray]

    @property
    def joint_names(self) -> list[str]:
        return [joint.name for joint in self.joints]

    @property
    def link_names(self) -> list[str]:
        return list(self.link_frame)

    def frame_parents(self) -> list[int]:
        """Parent frame of every moving frame (-1 for the root)."""
        return [-1] + [joint.parent_frame for joint in self.joints]

    def frame_ancestors(self, frame: int) -> set[int]:
        """Frames on the path from the root to ``frame`` (inclusive)."""
        parents = self.frame_parents()
        chain = set()
        while frame >= 0:
            chain.add(frame)
            frame = parents[frame]
        return chain


def _load_urdf(path: Path):
    import yourdfpy

    if not path.is_file():
        raise URDFError(f'URDF file {path} does not exist')
    try:  # yourdfpy silently recovers from broken XML; refuse it first
        ElementTree.parse(path)
    except ElementTree.ParseError as exc:
        raise URDFError(f'URDF file {path} is not well-formed XML: {exc}') from exc
    try:
        return yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False,
                                  build_collision_scene_graph=False,
                                  load_collision_meshes=False)
    except Exception as exc:  # yourdfpy/lxml raise many types for bad files
        raise URDFError(f'URDF file {path} could not be parsed: {exc}') from exc


def _limit(value, default: float) -> float:
    return float(default if value is None else value)


def read_kinematic_tree(path: str | Path) -> KinematicTree:
    """Parse ``path`` into a KinematicTree; raise URDFError naming the file on any problem."""
    path = Path(path)
    urdf = _load_urdf(path)
    links = [link.name for link in urdf.robot.links]
    children: dict[str, list] = {name: [] for name in links}
    has_parent = set()
    for joint in urdf.robot.joints:
        if joint.parent not in children or joint.child not in children:
            raise URDFError(f'URDF file {path}: joint {joint.name!r} names an unknown link')
        if joint.child in has_parent:
            raise URDFError(f'URDF file {path}: link {joint.child!r} has two parents')
        has_parent.add(joint.child)
        children[joint.parent].append(joint)
    roots = [name for name in links if name not in has_parent]
    if len(roots) != 1:
        raise URDFError(f'URDF file {path}: expected one root link, found {roots}')

    root = roots[0]
    link_frame = {root: 0}
    link_offset = {root: np.eye(4)}
    joints: list[JointSpec] = []
    stack = [root]
    while stack:
        parent = stack.pop(0)
        for joint in children[parent]:
            origin = joint.origin if joint.origin is not None else np.eye(4)
            to_joint = link_offset[parent] @ origin
            if joint.type == 'fixed':
                link_frame[joint.child] = link_frame[parent]
                link_offset[joint.child] = to_joint
            elif joint.type in SUPPORTED_JOINTS:
                axis = np.asarray(joint.axis if joint.axis is not None else (1, 0, 0), float)
                limit = joint.limit
                unbounded = joint.type == 'continuous' or limit is None
                joints.append(JointSpec(
                    name=joint.name,
                    kind='prismatic' if joint.type == 'prismatic' else 'revolute',
                    parent_frame=link_frame[parent],
                    child_link=joint.child,
                    origin=to_joint,
                    axis=axis / np.linalg.norm(axis),
                    lower=-np.inf if unbounded else _limit(limit.lower, -np.inf),
                    upper=np.inf if unbounded else _limit(limit.upper, np.inf),
                    velocity=_limit(limit.velocity if limit else None, np.inf),
                    effort=_limit(limit.effort if limit else None, np.inf)))
                link_frame[joint.child] = len(joints)
                link_offset[joint.child] = np.eye(4)
            else:
                raise URDFError(f'URDF file {path}: joint {joint.name!r} has unsupported '
                                f'type {joint.type!r}')
            stack.append(joint.child)
    return KinematicTree(path=path, root_link=root, joints=tuple(joints),
                         link_frame=link_frame, link_offset=link_offset)
