"""
The simulated cell's geometry: a table, obstacle primitives, optionally a tray and a ball.

Read from a scene file (default config/scene.yaml, format described there;
config/scene_balance.yaml adds the tray held by the hand and the ball of the
balancing task; config/scene_moving.yaml a box that slides across the arm's
path). Everything is in the base frame panda_link0, metres, quaternions (x, y,
z, w), except the tray, which is fixed to the end effector.
``Scene.signed_distance`` gives ground truth for tests and evaluations.

A moving obstacle slides in a straight line from its position to
``motion_end`` at ``speed``, starting ``motion_start`` s after each reset of
the simulation (start-up included), and rests before and after. Its motion is
a function of the time elapsed since that reset, so every trial of an
experiment sees the same crossing.
"""

import dataclasses
from dataclasses import dataclass, field
import math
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
    A moving obstacle has a velocity (3,) m/s, non-zero during ``motion_duration``
    s from ``motion_start`` s after a reset; ``position`` is where it rests until then.
    """

    name: str
    shape: str
    position: np.ndarray
    orientation: np.ndarray
    size: np.ndarray
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(3))
    motion_start: float = 0.0
    motion_duration: float = 0.0

    @property
    def moving(self) -> bool:
        """Whether the shape ever moves."""
        return bool(self.motion_duration > 0 and np.any(self.velocity))

    def displacement(self, elapsed) -> np.ndarray:
        """Return the offset (..., 3) m from ``position`` at times (...) s since a reset."""
        moved = np.clip(np.asarray(elapsed, float) - self.motion_start, 0.0,
                        self.motion_duration)
        return moved[..., None] * self.velocity

    @property
    def rotation(self) -> np.ndarray:
        """Return the (3, 3) rotation of the shape frame in panda_link0."""
        return quat_xyzw_to_matrix(self.orientation)

    def to_local(self, points) -> np.ndarray:
        """Express points (N, 3) in panda_link0 in the shape frame, (N, 3) m."""
        return (np.asarray(points, float) - self.position) @ self.rotation

    def signed_distance(self, points, elapsed=0.0) -> np.ndarray:
        """
        Return the signed distance (N,) m of points (N, 3) in panda_link0; < 0 inside.

        elapsed: time (s) since the last reset, one for all points or (N,), for
        a moving shape.
        """
        points = np.asarray(points, float)
        if self.moving:
            points = points - self.displacement(np.broadcast_to(elapsed, points.shape[:1]))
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
class Tray:
    """
    A flat tray rigidly held by the hand (balancing task).

    Tray frame: origin at the centre of the top surface, z along its normal
    (up when the tray is level), x and y in the surface. position (3,) m and
    orientation (4,) quaternion (x, y, z, w) place the tray frame in the end
    effector frame panda_hand_tcp; size (3,) m: full extents x, y and thickness;
    mass (kg).
    """

    position: np.ndarray
    orientation: np.ndarray
    size: np.ndarray
    mass: float

    @property
    def rotation(self) -> np.ndarray:
        """Return the (3, 3) rotation of the tray frame in the end-effector frame."""
        return quat_xyzw_to_matrix(self.orientation)

    @property
    def half_extent(self) -> np.ndarray:
        """Return the half extents (2,) m of the surface along tray x and y."""
        return self.size[:2] / 2

    def pose(self, ee_rotation, ee_position) -> tuple[np.ndarray, np.ndarray]:
        """Return the tray frame (rotation (3, 3), origin (3,) m) for an end-effector pose."""
        ee_rotation = np.asarray(ee_rotation, float)
        return (ee_rotation @ self.rotation,
                np.asarray(ee_position, float) + ee_rotation @ self.position)

    def on_surface(self, points) -> np.ndarray:
        """Whether points (..., 3) in the tray frame lie over the surface (|x|, |y| inside)."""
        points = np.asarray(points, float)
        return np.all(np.abs(points[..., :2]) <= self.half_extent, axis=-1) & (
            points[..., 2] >= 0.0)


@dataclass(frozen=True)
class Ball:
    """
    The ball rolling on the tray: radius (m), mass (kg), initial_offset (2,) m.

    Each episode starts with the ball at rest on the tray, its centre at a
    distance from the tray centre drawn uniformly from initial_offset
    [min, max], in a uniformly random direction.
    """

    radius: float
    mass: float
    initial_offset: np.ndarray


@dataclass(frozen=True)
class Scene:
    """The table and the obstacles of the cell; tray and ball for the balancing task."""

    table: Primitive
    obstacles: tuple[Primitive, ...]
    tray: Tray | None = None
    ball: Ball | None = None

    @property
    def objects(self) -> tuple[Primitive, ...]:
        """Return the table followed by the obstacles."""
        return (self.table, *self.obstacles)

    @property
    def moving_obstacles(self) -> tuple[Primitive, ...]:
        """Return the obstacles that move."""
        return tuple(item for item in self.obstacles if item.moving)

    def signed_distance(self, points, elapsed=0.0) -> np.ndarray:
        """
        Return the distance (N,) m of points (N, 3) in panda_link0 to the nearest object.

        elapsed: time (s) since the last reset, scalar or (N,) (moving obstacles).
        """
        return np.min([item.signed_distance(points, elapsed) for item in self.objects], axis=0)

    @classmethod
    def load(cls, path: str | Path | None = None) -> 'Scene':
        """Read a scene file: absolute, or relative to the package share (default scene)."""
        path = Path(path or SCENE_FILE)
        path = path if path.is_absolute() else data_path(str(path))
        try:
            content = _read_scene_file(path)
            table = _primitive(content['table'])
            obstacles = tuple(_primitive(item) for item in content.get('obstacles') or ())
            obstacles += tuple(_moving_primitive(item)
                               for item in content.get('moving_obstacles') or ())
            tray = _tray(content['tray']) if 'tray' in content else None
            ball = _ball(content['ball'], tray) if 'ball' in content else None
        except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
            raise ValueError(f'scene file {path}: {exc}') from exc
        names = [item.name for item in (table, *obstacles)]
        if len(set(names)) != len(names):
            raise ValueError(f'scene file {path}: object names must be unique, got {names}')
        return cls(table, obstacles, tray, ball)


def _read_scene_file(path: Path) -> dict:
    """Read a scene file; ``base: <scene file>`` takes that file's sections as defaults."""
    with open(path) as stream:
        content = yaml.safe_load(stream)
    if 'base' not in content:
        return content
    base = Path(content.pop('base'))
    base = base if base.is_absolute() else data_path(str(base))
    if base.resolve() == path.resolve():
        raise ValueError('a scene file cannot be its own base')
    return {**_read_scene_file(base), **content}


