"""
The robot's body for point-cloud work: masking spheres and surface points at a joint state.

Surface points are sampled once, per link in the link frame, on the URDF
collision geometry (boxes, cylinders, spheres: what MuJoCo renders too), with
yourdfpy and trimesh; points that fall inside another primitive of the same
link are dropped, so only the outer surface remains. Each update maps them and
the collision-sphere centres to the base frame with one forward-kinematics pass.
"""

from dataclasses import dataclass

import numpy as np
from storm_ros.robot.model import RobotModel
import torch
import trimesh
import yourdfpy

SPHERE_SUBDIVISIONS = 3  # icosphere of 1280 faces: within 0.2 mm of a 6 cm sphere


@dataclass(frozen=True)
class Primitive:
    """One URDF collision primitive: kind, size (box: extents; cylinder: r, l; sphere: r)."""

    link: str
    kind: str
    size: tuple[float, ...]
    origin: np.ndarray

    def mesh(self) -> trimesh.Trimesh:
        """Return a triangle mesh of the primitive in its link frame (m)."""
        if self.kind == 'box':
            mesh = trimesh.creation.box(self.size)
        elif self.kind == 'cylinder':
            mesh = trimesh.creation.cylinder(self.size[0], self.size[1], sections=48)
        else:
            mesh = trimesh.creation.icosphere(SPHERE_SUBDIVISIONS, self.size[0])
        return mesh.apply_transform(self.origin)

    def contains(self, points: np.ndarray, shrink: float) -> np.ndarray:
        """Return whether link-frame points (N, 3) are inside the primitive, shrunk (m)."""
        local = (points - self.origin[:3, 3]) @ self.origin[:3, :3]
        if self.kind == 'box':
            return np.all(np.abs(local) < np.asarray(self.size) / 2 - shrink, axis=1)
        if self.kind == 'cylinder':
            radial = np.hypot(local[:, 0], local[:, 1])
            return (radial < self.size[0] - shrink) & (np.abs(local[:, 2]) < self.size[1] / 2
                                                       - shrink)
        return np.linalg.norm(local, axis=1) < self.size[0] - shrink


def collision_primitives(urdf_path) -> list[Primitive]:
    """Read every box, cylinder and sphere collision element of a URDF (meshes are refused)."""
    urdf = yourdfpy.URDF.load(str(urdf_path), build_scene_graph=False, load_meshes=False,
                              build_collision_scene_graph=False, load_collision_meshes=False)
    primitives = []
    for link in urdf.robot.links:
        for collision in link.collisions:
            geometry = collision.geometry
            origin = np.eye(4) if collision.origin is None else np.asarray(collision.origin)
            if geometry.box is not None:
                primitives.append(Primitive(link.name, 'box', tuple(geometry.box.size), origin))
            elif geometry.cylinder is not None:
                primitives.append(Primitive(link.name, 'cylinder', (
                    geometry.cylinder.radius, geometry.cylinder.length), origin))
            elif geometry.sphere is not None:
                primitives.append(Primitive(link.name, 'sphere', (geometry.sphere.radius,),
                                            origin))
            else:
                raise ValueError(f'{urdf_path}: collision geometry of {link.name} is not a '
                                 'box, cylinder or sphere')
    return primitives


def sample_collision_surface(model: RobotModel, spacing: float,
                             seed: int = 0) -> tuple[list[str], np.ndarray]:
    """
    Sample the outer surface of every link's collision geometry, about one point per spacing².

    Returns the link of each point (P,) and the points (P, 3) in their link frames
    (m), grouped by link from the root to the tip.
    """
    primitives = collision_primitives(model.tree.path)
    links = sorted(dict.fromkeys(p.link for p in primitives),
                   key=lambda link: model.tree.link_frame[link])
    rng = np.random.default_rng(seed)
    names, points = [], []
    for link in links:
        own = [p for p in primitives if p.link == link]
        for primitive in own:
            mesh = primitive.mesh()
            count = max(1, int(round(mesh.area / spacing ** 2)))
            samples = trimesh.sample.sample_surface(mesh, count, seed=rng)[0]
            inside = np.zeros(len(samples), bool)
            for other in own:
                if other is not primitive:
                    inside |= other.contains(samples, shrink=1e-4)
            points.append(samples[~inside])
            names += [link] * int(np.count_nonzero(~inside))
    return names, np.concatenate(points)


@dataclass(frozen=True)
class BodyPose:
    """The body at one joint state: sphere centres (S, 3) and surface points (P, 3), base frame."""

    sphere_centers: np.ndarray
    surface_points: np.ndarray


class _FramePoints:
    """
    Points fixed to links, grouped by moving frame and expressed in it.

    Mapped with numpy: the same (3P, 12) torch product as PointsOnLinks takes
    tens of ms for one configuration when the intra-op thread pool is contended.
    """

    def __init__(self, model: RobotModel, links, points: np.ndarray):
        tree = model.tree
        frames = np.array([tree.link_frame[link] for link in links])
        local = np.empty((len(links), 3))
        for link in set(links):
            rows = np.array(links) == link
            offset = tree.link_offset[link]
            local[rows] = points[rows] @ offset[:3, :3].T + offset[:3, 3]
        self._groups = [(int(f), np.flatnonzero(frames == f), local[frames == f])
                        for f in np.unique(frames)]
        self._count = len(links)

    def __call__(self, rotations: np.ndarray, positions: np.ndarray) -> np.ndarray:
        """Return the points (P, 3) in the base frame for moving-frame poses (F, 3, 3), (F, 3)."""
        out = np.empty((self._count, 3))
        for frame, rows, local in self._groups:
            out[rows] = local @ rotations[frame].T + positions[frame]
        return out


class RobotBody:
    """Collision spheres and sampled collision surface of a robot, posed by joint positions."""

    def __init__(self, model: RobotModel, point_spacing: float):
        """Sample the surface about every ``point_spacing`` m (once, in the link frames)."""
        self.model = model
        self._chain = model.kinematics(dtype=torch.float64).chain
        spheres = model.spheres
        self._centers = _FramePoints(model, spheres.link, spheres.center)
        links, points = sample_collision_surface(model, point_spacing)
        self.surface_links = np.array(links)
        self._surface = _FramePoints(model, links, points)
        self._extra = np.array([spheres.mask_extra_margin.get(link, 0.0)
                                for link in spheres.link])

    def mask_radius(self, margin: float) -> np.ndarray:
        """Return the masking radius (S,) m: sphere radius + margin + the link's extra margin."""
        return self.model.spheres.radius + margin + self._extra

    def pose(self, q) -> BodyPose:
        """Return sphere centres and surface points at joint positions q (n,) rad."""
        frames = self._chain.frames(torch.as_tensor(np.asarray(q, float)[None]))
        rotations, positions = (part[:, 0].numpy() for part in frames.matrices())
        return BodyPose(self._centers(rotations, positions), self._surface(rotations, positions))


def outside_spheres(points: np.ndarray, centers: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """
    Return whether each point (N, 3) lies outside every sphere (centres (S, 3), radii (S,)).

    Only points inside the spheres' bounding box are tested against each sphere.
    """
    keep = np.ones(len(points), bool)
    low = (centers - radius[:, None]).min(axis=0)
    high = (centers + radius[:, None]).max(axis=0)
    near = np.flatnonzero(np.all((points >= low) & (points <= high), axis=1))
    if near.size:
        offsets = points[near, None, :] - centers[None].astype(points.dtype)
        inside = np.einsum('nsk,nsk->ns', offsets, offsets) < (radius ** 2)[None]
        keep[near[inside.any(axis=1)]] = False
    return keep
