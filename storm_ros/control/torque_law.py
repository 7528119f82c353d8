"""
The 1 kHz joint torque law of the paper (Eq 8) behind a command watchdog.

tau = M(q) qdd_d + C(q, qd) qd + g(q) + Kp (q_d - q) + Kd (qd_d - qd), then
limited to the torque rate (effort_rate, Nm/s) and the torque (effort, Nm) of
the joint limits. The desired (q_d, qd_d, qdd_d) come from the held planner
trajectory, sampled by time (as ros2_control's joint_trajectory_controller
does), or from a brake:

- tracking: a valid trajectory is held and sampled at the current time; a
  newer one takes over at its first point (at once if that is due already;
  accepted ones wait in ``pending`` until then, so a planner that stamps its
  plans for later still drives the arm);
- braking: the time ran past the held trajectory's usable end (its stamp +
  ``trajectory_timeout``), or an invalid command arrived: decelerate from the
  current desired state to rest within ``brake_deceleration`` x the
  acceleration limits;
- holding: at rest after braking, after a reset or before the first command.

The next valid trajectory resumes tracking. ``on_transition(state, message)``
is called once per change of state or of the kind of cause (timeout, invalid
command, reset), never per tick.
"""

from dataclasses import dataclass

import numpy as np
from storm_ros.control.reference import BrakingReference, JointCommand, newest_due
from storm_ros.robot.model import JointLimits
from storm_ros.settings import setting

TRACKING, BRAKING, HOLDING = 'tracking', 'braking', 'holding'
ACCEPTED, STALE, REJECTED = 'accepted', 'stale', 'rejected'
TIME_TOLERANCE = 1e-9
"""Slack (s) of time comparisons, so whole-millisecond times compare exactly."""


@dataclass(frozen=True)
class ControllerSettings:
    """Gains of the torque law (Eq 8) and the watchdog."""

    kp: list[float] = setting('position gains Kp per joint (Nm/rad)', 0.0, 10000.0)
    kd: list[float] = setting('velocity gains Kd per joint (Nm s/rad)', 0.0, 1000.0)
    trajectory_timeout: float = setting('brake when the time is this far past the stamp of the '
                                        'held trajectory, its usable end (s)', 0.001, 10.0)
    brake_deceleration: float = setting('deceleration of the brake as a fraction of the joint '
                                        'acceleration limits', 0.01, 1.0)

    def check(self) -> None:
        """Raise ValueError for inconsistent values."""
        if len(self.kp) != len(self.kd):
            raise ValueError('kp and kd need the same number of values')


