"""
Kinematic closed loop (no ROS, no MuJoCo): plan, apply the command, integrate, repeat.

The robot tracks every command perfectly: over one control period it moves
with the commanded acceleration from the commanded state, as an ideal torque
controller would (q += qd dt + qdd dt^2 / 2, qd += qdd dt).
"""

from dataclasses import dataclass, field

import numpy as np
from storm_ros.mpc.mppi_controller import MPPIController, RobotState


@dataclass
class Trace:
    """Recorded closed loop: times (T,) s, q/qd/qdd (T, n), EE position (T, 3), quat (T, 4)."""

    time: list = field(default_factory=list)
    q: list = field(default_factory=list)
    qd: list = field(default_factory=list)
    qdd: list = field(default_factory=list)
    ee_position: list = field(default_factory=list)
    ee_quaternion: list = field(default_factory=list)
    plans: list = field(default_factory=list)

    def arrays(self) -> dict:
        """Return every recorded series as a numpy array."""
        return {name: np.asarray(getattr(self, name)) for name in
                ('time', 'q', 'qd', 'qdd', 'ee_position', 'ee_quaternion')}


class KinematicHarness:
    """Closed loop of an MPPIController around an ideal double-integrator arm."""

    def __init__(self, controller: MPPIController, q0, keep_plans: bool = False):
        self.controller = controller
        n = controller.robot.dof
        self.state = RobotState(np.asarray(q0, float), np.zeros(n), np.zeros(n))
        self.time = 0.0
        self.keep_plans = keep_plans

    def run(self, duration: float, trace: Trace | None = None, stop_when=None) -> Trace:
        """
        Run for ``duration`` s of simulated time.

        ``stop_when(position, quaternion, state)`` may end the run early.
        """
        trace = trace or Trace()
        period = self.controller.settings.control_period
        end = self.time + duration - 1e-9
        while self.time < end:
            plan = self.controller.step(self.state, self.time)
            qdd = plan.qdd
            q = plan.q + plan.qd * period + 0.5 * qdd * period ** 2
            qd = plan.qd + qdd * period
            self.time += period
            self.state = RobotState(q, qd, qdd)
            position, quaternion = self.controller.robot.ee_pose(q)
            for name, value in (('time', self.time), ('q', q), ('qd', qd), ('qdd', qdd),
                                ('ee_position', position), ('ee_quaternion', quaternion)):
                getattr(trace, name).append(value)
            if self.keep_plans:
                trace.plans.append(plan)
            if stop_when is not None and stop_when(position, quaternion, self.state):
                break
        return trace
