"""
Rotation helpers (numpy). Quaternions are (x, y, z, w) everywhere in storm_ros.

That is the order of ROS messages, so messages convert without reordering;
MuJoCo's (w, x, y, z) is converted at the MuJoCo boundary only.
"""

import mujoco
import numpy as np


def quat_xyzw_to_matrix(quat) -> np.ndarray:
    """
    Rotation matrix (..., 3, 3) of quaternions (..., 4) in (x, y, z, w) order.

    Quaternions are normalised first; a zero quaternion raises ValueError.
    """
    quat = np.asarray(quat, dtype=float)
    norm = np.linalg.norm(quat, axis=-1, keepdims=True)
    if np.any(norm < 1e-12):
        raise ValueError('zero-norm quaternion')
    x, y, z, w = np.moveaxis(quat / norm, -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def matrix_to_quat_xyzw(matrix) -> np.ndarray:
    """Quaternion (..., 4) in (x, y, z, w) order with w >= 0 of rotation matrices (..., 3, 3)."""
    m = np.asarray(matrix, dtype=float)
    if m.shape == (3, 3):  # one matrix (a pose per plan): MuJoCo's C routine, 4 us against 140
        wxyz = np.empty(4)
        mujoco.mju_mat2Quat(wxyz, m.ravel())
        return _with_w_non_negative(quat_wxyz_to_xyzw(wxyz))
    trace = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]
    # Four candidate solutions; take the numerically largest denominator per element.
    candidates = np.stack([
        np.stack([1 + m[..., 0, 0] - m[..., 1, 1] - m[..., 2, 2], m[..., 0, 1] + m[..., 1, 0],
                  m[..., 0, 2] + m[..., 2, 0], m[..., 2, 1] - m[..., 1, 2]], -1),
        np.stack([m[..., 0, 1] + m[..., 1, 0], 1 - m[..., 0, 0] + m[..., 1, 1] - m[..., 2, 2],
                  m[..., 1, 2] + m[..., 2, 1], m[..., 0, 2] - m[..., 2, 0]], -1),
        np.stack([m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1],
                  1 - m[..., 0, 0] - m[..., 1, 1] + m[..., 2, 2],
                  m[..., 1, 0] - m[..., 0, 1]], -1),
        np.stack([m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0],
                  m[..., 1, 0] - m[..., 0, 1], 1 + trace], -1),
    ], -2)
    diag = np.stack([m[..., 0, 0], m[..., 1, 1], m[..., 2, 2], trace], -1)
    best = np.argmax(diag, axis=-1)
    quat = np.take_along_axis(candidates, best[..., None, None], axis=-2)[..., 0, :]
    quat /= np.linalg.norm(quat, axis=-1, keepdims=True)
    return _with_w_non_negative(quat)


def _with_w_non_negative(quat: np.ndarray) -> np.ndarray:
    """Return (x, y, z, w) quaternions (..., 4) flipped where w < 0 (the same rotation)."""
    return np.where(quat[..., 3:] < 0, -quat, quat)


def quat_wxyz_to_xyzw(quat) -> np.ndarray:
    """Reorder MuJoCo (w, x, y, z) quaternions to (x, y, z, w)."""
    return np.roll(np.asarray(quat, dtype=float), -1, axis=-1)


def quaternion_error_percent(quat, goal) -> np.ndarray:
    """Orientation error 100 * (1 - |<q, q_goal>|) of unit (x, y, z, w) quaternions (%)."""
    quat = np.asarray(quat, dtype=float)
    goal = np.asarray(goal, dtype=float)
    quat = quat / np.linalg.norm(quat, axis=-1, keepdims=True)
    goal = goal / np.linalg.norm(goal, axis=-1, keepdims=True)
    return 100.0 * (1.0 - np.abs(np.sum(quat * goal, axis=-1)))


def quat_xyzw_to_wxyz(quat) -> np.ndarray:
    """Reorder (x, y, z, w) quaternions to MuJoCo's (w, x, y, z)."""
    return np.roll(np.asarray(quat, dtype=float), 1, axis=-1)
