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


CLOCK_MISMATCH = 3600.0
"""Stamps this far (s) from a node's clock or its newest state come from another time base."""

GOAL_NOW, GOAL_WAITS, GOAL_FOREIGN_STAMP = 'now', 'waits', 'foreign stamp'
"""What GoalSchedule.offer says of a goal: at once, at its stamp, at once (another time base)."""


class GoalSchedule:
    """
    When an accepted goal takes effect: at its stamp, or at once.

    Stamps are seconds on the ROS clock (sim time in the simulated cell). A
    goal stamped zero, or not later than the newest state, takes effect at
    once. A goal stamped later waits for the first state stamped at or after
    it: a lockstep run that stamps its goals ahead of the clock thus applies
    each one at the same tick every time, provided the message arrives before
    that tick (one that arrives later takes effect at once). The newest goal
    replaces a waiting one. A stamp more than ``max_lead`` s ahead of the
    newest state comes from another time base (a sender without use_sim_time):
    that goal takes effect at once.
    """

    def __init__(self, max_lead: float = CLOCK_MISMATCH):
        self.max_lead = max_lead
        self.waiting = None  # (stamp s, goal) of the goal that waits for its stamp

    def offer(self, stamp: float, goal, newest_state: float | None) -> str:
        """
        Take a goal stamped ``stamp`` (s); return GOAL_NOW, GOAL_WAITS or GOAL_FOREIGN_STAMP.

        newest_state: stamp (s) of the newest joint state, None before the first
        (a stamped goal then waits for the first state).
        """
        self.waiting = None
        if stamp <= 0.0 or (newest_state is not None and stamp <= newest_state + 1e-9):
            return GOAL_NOW
        if newest_state is not None and stamp - newest_state > self.max_lead:
            return GOAL_FOREIGN_STAMP
        self.waiting = (stamp, goal)
        return GOAL_WAITS

    def due(self, state_stamp: float):
        """Return the waiting goal if it takes effect with the state stamped state_stamp (s)."""
        if self.waiting is None:
            return None
        stamp, goal = self.waiting
        if state_stamp + 1e-9 < stamp <= state_stamp + self.max_lead:
            return None
        self.waiting = None
        return goal


def goal_takes_effect_at(stamp: float, newest_state: float) -> float:
    """
    Return the stamp (s) of the first state a goal acts on, as GoalSchedule decides.

    stamp: the goal's header stamp (s); newest_state: the stamp (s) of the newest
    joint state when the goal came. For reading recorded runs.
    """
    waits = GoalSchedule().offer(stamp, None, newest_state) == GOAL_WAITS
    return stamp if waits else newest_state
