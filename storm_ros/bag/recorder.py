"""
Write serialized ROS 2 messages into a rosbag2 bag with the ``rosbags`` library.

The core of the bag_recorder node (no rclpy). Messages arrive as the CDR
bytes the middleware delivered and go to the storage as they are: nothing is
deserialised. Bags are version 9, MCAP by default (what ``ros2 bag record``
writes in Jazzy) or sqlite3. Message definitions and type hashes come from
rosbags' Jazzy type store; an existing bag folder is never overwritten.
"""

from pathlib import Path

from rosbags.interfaces import Qos
from rosbags.rosbag2 import StoragePlugin, Writer, WriterError
from rosbags.typesys import get_typestore, Stores

BAG_VERSION = 9
STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}


class BagError(RuntimeError):
    """The bag cannot be created, or a topic cannot be recorded."""


class BagRecorder:
    """
    One open bag; ``add_topic`` once per topic, then ``write`` as messages arrive.

    ``counts`` maps each topic to the number of messages written.
    """

    def __init__(self, path: str | Path, storage: str = 'mcap'):
        if storage not in STORAGES:
            raise BagError(f'storage must be one of {sorted(STORAGES)}, got {storage!r}')
        self.path = Path(path)
        self.typestore = get_typestore(Stores.ROS2_JAZZY)
        try:
            self._writer = Writer(self.path, version=BAG_VERSION,
                                  storage_plugin=STORAGES[storage])
            self._writer.open()
        except WriterError as exc:
            raise BagError(f'cannot create bag {self.path}: {exc}') from exc
        self._connections = {}
        self.counts: dict[str, int] = {}

    def add_topic(self, topic: str, msgtype: str, offered_qos: list[Qos]) -> None:
        """
        Register a topic before its first message.

        msgtype: e.g. 'sensor_msgs/msg/JointState'. offered_qos: the QoS of the
        topic's publishers, stored in the bag as ``ros2 bag`` does.
        """
        if topic in self._connections:
            raise BagError(f'{topic} is already recorded')
        if msgtype not in self.typestore.fielddefs:
            raise BagError(f'{topic}: message type {msgtype} is not in the ROS 2 Jazzy '
                           'type store, so its definition cannot be stored')
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, typestore=self.typestore, offered_qos_profiles=offered_qos)
        self.counts[topic] = 0

    def recording(self, topic: str) -> bool:
        """Whether ``topic`` has been added."""
        return topic in self._connections

    def write(self, topic: str, timestamp_ns: int, data: bytes) -> None:
        """Append one serialized message (CDR bytes) received at ``timestamp_ns``."""
        self._writer.write(self._connections[topic], timestamp_ns, data)
        self.counts[topic] += 1

    def close(self) -> None:
        """Flush the storage and write metadata.yaml; the bag is complete afterwards."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None
