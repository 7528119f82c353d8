"""
Make the bag of a bag_recorder that was killed readable again.

Usage: ``python -m storm_ros.bag.repair BAG_FOLDER``. A recorder that was
killed (``kill -9``, a crash, a full disk) never closed its bag: metadata.yaml
is missing, so rosbags' Reader refuses the folder, and an MCAP file has no
summary and footer, so rosbags and the ``mcap`` library refuse it too.
``repair`` reads every complete message of the data file (the MCAP records up
to the last complete one: a partial last record is dropped; the committed rows
of the sqlite3 database) and writes the bag again with BagRecorder, as the
recorder would have closed it: same topics, types, QoS, messages and receive
times, and a metadata.yaml. It needs free disk space for a copy of the data
file. A bag with metadata.yaml is complete and left alone.
"""

import argparse
from pathlib import Path
import sqlite3
import struct
import sys
import tempfile

from mcap.exceptions import EndOfFile
from mcap.records import Channel, DataEnd, Message, Schema
from mcap.stream_reader import StreamReader
from rosbags.rosbag2.metadata import parse_qos
from storm_ros.bag.recorder import BagError, BagRecorder, STORAGE_ERRORS

MCAP_MAGIC = b'\x89MCAP0\r\n'
RECORD_HEADER = struct.Struct('<BQ')
"""An MCAP record starts with its opcode (uint8) and the length of its body (uint64)."""
QOS_KEY = 'offered_qos_profiles'
"""Channel metadata key under which rosbags stores the publishers' QoS (YAML)."""
SUFFIXES = {'.mcap': 'mcap', '.db3': 'sqlite3'}


class RepairError(RuntimeError):
    """The folder holds no data file this module can read."""


class _Prefix:
    """A read-only view of a file's first ``end`` bytes."""

    def __init__(self, file, end: int):
        self._file, self._end = file, end

    def read(self, size: int) -> bytes:
        return self._file.read(max(0, min(size, self._end - self._file.tell())))


def complete_length(file) -> int:
    """Return the length (bytes) of an MCAP file's magic and complete records."""
    size = file.seek(0, 2)
    file.seek(0)
    if file.read(len(MCAP_MAGIC)) != MCAP_MAGIC[:size]:  # a shorter file holds no record
        raise RepairError(f'{file.name} is not an MCAP file')
    end = len(MCAP_MAGIC)
    while end + RECORD_HEADER.size <= size:
        file.seek(end)
        _, length = RECORD_HEADER.unpack(file.read(RECORD_HEADER.size))
        if end + RECORD_HEADER.size + length > size:
            break
        end += RECORD_HEADER.size + length
    return min(end, size)


def _copy_mcap(source: Path, out: BagRecorder) -> None:
    with source.open('rb') as file:
        end = complete_length(file)
        file.seek(len(MCAP_MAGIC))
        schemas, topics = {}, {}
        try:
            for record in StreamReader(_Prefix(file, end), skip_magic=True).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record.name
                elif isinstance(record, Channel) and record.id not in topics:
                    topics[record.id] = record.topic
                    out.add_topic(record.topic, schemas[record.schema_id],
                                  parse_qos(record.metadata.get(QOS_KEY, '')))
                elif isinstance(record, Message):
                    out.write(topics[record.channel_id], record.log_time, record.data)
                elif isinstance(record, DataEnd):
                    break
        except EndOfFile:
            pass  # the file ends after its last complete record


def _copy_sqlite3(source: Path, out: BagRecorder) -> None:
    database = sqlite3.connect(source)  # rolls back the transaction the kill interrupted
    try:
        topics = {}
        for topic_id, name, msgtype, qos in database.execute(
                'SELECT id, name, type, offered_qos_profiles FROM topics ORDER BY id'):
            out.add_topic(name, msgtype, parse_qos(qos))
            topics[topic_id] = name
        for topic_id, timestamp, data in database.execute(
                'SELECT topic_id, timestamp, data FROM messages ORDER BY id'):
            out.write(topics[topic_id], timestamp, data)
    finally:
        database.close()


def data_file(path: Path) -> Path:
    """Return the one .mcap or .db3 file of a bag folder."""
    files = sorted(p for p in path.iterdir() if p.suffix in SUFFIXES)
    if len(files) != 1:
        raise RepairError(f'{path}: expected one .mcap or .db3 file, found {len(files)}')
    return files[0]


def repair(path: str | Path) -> dict[str, int] | None:
    """
    Rebuild a bag that was not closed; return its messages per topic.

    Return None, touching nothing, for a complete bag (one with metadata.yaml).
    """
    path = Path(path).resolve()
    if (path / 'metadata.yaml').exists():
        return None
    source = data_file(path)
    with tempfile.TemporaryDirectory(dir=path) as work:
        out = BagRecorder(Path(work) / path.name, SUFFIXES[source.suffix])
        copy = _copy_mcap if source.suffix == '.mcap' else _copy_sqlite3
        copy(source, out)
        out.close()
        rebuilt = out.path / f'{path.name}{source.suffix}'
        rebuilt.replace(path / rebuilt.name)
        if source.name != rebuilt.name:
            source.unlink()
        (out.path / 'metadata.yaml').replace(path / 'metadata.yaml')
    return out.counts


def main(argv=None) -> None:
    """Repair one bag folder; one line on stdout, or one error line and exit 1."""
    parser = argparse.ArgumentParser(prog='python -m storm_ros.bag.repair',
                                     description=__doc__.strip().splitlines()[0])
    parser.add_argument('bag', type=Path, help='bag folder of a recorder that was killed')
    path = parser.parse_args(argv).bag
    try:
        counts = repair(path)
    except (RepairError, BagError, *STORAGE_ERRORS) as exc:
        print(f'repair: error: {exc}', file=sys.stderr)
        raise SystemExit(1) from None
    if counts is None:
        print(f'{path} is complete (it has metadata.yaml): left alone')
    else:
        print(f'{path} repaired: {sum(counts.values())} messages on {len(counts)} topics')


if __name__ == '__main__':
    main()
