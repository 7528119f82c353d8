"""
``bag_recorder``: record topics into a rosbag2 bag (rosbags), as ``ros2 bag record``.

Each topic of the ``topics`` parameter is subscribed raw (the CDR bytes, never
deserialised) as soon as a publisher appears in the graph, so topics that
start after the recorder are recorded too. The subscription's QoS follows the
publishers (reliable / transient-local only if every publisher offers it), and
their offered QoS goes into the bag. Messages are stamped with their receive
time on the node's clock (``use_sim_time`` works). SIGINT or SIGTERM closes
the bag, complete. Every ``flush_period`` the messages received so far go to
the operating system, so a ``kill -9`` loses at most the last period (the bag
then needs ``python -m storm_ros.bag.repair``). An output folder that exists
already or cannot be created, or a disk that fills, ends the node with one
error line and exit code 1; what was written stays repairable.
"""

from dataclasses import dataclass
from datetime import datetime
from functools import partial
import importlib
import sys

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import (
    DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy)
from rosbags.interfaces import (
    Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime)
from storm_ros.bag.recorder import BagError, BagRecorder, STORAGES
from storm_ros.nodes.diagnostics import FaultReporter
from storm_ros.nodes.launch import run_node
from storm_ros.nodes.parameters import SettingsParameters
from storm_ros.settings import load_settings, setting

NODE_NAME = 'bag_recorder'
PARAMETER_FILE = 'config/bag_recorder.yaml'


@dataclass(frozen=True)
class BagRecorderSettings:
    """What to record and where (all fixed for the life of the bag)."""

    topics: list[str] = setting('topics to record', read_only=True)
    output: str = setting('bag folder; empty: bags/storm_<date>_<time> in the working '
                          'directory', read_only=True)
    storage: str = setting('storage plugin', choices=tuple(STORAGES), read_only=True)
    discovery_period: float = setting('period of the search for topics not yet recorded (s)',
                                      0.01, 60.0, read_only=True)
    queue_depth: int = setting('subscription queue depth', 1, 100000, read_only=True)
    flush_period: float = setting('longest time a received message waits in memory before '
                                  'it goes to the file, what a kill -9 loses (s)',
                                  0.01, 60.0, read_only=True)

    @classmethod
    def defaults(cls) -> 'BagRecorderSettings':
        """Read the defaults from config/bag_recorder.yaml."""
        return load_settings(cls, PARAMETER_FILE, NODE_NAME)


def _duration(duration) -> QosTime:
    return QosTime(*divmod(duration.nanoseconds, 1_000_000_000))


def bag_qos(profile: QoSProfile) -> Qos:
    """Convert a publisher's offered rclpy QoS into the rosbags record of it."""
    return Qos(history=QosHistory(int(profile.history)), depth=profile.depth,
               reliability=QosReliability(int(profile.reliability)),
               durability=QosDurability(int(profile.durability)),
               deadline=_duration(profile.deadline), lifespan=_duration(profile.lifespan),
               liveliness=QosLiveliness(int(profile.liveliness)),
               liveliness_lease_duration=_duration(profile.liveliness_lease_duration),
               avoid_ros_namespace_conventions=profile.avoid_ros_namespace_conventions)


def subscription_qos(offered: list[QoSProfile], depth: int) -> QoSProfile:
    """Return a QoS that matches every offered profile and keeps the most they allow."""
    reliable = all(p.reliability == ReliabilityPolicy.RELIABLE for p in offered)
    latched = all(p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in offered)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def message_class(msgtype: str):
    """Return the Python class of e.g. 'sensor_msgs/msg/JointState'."""
    package, kind, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)


def default_output() -> str:
    return datetime.now().strftime('bags/storm_%Y%m%d_%H%M%S')


class BagRecorderNode(Node):
    """Thin rclpy wrapper around one BagRecorder."""

    def __init__(self):
        super().__init__(NODE_NAME)
        self.settings = SettingsParameters(self, BagRecorderSettings.defaults()).current
        self.recorder = BagRecorder(self.settings.output or default_output(),
                                    self.settings.storage)
        self.reporter = FaultReporter(self)
        self._refused: set[str] = set()
        self._failure: BagError | None = None
        self.get_logger().info(f'recording to {self.recorder.path}')
        self._discover()
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(self.settings.discovery_period, self._discover, clock=steady)
        self.create_timer(self.settings.flush_period, self._flush, clock=steady)

    def _discover(self) -> None:
        """Subscribe to every requested topic that has publishers now (the bag still open)."""
        for topic in self.settings.topics:
            if not self.recorder.is_open:
                return
            if self.recorder.recording(topic) or topic in self._refused:
                continue
            publishers = self.get_publishers_info_by_topic(topic)
            if not publishers:
                continue
            types = sorted({info.topic_type for info in publishers})
            try:
                if len(types) > 1:
                    raise BagError(f'{topic} is published with several types {types}')
                offered = [info.qos_profile for info in publishers]
                self.recorder.add_topic(topic, types[0], [bag_qos(p) for p in offered])
                self.create_subscription(
                    message_class(types[0]), topic, partial(self._on_message, topic),
                    subscription_qos(offered, self.settings.queue_depth), raw=True)
            except (BagError, ImportError, AttributeError) as exc:
                if not self.recorder.is_open:  # the disk failed
                    self._stop(exc)
                    return
                self._refused.add(topic)
                self.reporter.fault('topic', f'not recording {topic}: {exc}')
                continue
            self.get_logger().info(f'recording {topic} ({types[0]})')

    def _on_message(self, topic: str, data: bytes) -> None:
        if self._record(self.recorder.write, topic, self.get_clock().now().nanoseconds, data):
            self.reporter.count(topic)

    def _flush(self) -> None:
        self._record(self.recorder.flush)

    def _record(self, call, *args) -> bool:
        """
        Call a recorder method unless the bag failed; return whether it succeeded.

        A BagError (the disk failed) ends the spin.
        """
        if not self.recorder.is_open:
            return False
        try:
            call(*args)
        except BagError as exc:
            self._stop(exc)
            return False
        return True

    def _stop(self, failure: BagError) -> None:
        """End the spin after the disk failed; ``close`` raises the failure for main."""
        self._failure = failure
        self.context.try_shutdown()

    def close(self) -> None:
        """Close the bag (metadata written: complete and readable); raise a write failure."""
        if self._failure is not None:
            raise self._failure
        self.recorder.close()
        total = sum(self.recorder.counts.values())
        self.get_logger().info(f'bag {self.recorder.path} closed: {total} messages on '
                               f'{len(self.recorder.counts)} topics')


def main(args=None) -> None:
    """Run the bag_recorder node until SIGINT/SIGTERM; exit 1 if the bag cannot be written."""
    try:
        run_node(BagRecorderNode, args)
    except BagError as exc:
        print(f'[bag_recorder] error: {exc}', file=sys.stderr)
        raise SystemExit(1) from None


if __name__ == '__main__':
    main()