def _tray(entry: dict) -> Tray:
    position = np.array(entry['position'], float)
    orientation = np.array(entry['orientation'], float)
    size = np.array(entry['size'], float)
    mass = float(entry['mass'])
    values = np.concatenate([position, orientation, size])
    if (position.shape != (3,) or orientation.shape != (4,) or size.shape != (3,)
            or not np.all(np.isfinite(values)) or not np.all(size > 0)
            or not np.linalg.norm(orientation) or not mass > 0):
        raise ValueError('tray: needs position (3), a non-zero quaternion (x, y, z, w), '
                         '3 positive sizes and a mass > 0')
    return Tray(position, orientation / np.linalg.norm(orientation), size, mass)


def _ball(entry: dict, tray: Tray | None) -> Ball:
    if tray is None:
        raise ValueError('ball: a ball needs a tray')
    radius, mass = float(entry['radius']), float(entry['mass'])
    offset = np.array(entry['initial_offset'], float)
    if not (radius > 0 and mass > 0) or offset.shape != (2,) or not (
            0 <= offset[0] <= offset[1] < tray.half_extent.min()):
        raise ValueError('ball: needs radius > 0, mass > 0 and initial_offset [min, max] '
                         'with 0 <= min <= max < half the tray')
    return Ball(radius, mass, offset)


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


def _moving_primitive(entry: dict) -> Primitive:
    primitive = _primitive(entry)
    end = np.array(entry['motion_end'], float)
    speed, start = float(entry['speed']), float(entry['motion_start'])
    path = end - primitive.position if end.shape == (3,) else np.zeros(3)
    length = float(np.linalg.norm(path))
    if not (np.all(np.isfinite(path)) and length > 0 and math.isfinite(speed) and speed > 0
            and math.isfinite(start) and start >= 0):
        raise ValueError(f'{primitive.name}: a moving obstacle needs motion_end (3 values) away '
                         'from its position, a speed > 0 and motion_start >= 0')
    if primitive.shape == 'plane':
        raise ValueError(f'{primitive.name}: a plane cannot move')
    return dataclasses.replace(primitive, velocity=path * (speed / length), motion_start=start,
                               motion_duration=length / speed)
