"""
Ball position and velocity from noisy position measurements (30 Hz blob tracker).

A constant-velocity Kalman filter, the same on each axis (so one 2 x 2
covariance serves all three): state per axis [p, v], prediction over dt
with F = [[1, dt], [0, 1]] and white-noise acceleration of standard deviation
sigma_a, Q = sigma_a^2 [[dt^4/4, dt^3/2], [dt^3/2, dt^2]]; measurement of p with
noise sigma_m. Positions (3,) m and velocities (3,) m/s in whatever frame
the measurements use (the planner: panda_link0); stamps in seconds.

A measurement farther than ``gate`` from the prediction (the ball was put
somewhere else, or the tracker lost it) restarts the track there at rest.
"""

import numpy as np

INITIAL_VELOCITY_STD = 0.5
"""Velocity uncertainty (m/s) of a new track: a ball put down by hand is about at rest."""


class BallTracker:
    """Constant-velocity Kalman filter of one ball."""

    def __init__(self, measurement_noise: float, acceleration_noise: float, gate: float):
        """Use sigma_m (m), sigma_a (m/s^2) and a restart gate (m), all > 0."""
        if not (measurement_noise > 0 and acceleration_noise > 0 and gate > 0):
            raise ValueError('ball tracker noises and gate must be > 0')
        self.measurement_noise = measurement_noise
        self.acceleration_noise = acceleration_noise
        self.gate = gate
        self.reset()

    def reset(self) -> None:
        """Forget the track."""
        self.stamp = None
        self._state = np.zeros((2, 3))
        self._covariance = np.zeros((2, 2))

    @property
    def position(self) -> np.ndarray:
        """Return where the ball is estimated to be at ``stamp``: (3,) m."""
        return self._state[0].copy()

    @property
    def velocity(self) -> np.ndarray:
        """Return the ball's estimated speed and direction at ``stamp``: (3,) m/s."""
        return self._state[1].copy()

    def update(self, stamp: float, position) -> bool:
        """
        Fold in a measured position (3,) m at ``stamp`` (s); return True if the track restarted.

        Raises ValueError (the estimate stays) for non-finite values or a stamp
        not after the previous one.
        """
        position = np.asarray(position, float)
        if position.shape != (3,) or not np.all(np.isfinite(position)) or not np.isfinite(
                stamp):
            raise ValueError(f'ball position {position.tolist()} at {stamp} is not 3 finite '
                             'values')
        if self.stamp is not None and stamp <= self.stamp:
            raise ValueError(f'ball position stamped {stamp:.3f} s, not after the previous '
                             f'{self.stamp:.3f} s')
        if self.stamp is None:
            self._start(stamp, position)
            return True
        dt = stamp - self.stamp
        transition = np.array([[1.0, dt], [0.0, 1.0]])
        noise = self.acceleration_noise ** 2 * np.array([[dt ** 4 / 4, dt ** 3 / 2],
                                                         [dt ** 3 / 2, dt ** 2]])
        state = transition @ self._state
        covariance = transition @ self._covariance @ transition.T + noise
        innovation = position - state[0]
        if np.linalg.norm(innovation) > self.gate:
            self._start(stamp, position)
            return True
        gain = covariance[:, 0] / (covariance[0, 0] + self.measurement_noise ** 2)
        self._state = state + gain[:, None] * innovation[None]
        self._covariance = covariance - np.outer(gain, covariance[0])
        self.stamp = stamp
        return False

    def _start(self, stamp: float, position: np.ndarray) -> None:
        self.stamp = stamp
        self._state = np.stack([position, np.zeros(3)])
        self._covariance = np.diag([self.measurement_noise ** 2, INITIAL_VELOCITY_STD ** 2])
