"""
Predictive EMA filter of the measured joint state (paper section 2.2).

Between two measurements the filtered state is predicted with the acceleration
of the latest command (point 0 of ``/storm/command``): constant acceleration
over the time since the last update. The measurement is then blended in with
an exponential moving average, one coefficient for positions and one for
velocities. With no command yet, or a stale one, the prediction is the last
estimate (a plain EMA). All arrays are (n,) in the model's joint order; rad,
rad/s, rad/s^2; stamps in seconds.
"""

from dataclasses import dataclass

import numpy as np
from storm_ros.settings import load_settings, setting

FILTER_FILE = 'config/joint_state_filter.yaml'
FILTER_NODE = 'joint_state_filter'


@dataclass(frozen=True)
class JointStateFilterSettings:
    """Coefficients and limits of the predictive EMA filter."""

    position_coefficient: float = setting(
        'EMA weight of a new position measurement (1: no filtering)', 0.001, 1.0)
    velocity_coefficient: float = setting(
        'EMA weight of a new velocity measurement (1: no filtering)', 0.001, 1.0)
    reset_threshold: float = setting(
        'largest |measured - predicted| position of any joint before the filter resets '
        'to the measurement (rad)', 0.001, 10.0)
    command_timeout: float = setting(
        'a command older than this (against the measurement stamp) no longer drives the '
        'prediction (s)', 0.0, 10.0)
    publish_period: float = setting(
        'publish the first filtered state of each period of stamp time (s; 0: every one)',
        0.0, 1.0)
    lockstep_wait: float = setting(
        'lockstep simulator: filter the states after a published one only once the command '
        'planned from it is in, waiting at most this long (s of wall time; 0: never wait)',
        0.0, 60.0)
    pause_between_ticks: bool = setting(
        'after publishing a state (publish_period > 0, lockstep_wait 0), pause until 2 ms '
        'before the next is due and fold the states between in one burst (less CPU); false: '
        'each state as it arrives')

    @classmethod
    def defaults(cls) -> 'JointStateFilterSettings':
        """Read the package's parameter file (config/joint_state_filter.yaml)."""
        return load_settings(cls, FILTER_FILE, FILTER_NODE)


class StampError(ValueError):
    """A measurement that is not newer than the previous one."""


@dataclass(frozen=True)
class FilteredState:
    """
    One filter output: position (n,) rad and velocity (n,) rad/s at ``stamp`` (s).

    innovation: largest |measured - predicted| position over the joints (rad);
    predicted: a command drove the prediction; reset: the innovation exceeded
    the reset threshold and the measurement replaced the estimate.
    """

    stamp: float
    position: np.ndarray
    velocity: np.ndarray
    innovation: float
    predicted: bool
    reset: bool


def _vector(values, size: int, what: str) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.shape != (size,):
        raise ValueError(f'{what} needs shape ({size},), got {array.shape}')
    if not np.isfinite(array).all():
        raise ValueError(f'{what} has NaN or infinite values')
    return array


class PredictiveEmaFilter:
    """Joint-state filter of an n-joint arm: predict with the commanded acceleration, then EMA."""

    def __init__(self, settings: JointStateFilterSettings, dof: int):
        self.settings = settings
        self.dof = dof
        self._stamp: float | None = None
        self._position = np.zeros(dof)
        self._velocity = np.zeros(dof)
        self._command_stamp: float | None = None
        self._acceleration = np.zeros(dof)

    @property
    def stamp(self) -> float | None:
        """Stamp (s) of the last accepted measurement; None before the first."""
        return self._stamp

    def set_command(self, stamp: float, acceleration) -> None:
        """Take the commanded acceleration (n,) rad/s^2 that holds from ``stamp`` (s) on."""
        self._acceleration = _vector(acceleration, self.dof, 'commanded acceleration')
        self._command_stamp = float(stamp)

    def clear(self) -> None:
        """Forget the estimate and the command; the next measurement starts afresh."""
        self._stamp = None
        self._command_stamp = None

    def _commanded_acceleration(self, stamp: float) -> np.ndarray | None:
        if self._command_stamp is None:
            return None
        if stamp - self._command_stamp > self.settings.command_timeout:
            return None
        return self._acceleration

    def update(self, stamp: float, position, velocity) -> FilteredState:
        """
        Fold in one measurement: position (n,) rad, velocity (n,) rad/s at ``stamp`` (s).

        Raises StampError if ``stamp`` is not after the last accepted one and
        ValueError for wrong shapes or non-finite values; the estimate is then
        unchanged.
        """
        position = _vector(position, self.dof, 'position')
        velocity = _vector(velocity, self.dof, 'velocity')
        stamp = float(stamp)
        if self._stamp is None:
            return self._accept(stamp, position, velocity, 0.0, predicted=False, reset=False)
        if not stamp > self._stamp:
            raise StampError(f'stamp {stamp:.9f} s is not after the previous {self._stamp:.9f} s')
        dt = stamp - self._stamp
        acceleration = self._commanded_acceleration(stamp)
        if acceleration is None:
            predicted_position, predicted_velocity = self._position, self._velocity
        else:
            predicted_position = self._position + dt * (self._velocity + 0.5 * dt * acceleration)
            predicted_velocity = self._velocity + dt * acceleration
        innovation = float(np.abs(position - predicted_position).max())
        predicted = acceleration is not None
        if innovation > self.settings.reset_threshold:
            return self._accept(stamp, position, velocity, innovation, predicted, reset=True)
        a_q = self.settings.position_coefficient
        a_qd = self.settings.velocity_coefficient
        return self._accept(stamp, predicted_position + a_q * (position - predicted_position),
                            predicted_velocity + a_qd * (velocity - predicted_velocity),
                            innovation, predicted, reset=False)

    def _accept(self, stamp, position, velocity, innovation, predicted, reset) -> FilteredState:
        self._stamp, self._position, self._velocity = stamp, position, velocity
        return FilteredState(stamp, position.copy(), velocity.copy(), innovation, predicted,
                             reset)
