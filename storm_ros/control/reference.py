"""
Joint-space references of the torque controller: a planner command and a brake.

Both give the desired (q, qd, qdd), each (n,) in rad, rad/s, rad/s^2, at a time
t (s, the simulation/ROS time base of the command stamps).
"""

from bisect import bisect_right
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class JointCommand:
    """
    A joint trajectory received at ``stamp`` (s): P points, each (q, qd, qdd).

    stamp: the header stamp, the time of the state the trajectory was planned
    from; times (P,) s: when each point is due (strictly increasing, at or
    after stamp; default one point at stamp); position, velocity,
    acceleration: (P, n), or (n,) for one point. Sampled at constant
    acceleration within a segment, as the planner integrates its steps: the
    desired state at t is q_i + qd_i dt + qdd_i dt^2 / 2, qd_i + qdd_i dt,
    qdd_i with i the last point due at or before t and dt = t - times[i]
    (before the first point, from the first; past the last, from the last).
    """

    stamp: float
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    times: np.ndarray | None = None

    def __post_init__(self):
        """Raise ValueError for non-finite values, mismatched shapes or unordered times."""
        # ndarray methods, not numpy's functions: a command is checked twice per plan
        arrays = [np.asarray(getattr(self, name), float)
                  for name in ('position', 'velocity', 'acceleration')]
        arrays = [a[None] if a.ndim == 1 else a for a in arrays]
        times = np.asarray(self.stamp if self.times is None else self.times, float).reshape(-1)
        shape = arrays[0].shape
        if len(shape) != 2 or shape[0] == 0 or any(a.shape != shape for a in arrays):
            raise ValueError('position, velocity and acceleration need one value per joint '
                             'and point')
        if times.shape != (shape[0],):
            raise ValueError(f'{times.size} point times for {shape[0]} points')
        for name, values in (('stamp', np.asarray(self.stamp)), ('times', times),
                             ('position', arrays[0]), ('velocity', arrays[1]),
                             ('acceleration', arrays[2])):
            if not np.isfinite(values).all():
                raise ValueError(f'{name} has NaN or infinite values')
        if (times[1:] <= times[:-1]).any():
            raise ValueError('point times are not strictly increasing')
        if times[0] < self.stamp - 1e-9:
            raise ValueError('a point is due before the stamp')
        for name, value in zip(('position', 'velocity', 'acceleration', 'times'),
                               (*arrays, times)):
            object.__setattr__(self, name, value)
        object.__setattr__(self, '_knots', times.tolist())  # bisect on floats: 1 kHz lookups

    @property
    def start(self) -> float:
        """Return when the first point is due (s)."""
        return float(self.times[0])

    def segment(self, t: float) -> int:
        """Return the index of the point whose segment holds t (s): the last one due, else 0."""
        return max(bisect_right(self._knots, t + 1e-9) - 1, 0)

    def desired(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the desired position, velocity, acceleration (n,) each at time t (s)."""
        i = self.segment(t)
        dt = t - self._knots[i]
        qdd = self.acceleration[i]
        return (self.position[i] + dt * self.velocity[i] + 0.5 * dt * dt * qdd,
                self.velocity[i] + dt * qdd, qdd)


def newest_due(commands, t: float) -> int | None:
    """Return the index of the newest of ``commands`` (in order accepted) due at t (s), or None."""
    for i in range(len(commands) - 1, -1, -1):  # newest first: usually one of the last two
        if commands[i].start <= t + 1e-9:
            return i
    return None


def followed(commands, t: float) -> JointCommand:
    """
    Return the command that drives the arm at t (s) among ``commands`` (in order accepted).

    The ``newest_due``, as the torque controller takes them over; before any
    is due, the oldest.
    """
    index = newest_due(commands, t)
    return commands[0 if index is None else index]


def integrate_followed(commands, position, velocity, t0: float, t1: float):
    """
    Return (q, qd) (n,) at t1 from (position, velocity) at t0 <= t1 (s) under ``commands``.

    commands: JointCommands in the order they were accepted; at every instant
    the ``followed`` one's acceleration is applied to the given start state,
    constant between knots.
    """
    knots = {t for c in commands for t in c.times if t0 < t < t1}
    edges = [t0, *sorted(knots), t1]
    q, qd = np.array(position, float), np.array(velocity, float)
    for a, b in zip(edges[:-1], edges[1:]):
        qdd = followed(commands, a).desired(a)[2]
        dt = b - a
        q, qd = q + dt * qd + 0.5 * dt * dt * qdd, qd + dt * qdd
    return q, qd


class BrakingReference:
    """
    Stop from (position, velocity) at ``stamp`` to rest, then hold that position.

    All joints decelerate uniformly and stop together, at the latest stop time
    of any joint braking at its own ``deceleration`` (n,) rad/s^2, so the arm
    keeps moving along its current joint-space direction and no joint
    decelerates faster than its own bound.
    """

    def __init__(self, stamp: float, position, velocity, deceleration):
        self.stamp = stamp
        self.start = np.array(position, float)
        self.velocity = np.array(velocity, float)
        self.duration = float(np.max(np.abs(self.velocity) / np.asarray(deceleration, float)))
        self.deceleration = (-self.velocity / self.duration if self.duration > 0
                             else np.zeros_like(self.velocity))
        self._at_rest = (self.start + self.duration * self.velocity
                         + 0.5 * self.duration * self.duration * self.deceleration,
                         self.velocity + self.duration * self.deceleration,
                         np.zeros_like(self.start))
        for array in self._at_rest:
            array.setflags(write=False)  # returned at every tick once at rest

    def stopped(self, t: float) -> bool:
        """Whether the brake has come to rest at time t (s)."""
        return t - self.stamp >= self.duration

    def desired(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the desired position, velocity, acceleration (n,) each at time t (s)."""
        if t - self.stamp >= self.duration:
            return self._at_rest
        dt = max(t - self.stamp, 0.0)
        return (self.start + dt * self.velocity + 0.5 * dt * dt * self.deceleration,
                self.velocity + dt * self.deceleration, self.deceleration)
