"""
The simulated cell's static geometry: a table plus obstacle primitives (numpy only).

Read from a scene file (default config/scene.yaml, format described there).
Everything is in the base frame panda_link0, metres, quaternions (x, y, z, w).
``Scene.signed_distance`` gives ground truth for tests and evaluations.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from storm_ros.data import data_path
from storm_ros.robot.transforms import quat_xyzw_to_matrix
import yaml

SCENE_FILE = 'config/scene.yaml'
SIZE_LENGTH = {'box': 3, 'sphere': 1, 'cylinder': 2, 'plane': 2}


@dataclass(frozen=True)
class Primitive:
    """
    One solid shape: name, shape, pose in panda_link0 and size (see SIZE_LENGTH).

    position (3,) m; orientation (4,) quaternion (x, y, z, w), unit norm; size
    full extents (m): box (x, y, z), sphere (radius,), cylinder (radius, height)
    along its z axis, plane (x, y) with 0 meaning infinite, solid below its z = 0.
    """

    name: str
    shape: str
    position: np.ndarray
    orientation: np.ndarray
    size: np.ndarray

    @property
    def rotation(self) -> np.ndarray:
        """Return the (3, 3) rotation of the shape frame in panda_link0."""
        return quat_xyzw_to_matrix(self.orientation)

    def to_local(self, points) -> np.ndarray:
        """Express points (N, 3) in panda_link0 in the shape frame, (N, 3) m."""
        return (np.asarray(points, float) - self.position) @ self.rotation

    def signed_distance(self, points) -> np.ndarray:
        """Return the signed distance (N,) m of points (N, 3) in panda_link0; < 0 inside."""
        p = self.to_local(points)
        if self.shape == 'sphere':
            return np.linalg.norm(p, axis=1) - self.size[0]
        if self.shape == 'plane':
            return p[:, 2]
        if self.shape == 'box':
            excess = np.abs(p) - self.size / 2
        else:
            excess = np.stack([np.linalg.norm(p[:, :2], axis=1) - self.size[0],
                               np.abs(p[:, 2]) - self.size[1] / 2], axis=1)
        outside = np.linalg.norm(np.maximum(excess, 0.0), axis=1)
        return outside + np.minimum(excess.max(axis=1), 0.0)


@dataclass(frozen=True)
class Scene:
    """The table and the obstacles of the cell."""

    table: Primitive
    obstacles: tuple[Primitive, ...]

    @property
    def objects(self) -> tuple[Primitive, ...]:
        """Return the table followed by the obstacles."""
        return (self.table, *self.obstacles)

    def signed_distance(self, points) -> np.ndarray:
        """Return the distance (N,) m of points (N, 3) in panda_link0 to the nearest object."""
        return np.min([item.signed_distance(points) for item in self.objects], axis=0)

    @classmethod
    def load(cls, path: str | Path | None = None) -> 'Scene':
        """Read a scene file: absolute, or relative to the package share (default scene)."""
        path = Path(path or SCENE_FILE)
        path = path if path.is_absolute() else data_path(str(path))
        try:
            with open(path) as stream:
                content = yaml.safe_load(stream)
            table = _primitive(content['table'])
            obstacles = tuple(_primitive(item) for item in content.get('obstacles') or ())
        except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
            raise ValueError(f'scene file {path}: {exc}') from exc
        names = [item.name for item in (table, *obstacles)]
        if len(set(names)) != len(names):
            raise ValueError(f'scene file {path}: object names must be unique, got {names}')
        return cls(table, obstacles)


def _primitive(entry: dict) -> Primitive:
    shape = entry['shape']
    if shape not in SIZE_LENGTH:
        raise ValueError(f'{entry.get("name")}: shape must be one of {sorted(SIZE_LENGTH)}')
    position = np.array(entry['position'], float)
    orientation = np.array(entry.get('orientation', [0.0, 0.0, 0.0, 1.0]), float)
    size = np.array(entry['size'], float)
    if position.shape != (3,) or orientation.shape != (4,) or not np.linalg.norm(orientation):
        raise ValueError(f'{entry["name"]}: position needs 3 values, orientation a non-zero '
                         'quaternion (x, y, z, w)')
    if size.shape != (SIZE_LENGTH[shape],) or np.any(size < 0) or (
            shape != 'plane' and not np.all(size > 0)):
        raise ValueError(f'{entry["name"]}: a {shape} needs {SIZE_LENGTH[shape]} positive sizes')
    values = np.concatenate([position, orientation, size])
    if not np.all(np.isfinite(values)):
        raise ValueError(f'{entry["name"]}: non-finite pose or size')
    orientation = orientation / np.linalg.norm(orientation)
    return Primitive(str(entry['name']), shape, position, orientation, size)
