"""
The scene perception of the cell: camera frames + joint states -> scene and robot clouds.

Each frame is masked with the joint state nearest its stamp (kept in a short
history), so a moving arm is masked where it was when the frame was taken. A
frame newer than every joint state near it waits (the newest such frame only)
until a joint state within the tolerance arrives. Two modes:

- static (the paper: the scene is computed once at the start): the first
  ``static_frames`` frames that have a joint state are filtered, merged and the
  result kept; later frames only update the robot points. New settings start a
  new capture; the old scene stays until the new one is complete.
- streaming: every frame gives a new scene.

Clouds are (N, 3) float32 in the base frame (panda_link0), m; stamps in s.
"""

from dataclasses import dataclass, field

import numpy as np
from storm_ros.perception.cloud_filter import CloudFilter, PointCloudFilterSettings
from storm_ros.perception.robot_body import RobotBody
from storm_ros.robot.model import RobotModel

HISTORY_SECONDS = 2.0


class JointStateHistory:
    """The most recent joint states (ring buffer), searchable by stamp."""

    def __init__(self, dof: int, capacity: int):
        self._stamps = np.full(capacity, np.nan)
        self._positions = np.zeros((capacity, dof))
        self._next = 0

    def clear(self) -> None:
        """Forget every state."""
        self._stamps[:] = np.nan
        self._next = 0

    def add(self, stamp: float, position) -> None:
        """Store joint positions (n,) rad measured at ``stamp`` (s)."""
        self._stamps[self._next] = stamp
        self._positions[self._next] = position
        self._next = (self._next + 1) % len(self._stamps)

    def nearest(self, stamp: float) -> tuple[float, np.ndarray] | None:
        """Return (stamp, positions (n,)) of the state nearest ``stamp``; None when empty."""
        gaps = np.abs(self._stamps - stamp)
        if np.all(np.isnan(gaps)):
            return None
        best = int(np.nanargmin(gaps))
        return float(self._stamps[best]), self._positions[best].copy()


@dataclass
class FrameResult:
    """
    What one frame produced.

    status: 'done' (filtered), 'pending' (waits for a joint state) or 'no joint
    state' (dropped: no joint state near its stamp); scene: a new scene cloud
    (M, 3) to publish, or None; robot_points: the sampled robot surface (P, 3)
    at the frame's joint state ('done' only); joint_state_gap: |frame stamp -
    nearest joint state stamp| (s), None without any; timings: per-stage times
    of this frame (ms); tag: the caller's handle of the frame (e.g. its header).
    """

    stamp: float
    status: str
    tag: object = None
    scene: np.ndarray | None = None
    robot_points: np.ndarray | None = None
    joint_state_gap: float | None = None
    timings: dict[str, float] = field(default_factory=dict)


class ScenePerception:
    """Core of the pointcloud_filter node: scene cloud (static or streaming) and robot points."""

    def __init__(self, model: RobotModel, settings: PointCloudFilterSettings,
                 camera_to_base: np.ndarray, joint_state_rate: float = 1000.0):
        """Keep ``HISTORY_SECONDS`` of joint states arriving at up to ``joint_state_rate`` Hz."""
        self.body = RobotBody(model, settings.robot_point_spacing)
        self.filter = CloudFilter(self.body, settings, camera_to_base)
        self.history = JointStateHistory(model.dof, int(HISTORY_SECONDS * joint_state_rate))
        self.scene: np.ndarray | None = None
        self._captured: list[np.ndarray] = []
        self._pending: tuple[float, np.ndarray, object] | None = None
        self._newest_state = -np.inf

    @property
    def settings(self) -> PointCloudFilterSettings:
        """Return the settings in force."""
        return self.filter.settings

    @property
    def capturing(self) -> bool:
        """Whether frames still go into the scene (streaming, or a static capture under way)."""
        settings = self.settings
        return settings.mode == 'streaming' or len(self._captured) < settings.static_frames

    def configure(self, settings: PointCloudFilterSettings, camera_to_base: np.ndarray) -> None:
        """Take new settings and extrinsic (4, 4); in static mode, capture the scene again."""
        self.filter.configure(settings, camera_to_base)
        self._captured = []

    def forget_joint_states(self) -> None:
        """Drop the joint states and the frame waiting for one (their clock restarted)."""
        self.history.clear()
        self._pending = None
        self._newest_state = -np.inf

    def add_joint_state(self, stamp: float, position) -> FrameResult | None:
        """
        Record the (filtered) joint positions (n,) rad at ``stamp`` (s).

        Returns the result of the waiting frame if this state completes or ends
        its wait, else None.
        """
        self.history.add(stamp, position)
        self._newest_state = max(self._newest_state, stamp)
        if self._pending is None:
            return None
        frame_stamp, points, tag = self._pending
        gap = abs(stamp - frame_stamp)
        if gap <= self.settings.joint_state_tolerance:
            self._pending = None
            return self._process(frame_stamp, points, tag, position, gap)
        if stamp > frame_stamp:
            self._pending = None
            return FrameResult(frame_stamp, 'no joint state', tag, joint_state_gap=gap)
        return None

    def add_frame(self, stamp: float, points_camera: np.ndarray, tag=None) -> FrameResult:
        """Process one camera frame (N, 3) in the optical frame taken at ``stamp`` (s)."""
        state = self.history.nearest(stamp)
        gap = None if state is None else abs(state[0] - stamp)
        if gap is not None and gap <= self.settings.joint_state_tolerance:
            return self._process(stamp, points_camera, tag, state[1], gap)
        if self._newest_state < stamp:
            self._pending = (stamp, points_camera, tag)
            return FrameResult(stamp, 'pending', tag, joint_state_gap=gap)
        return FrameResult(stamp, 'no joint state', tag, joint_state_gap=gap)

    def _process(self, stamp: float, points_camera: np.ndarray, tag, position,
                 gap: float) -> FrameResult:
        self.filter.timings = {}
        body = self.body.pose(position)
        result = FrameResult(stamp, 'done', tag, robot_points=body.surface_points,
                             joint_state_gap=gap)
        if not self.capturing:
            return result
        self._captured.append(self.filter.frame_points(points_camera, body))
        if self.settings.mode == 'static' and self.capturing:
            result.timings = dict(self.filter.timings)
            return result
        merged = np.concatenate(self._captured)
        if len(self._captured) > 1:
            merged = self.filter.voxel_downsample(merged)
        self.scene = result.scene = self.filter.finish(merged)
        if self.settings.mode == 'streaming':
            self._captured = []
        result.timings = dict(self.filter.timings)
        return result
