"""
Write serialized ROS 2 messages into a rosbag2 bag with the ``rosbags`` library.

The core of the bag_recorder node (no rclpy). Messages arrive as the CDR
bytes the middleware delivered and go to the storage as they are: nothing is
deserialised. Bags are version 9, MCAP by default (what ``ros2 bag record``
writes in Jazzy) or sqlite3. Message definitions and type hashes come from
rosbags' Jazzy type store; an existing bag folder is never overwritten.

Crash safety: rosbags' MCAP writer keeps a chunk (up to 1 MiB) in memory and
its sqlite3 writer keeps the whole recording in one transaction, so a killed
process would lose all of it. ``flush`` closes the pending chunk and empties
the file buffer (MCAP) or commits (sqlite3): what was written before it
survives a ``kill -9`` of the process (not a power cut: nothing is fsynced).
rosbags 0.11.9's Writer has no such call, so ``flush`` reaches into its
storage writer (the version is pinned in scripts/requirements.txt).
A bag that was not closed lacks metadata.yaml and, for MCAP, the summary and
footer; storm_ros.bag.repair restores them.
"""

from contextlib import suppress
from pathlib import Path
import sqlite3
from typing import NoReturn

from rosbags.interfaces import Qos
from rosbags.rosbag2 import StoragePlugin, Writer, WriterError
from rosbags.rosbag2.storage_mcap import McapWriter
from rosbags.typesys import get_typestore, Stores

BAG_VERSION = 9
STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
STORAGE_ERRORS = (OSError, sqlite3.Error)
"""What a storage raises when its folder or disk fails (ENOSPC, EROFS, EACCES...)."""


class BagError(RuntimeError):
    """The bag cannot be created or written, or a topic cannot be recorded."""


def _reason(exc: Exception) -> str:
    return exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)


class BagRecorder:
    """
    One open bag; ``add_topic`` once per topic, then ``write`` as messages arrive.

    ``counts`` maps each topic to the number of messages written. A failing
    disk raises BagError from ``write``, ``flush`` or ``close`` and leaves the
    bag as it was on disk (repairable); the recorder is closed afterwards.
    """

    def __init__(self, path: str | Path, storage: str = 'mcap'):
        if storage not in STORAGES:
            raise BagError(f'storage must be one of {sorted(STORAGES)}, got {storage!r}')
        self.path = Path(path)
        self.typestore = get_typestore(Stores.ROS2_JAZZY)
        try:
            writer = Writer(self.path, version=BAG_VERSION, storage_plugin=STORAGES[storage])
            writer.open()
        except WriterError as exc:
            raise BagError(f'cannot create bag {self.path}: {exc}') from exc
        except STORAGE_ERRORS as exc:
            raise BagError(f'cannot create bag {self.path}: {_reason(exc)}') from exc
        self._writer = writer
        self._connections = {}
        self.counts: dict[str, int] = {}

    @property
    def is_open(self) -> bool:
        """Whether the bag takes messages (not closed, no write failed)."""
        return self._writer is not None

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
        try:
            self._connections[topic] = self._writer.add_connection(
                topic, msgtype, typestore=self.typestore, offered_qos_profiles=offered_qos)
        except STORAGE_ERRORS as exc:
            self._fail(exc)
        self.counts[topic] = 0

    def recording(self, topic: str) -> bool:
        """Whether ``topic`` has been added."""
        return topic in self._connections

    def write(self, topic: str, timestamp_ns: int, data: bytes) -> None:
        """Append one serialized message (CDR bytes) received at ``timestamp_ns``."""
        try:
            self._writer.write(self._connections[topic], timestamp_ns, data)
        except STORAGE_ERRORS as exc:
            self._fail(exc)
        self.counts[topic] += 1

    def flush(self) -> None:
        """Hand every message written so far to the operating system (see the module doc)."""
        storage = self._writer.storage
        try:
            if isinstance(storage, McapWriter):
                if storage.chunk.msgs:
                    storage.close_chunk()
                storage.bio.flush()
            else:
                storage.conn.commit()
        except STORAGE_ERRORS as exc:
            self._fail(exc)

    def close(self) -> None:
        """Flush the storage and write metadata.yaml; the bag is complete afterwards."""
        if self._writer is not None:
            try:
                self._writer.close()
            except STORAGE_ERRORS as exc:
                self._fail(exc)
            self._writer = None

    def _fail(self, exc: Exception) -> NoReturn:
        """Drop the writer without writing more and raise the BagError of ``exc``."""
        writer, self._writer = self._writer, None
        with suppress(*STORAGE_ERRORS):
            writer.abort()
        raise BagError(f'cannot write bag {self.path}: {_reason(exc)}') from exc
