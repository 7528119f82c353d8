"""
Joint-space references of the torque controller: a planner command and a brake.

Both give the desired (q, qd, qdd), each (n,) in rad, rad/s, rad/s^2, at a time
t (s, the simulation/ROS time base of the command stamps).
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class JointCommand:
    """
    Desired joint state at ``stamp`` (s): position, velocity, acceleration (n,) each.

    Held constant in acceleration from its stamp on (paper section 2.1): the
    desired state at t is q0 + qd0 dt + qdd0 dt^2 / 2, qd0 + qdd0 dt, qdd0 with
    dt = t - stamp.
    """

    stamp: float
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray

    def __post_init__(self):
        """Raise ValueError for non-finite values or arrays of different shapes."""
        shape = np.shape(self.position)
        if len(shape) != 1 or any(np.shape(v) != shape
                                  for v in (self.velocity, self.acceleration)):
            raise ValueError('position, velocity and acceleration need one value per joint')
        for name in ('stamp', 'position', 'velocity', 'acceleration'):
            if not np.all(np.isfinite(getattr(self, name))):
                raise ValueError(f'{name} has NaN or infinite values')

    def desired(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the desired position, velocity, acceleration (n,) each at time t (s)."""
        dt = t - self.stamp
        return (self.position + dt * self.velocity + 0.5 * dt * dt * self.acceleration,
                self.velocity + dt * self.acceleration, self.acceleration)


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

    def stopped(self, t: float) -> bool:
        """Whether the brake has come to rest at time t (s)."""
        return t - self.stamp >= self.duration

    def desired(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the desired position, velocity, acceleration (n,) each at time t (s)."""
        dt = min(max(t - self.stamp, 0.0), self.duration)
        acceleration = (self.deceleration if t - self.stamp < self.duration
                        else np.zeros_like(self.start))
        return (self.start + dt * self.velocity + 0.5 * dt * dt * self.deceleration,
                self.velocity + dt * self.deceleration, acceleration)
