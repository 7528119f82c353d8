"""
``joint_state_filter``: /joint_states -> predictive EMA filter -> /storm/joint_states_filtered.

One output per accepted input, published from the input callback (no batching,
so the lockstep simulator never waits on it), with the input's header stamp and
the joints in the model's order. Point 0 of the latest /storm/command gives
the acceleration of the prediction. Rejected input (missing or unknown joints,
NaN, non-increasing stamps, bad commands) costs one log line per kind per
second and shows in /diagnostics; the estimate stays as it was. A message
with exactly the last accepted stamp is the lockstep simulator re-sending a
tick's state (its first may have gone out before every subscriber matched):
the last output goes out again.
"""

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from storm_ros.estimation.joint_state_filter import (
    JointStateFilterSettings, PredictiveEmaFilter, StampError)
from storm_ros.nodes.diagnostics import FaultReporter
from storm_ros.nodes.launch import run_node
from storm_ros.nodes.messages import joint_state_arrays, make_joint_state, stamp_to_seconds
from storm_ros.nodes.parameters import SettingsParameters
from storm_ros.nodes.qos import RELIABLE, SENSOR
from storm_ros.robot.model import RobotModel
from trajectory_msgs.msg import JointTrajectory


def command_acceleration(msg: JointTrajectory, names: list[str]) -> np.ndarray:
    """Return point 0's accelerations (n,) rad/s^2 in ``names`` order; ValueError if unusable."""
    if sorted(msg.joint_names) != sorted(names) or len(set(msg.joint_names)) != len(names):
        raise ValueError(f'command joints {list(msg.joint_names)} are not {names}')
    if not msg.points:
        raise ValueError('command has no points')
    values = np.asarray(msg.points[0].accelerations, dtype=float)
    if values.shape != (len(names),):
        raise ValueError(f'command point 0 has {values.size} accelerations for {len(names)} '
                         'joints')
    if not np.all(np.isfinite(values)):
        raise ValueError('command point 0 has NaN or infinite accelerations')
    index = {name: i for i, name in enumerate(msg.joint_names)}
    return values[[index[name] for name in names]]


class JointStateFilterNode(Node):
    """Thin rclpy wrapper around one PredictiveEmaFilter."""

    def __init__(self):
        super().__init__('joint_state_filter')
        self.names = RobotModel.load().joint_names
        self.parameters = SettingsParameters(self, JointStateFilterSettings.defaults(),
                                             on_change=self._on_settings)
        self.filter = PredictiveEmaFilter(self.parameters.current, len(self.names))
        self.reporter = FaultReporter(self)
        self._last_output = None
        self.publisher = self.create_publisher(JointState, '/storm/joint_states_filtered', SENSOR)
        self.create_subscription(JointState, '/joint_states', self._on_joint_state, SENSOR)
        self.create_subscription(JointTrajectory, '/storm/command', self._on_command, RELIABLE)

    def _on_settings(self, settings: JointStateFilterSettings) -> None:
        self.filter.settings = settings

    def _on_joint_state(self, msg: JointState) -> None:
        self.reporter.count('received')
        if self._last_output is not None and msg.header.stamp == self._last_output.header.stamp:
            self.publisher.publish(self._last_output)
            self.reporter.count('repeated')
            return
        try:
            position, velocity, effort = joint_state_arrays(msg, self.names)
            if velocity is None:
                raise ValueError('no velocities')
        except ValueError as exc:
            names_ok = sorted(msg.name) == sorted(self.names)
            self.reporter.fault('joint values' if names_ok else 'joint names', str(exc))
            return
        try:
            state = self.filter.update(stamp_to_seconds(msg.header.stamp), position, velocity)
        except StampError as exc:
            self.reporter.fault('stamp', str(exc))
            return
        if state.reset:
            self.reporter.fault(
                'reset', f'measured position {state.innovation:.3f} rad from the prediction '
                f'(> {self.filter.settings.reset_threshold} rad): filter reset to the '
                'measurement', rejected=False)
        self._last_output = make_joint_state(self.names, msg.header.stamp, state.position,
                                             state.velocity, effort)
        self.publisher.publish(self._last_output)
        self.reporter.count('published')

    def _on_command(self, msg: JointTrajectory) -> None:
        try:
            acceleration = command_acceleration(msg, self.names)
        except ValueError as exc:
            self.reporter.fault('command', str(exc))
            return
        self.filter.set_command(stamp_to_seconds(msg.header.stamp), acceleration)


def main(args=None) -> None:
    """Run the joint_state_filter node until shutdown."""
    run_node(JointStateFilterNode, args)


if __name__ == '__main__':
    main()