class TorqueController:
    """Eq 8 with torque and torque-rate saturation, fed by the command watchdog."""

    def __init__(self, limits: JointLimits, settings: ControllerSettings, timestep: float,
                 on_transition=None):
        self.limits = limits
        self.timestep = timestep
        self.on_transition = on_transition
        self.configure(settings)
        self.reset(0.0, (limits.lower + limits.upper) / 2, np.zeros(len(limits.lower)))

    def configure(self, settings: ControllerSettings) -> None:
        """Apply new gains and watchdog settings (ValueError for a wrong joint count)."""
        if len(settings.kp) != len(self.limits.lower):
            raise ValueError(f'kp and kd need {len(self.limits.lower)} values')
        self.settings = settings
        self._kp, self._kd = np.array(settings.kp), np.array(settings.kd)
        self._effort_step = self.limits.effort_rate * self.timestep
        self._lowest_effort = -self.limits.effort

    def reset(self, time: float, position, torque) -> None:
        """Hold position (n,) rad from time (s) on; torque (n,) Nm is the one applied now."""
        self.state, self.cause, self._kind = HOLDING, 'reset', 'reset'
        self.command: JointCommand | None = None
        self.pending: list[JointCommand] = []  # accepted, first point not yet due, oldest first
        self.reference = BrakingReference(time, position, np.zeros(len(position)), 1.0)
        self.torque = np.clip(torque, -self.limits.effort, self.limits.effort)
        self.stale_before = time

    def limit_violation(self, command: JointCommand) -> str | None:
        """Return why a point due before the command's usable end leaves the limits, or None."""
        limits = self.limits
        usable = command.times <= self.usable_end(command) + TIME_TOLERANCE
        usable[0] = True
        position, velocity = command.position[usable], command.velocity[usable]
        if not np.all(limits.within_position(position)):
            return 'positions outside the joint limits'
        if np.any(np.abs(velocity) > limits.velocity):
            return 'velocities above the joint velocity limits'
        if np.any(np.abs(command.acceleration[usable]) > limits.acceleration):
            return 'accelerations above the joint acceleration limits'
        return None

    def usable_end(self, command: JointCommand) -> float:
        """Return the time (s) after which the command no longer drives the arm."""
        return command.stamp + self.settings.trajectory_timeout

    def submit(self, time: float, command: JointCommand) -> str:
        """
        Take a command received at time (s); return ACCEPTED, STALE or REJECTED.

        Commands stamped before the newest held one or before the last reset,
        or past their usable end at time, are stale and ignored; one with a
        usable point outside the joint limits is rejected (see ``reject``).
        Else it takes over at its first point: now if that is due, otherwise
        when it is (``pending`` until then).
        """
        newest = self.pending[-1] if self.pending else self.command
        if (command.stamp < self.stale_before - TIME_TOLERANCE
                or (newest is not None and command.stamp < newest.stamp)
                or self._expired(time, command)):
            return STALE
        violation = self.limit_violation(command)
        if violation is not None:
            self.reject(time, violation)
            return REJECTED
        self.pending.append(command)
        self._take_over(time)
        return ACCEPTED

    def reject(self, time: float, reason: str) -> None:
        """Brake because an invalid command arrived at time (s); drop the held commands."""
        self._brake(time, 'invalid', f'invalid command: {reason}')
        self.command, self.pending = None, []

    def desired(self, time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the desired position, velocity, acceleration (n,) at time (s), watchdog first."""
        self._take_over(time)
        if self.state == TRACKING and self._expired(time, self.command):
            self._brake(time, 'timeout', f'trajectory timeout: none newer for '
                        f'{self.settings.trajectory_timeout:.3f} s')
        if self.state == BRAKING and self.reference.stopped(time):
            self.state = HOLDING
            self._notify('at rest')
        source = self.command if self.state == TRACKING else self.reference
        return source.desired(time)

    def compute(self, time: float, position, velocity, mass_matrix, bias) -> np.ndarray:
        """
        Return the saturated torque (n,) Nm for the state at time (s).

        position (n,) rad, velocity (n,) rad/s, mass_matrix (n, n) kg m^2 and
        bias (n,) Nm (Coriolis, centrifugal and gravity) of that state.
        """
        q_d, qd_d, qdd_d = self.desired(time)
        tau = (mass_matrix @ qdd_d + bias + self._kp * (q_d - position)
               + self._kd * (qd_d - velocity))
        # |self.torque| <= effort: the two ranges overlap
        lower = np.maximum(self.torque - self._effort_step, self._lowest_effort)
        upper = np.minimum(self.torque + self._effort_step, self.limits.effort)
        tau = np.minimum(np.maximum(tau, lower), upper)
        self.torque = tau
        return tau

    def _expired(self, time: float, command: JointCommand) -> bool:
        return time > self.usable_end(command) + TIME_TOLERANCE

    def _take_over(self, time: float) -> None:
        """Hold the newest pending command whose first point is due; drop the older ones."""
        index = newest_due(self.pending, time)
        if index is None:
            return
        command = self.pending[index]
        del self.pending[:index + 1]
        if self._expired(time, command):
            return
        self.command = command
        if self.state != TRACKING:
            self._transition(TRACKING, 'command', f'command stamped {command.stamp:.3f} s')

    def _brake(self, time: float, kind: str, cause: str) -> None:
        if self.state == TRACKING:
            q_d, qd_d, _ = self.command.desired(time)
            self.reference = BrakingReference(
                time, q_d, qd_d, self.settings.brake_deceleration * self.limits.acceleration)
            self._transition(BRAKING, kind, cause)
        elif kind != self._kind:
            self._transition(self.state, kind, cause)

    def _transition(self, state: str, kind: str, cause: str) -> None:
        self.state, self._kind, self.cause = state, kind, cause
        self._notify(cause)

    def _notify(self, message: str) -> None:
        if self.on_transition is not None:
            self.on_transition(self.state, message)
