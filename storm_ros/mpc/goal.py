"""Validation of end-effector goals before they reach the controller."""

import numpy as np


class GoalError(ValueError):
    """A goal the planner refuses, with the reason and its kind (frame, values, reach)."""

    def __init__(self, kind: str, reason: str):
        super().__init__(reason)
        self.kind = kind


def validate_goal(position, quaternion_xyzw, frame_id: str, base_frame: str,
                  reach_center, max_reach: float) -> tuple[np.ndarray, np.ndarray]:
    """
    Return (position (3,), unit quaternion (4,)) of a goal, or raise GoalError.

    The frame must be ``base_frame`` (an empty frame id means base); values must
    be finite, the quaternion non-zero, and the position within ``max_reach`` m
    of ``reach_center`` (the shoulder), the sphere the arm can reach.
    """
    if frame_id not in ('', base_frame):
        raise GoalError('frame',
                        f'goal frame {frame_id!r} is unknown (expected {base_frame!r})')
    position = np.asarray(position, float)
    quaternion = np.asarray(quaternion_xyzw, float)
    if not (np.all(np.isfinite(position)) and np.all(np.isfinite(quaternion))):
        raise GoalError('values', 'goal has NaN or infinite values')
    norm = np.linalg.norm(quaternion)
    if norm < 1e-6:
        raise GoalError('quaternion', 'goal orientation is a zero-norm quaternion')
    distance = np.linalg.norm(position - np.asarray(reach_center, float))
    if distance > max_reach:
        raise GoalError('reach', f'goal position {np.round(position, 3).tolist()} is '
                        f'{distance:.3f} m from the shoulder, beyond the {max_reach} m reach')
    return position, quaternion / norm
