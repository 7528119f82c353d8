"""
``joint_state_filter``: /joint_states -> predictive EMA filter -> /storm/joint_states_filtered.

Every input updates the filter; the first accepted input of each
``publish_period`` (s of stamp time, aligned with the control ticks) is
published from the input callback (so the lockstep simulator never waits on
it), with the input's header stamp and the joints in the model's order: the
planner and the point-cloud filter read 100 Hz, not the 1 kHz stream. The
latest /storm/command trajectory, sampled at the previous measurement's
stamp, gives the acceleration of the prediction. Rejected input (missing or
unknown joints, NaN, non-increasing stamps, bad commands) costs one log line
per kind per second and shows in /diagnostics; the estimate stays as it was. A message
with exactly the last accepted stamp is the lockstep simulator re-sending a
tick's state (its first may have gone out before every subscriber matched):
the last output goes out again. With ``lockstep_wait`` (the lockstep cell)
the states after a published one wait for the command planned from it
(storm_ros.estimation.lockstep_order). When the clock goes back (the simulator
restarted) the filter forgets its estimate and command and starts afresh.
Silence on either input is reported in /diagnostics. With
``pause_between_ticks`` (real time) the node filters what is queued after
each published state, then sleeps until shortly before the next is due
(storm_ros.estimation.tick_pause); the states meanwhile wait in the
subscription's queue and are filtered in one burst.
"""

import time

from rclpy.node import Node
from sensor_msgs.msg import JointState
from storm_ros import status_keys, topics
from storm_ros.estimation.lockstep_order import LockstepOrder
from storm_ros.estimation.predictive_ema import (
    JointStateFilterSettings, PredictiveEmaFilter, StampError)
from storm_ros.estimation.tick_pause import TickPause
from storm_ros.nodes.cdr import JointStateDecoder, JointStateEncoder
from storm_ros.nodes.clock_reset import on_clock_reset
from storm_ros.nodes.diagnostics import FaultReporter
from storm_ros.nodes.launch import run_node
from storm_ros.nodes.messages import joint_state_arrays, trajectory_to_command
from storm_ros.nodes.parameters import SettingsParameters
from storm_ros.nodes.qos import RELIABLE, SENSOR, SENSOR_QUEUE
from storm_ros.robot.model import RobotModel
from storm_ros.sim.pacing import Periodic
from trajectory_msgs.msg import JointTrajectory


class JointStateFilterNode(Node):
    """Thin rclpy wrapper around one PredictiveEmaFilter."""

    def __init__(self):
        super().__init__('joint_state_filter')
        self.names = RobotModel.load().joint_names
        self.parameters = SettingsParameters(self, JointStateFilterSettings.defaults(),
                                             on_change=self._on_settings)
        self.filter = PredictiveEmaFilter(self.parameters.current, len(self.names))
        self.reporter = FaultReporter(self)
        self._decode_state = JointStateDecoder()
        self._encode_state = JointStateEncoder(self.names)
        self._order = LockstepOrder(self.parameters.current.lockstep_wait)
        self._pause = TickPause()
        self._forget()
        self._clock_reset = on_clock_reset(self, lambda *_: self._forget())
        self.publisher = self.create_publisher(JointState, topics.FILTERED_JOINT_STATES, SENSOR)
        self._states = self.create_subscription(JointState, topics.JOINT_STATES,
                                                self._on_joint_state, SENSOR_QUEUE, raw=True)
        self.create_subscription(JointTrajectory, topics.COMMAND, self._on_command, RELIABLE,
                                 raw=True)

    def _forget(self) -> None:
        self.filter.clear()
        self._last_output = None  # (header stamp, CDR bytes) of the last published state
        self._command = None
        self._acceleration_from = (None, 0)  # (command, segment) the filter predicts with
        self._publish_due = Periodic()
        self._order.clear()

    def _on_settings(self, settings: JointStateFilterSettings) -> None:
        self.filter.settings = settings
        self._order.timeout = settings.lockstep_wait

    def _on_joint_state(self, data: bytes) -> None:
        self.reporter.count('received')
        self.reporter.heard(topics.JOINT_STATES)
        try:
            msg = self._decode_state(data)
        except ValueError as exc:
            self.reporter.fault('joint state bytes', str(exc))
            return
        if self._last_output is not None and msg.header_stamp == self._last_output[0]:
            self.publisher.publish(self._last_output[1])
            self.reporter.count('repeated')
            return
        if self._order.arrive(msg):
            self.reporter.count('waited for their command')
        self._filter_ready()

    def _filter_ready(self) -> None:
        """Filter the states that lockstep order lets through."""
        while (msg := self._order.next_state()) is not None:
            self._filter(msg)

    def _filter(self, msg) -> None:
        try:
            position, velocity, effort = joint_state_arrays(msg, self.names)
            if velocity is None:
                raise ValueError('no velocities')
        except ValueError as exc:
            names_ok = sorted(msg.name) == sorted(self.names)
            self.reporter.fault('joint values' if names_ok else 'joint names', str(exc))
            return
        stamp = msg.stamp
        command = self._command
        if command is not None and self.filter.stamp is not None:
            segment = command.segment(self.filter.stamp)
            used_command, used_segment = self._acceleration_from
            if used_command is not command or used_segment != segment:
                self.filter.set_command(command.stamp, command.acceleration[segment])
                self._acceleration_from = (command, segment)
        try:
            state = self.filter.update(stamp, position, velocity)
        except StampError as exc:
            self.reporter.fault('stamp', str(exc))
            return
        if state.reset:
            self.reporter.fault(
                'reset', f'measured position {state.innovation:.3f} rad from the prediction '
                f'(> {self.filter.settings.reset_threshold} rad): filter reset to the '
                'measurement', rejected=False)
        period = self.filter.settings.publish_period
        if period > 0 and not self._publish_due.due(stamp, period):
            return
        self._last_output = (msg.header_stamp, self._encode_state(
            msg.header_stamp, state.position, state.velocity, () if effort is None else effort))
        self.publisher.publish(self._last_output[1])
        self._order.published(stamp)
        self.reporter.count(status_keys.PUBLISHED)
        settings = self.filter.settings
        if settings.pause_between_ticks and settings.lockstep_wait == 0:
            self._pause.published(time.monotonic(), period)

    def idle_time(self) -> float:
        """
        Return how long (s) the spin loop may sleep now (launch.run_node asks).

        Before a pause the states already queued are filtered: were they left
        for after it, a late wake-up would leave the filter behind for good.
        """
        if self._pause.remaining(time.monotonic()) > 0:
            states = self._states
            with states.handle:
                while (taken := states.handle.take_message(states.msg_type, states.raw)):
                    self._on_joint_state(taken[0])
        return self._pause.remaining(time.monotonic())

    def _on_command(self, data: bytes) -> None:
        self.reporter.heard(topics.COMMAND)
        try:
            self._command = trajectory_to_command(data, self.names)
        except ValueError as exc:
            self.reporter.fault('command', str(exc))
            return
        self._order.command(self._command.stamp)
        self._filter_ready()


def main(args=None) -> None:
    """Run the joint_state_filter node until shutdown."""
    run_node(JointStateFilterNode, args)


if __name__ == '__main__':
    main()
