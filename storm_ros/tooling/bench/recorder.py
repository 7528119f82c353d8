"""
bag_recorder under the demo's load: messages published, received and written.

Runs the cell in realtime with the recorder (default topics) for a wall-clock
window while the arm moves between the demo goals, then reads the bag back.
/joint_states is stamped every 1 ms of sim time, so a gap in its recorded
stamps is a message lost between the simulator and the bag. The filter
publishes one state per input it got (it may miss inputs itself when the
cores are busy): its diagnostics count what it published. The recorder's own
diagnostics give what it received.
"""

from pathlib import Path
import random
import tempfile
import time

import numpy as np
from rosbags.highlevel import AnyReader
from storm_ros import status_keys, topics
from storm_ros.tooling.bench.timing import header
from storm_ros.tooling.cell_launcher import Cell
from storm_ros.tooling.cell_monitor import CellMonitor
from storm_ros.tooling.demo import load_goals

STAMPED_STREAM = topics.JOINT_STATES
PUBLISHED = {topics.FILTERED_JOINT_STATES: 'joint_state_filter'}
"""Topics whose publisher counts 'published' in its diagnostics."""
SIM_STEP = 1e-3


def add_arguments(parser) -> None:
    parser.add_argument('--duration', type=float, default=60.0, help='s of wall time recorded')
    parser.add_argument('--storage', default='mcap', choices=['mcap', 'sqlite3'])


def stream_stamps(bag: Path, topic: str) -> np.ndarray:
    """Return the header stamps (s) of a topic's messages in a bag."""
    with AnyReader([bag]) as reader:
        connections = [c for c in reader.connections if c.topic == topic]
        stamps = [reader.deserialize(raw, c.msgtype).header.stamp
                  for c, _, raw in reader.messages(connections=connections)]
    return np.array([stamp.sec + 1e-9 * stamp.nanosec for stamp in stamps])


def run(args) -> None:
    domain = random.randint(1, 200)
    bag = Path(tempfile.mkdtemp(prefix='storm_ros-bench-')) / 'bag'
    print(header())
    cell = Cell(domain, lockstep=False, bag=bag,
                parameters={'bag_recorder': {'storage': args.storage}})
    monitor = CellMonitor(domain)
    goals = load_goals()
    print(f'task: the demo cell in realtime plus bag_recorder ({args.storage}), '
          f'{args.duration:.0f} s of wall time')
    try:
        monitor.wait_until_ready(timeout=240.0, cell=cell)
        end, index = time.monotonic() + args.duration, 0
        while time.monotonic() < end:
            goal = goals[index % len(goals)]
            monitor.send_goal(goal['position'], goal['orientation'])
            index += 1
            time.sleep(min(8.0, max(0.0, end - time.monotonic())))
        cell.processes['torque_controller'].stop()  # the streams end here
        time.sleep(2.5)  # so the last diagnostics count everything
        counters = {node: monitor.status_values(node)
                    for node in ('bag_recorder', *PUBLISHED.values())}
    finally:
        monitor.close()
        cell.stop()
    with AnyReader([bag]) as reader:
        written = {c.topic: c.msgcount for c in reader.connections}
    print(f'{"topic":32s} {"published*":>10s} {"received*":>10s} {"written":>10s} '
          f'{"lost (stamp gaps)":>18s}')
    for topic, count in sorted(written.items()):
        lost = ''
        if topic == STAMPED_STREAM:
            stamps = stream_stamps(bag, topic)
            lost = str(int(np.sum(np.round(np.diff(stamps) / SIM_STEP) - 1)))
        published = counters.get(PUBLISHED.get(topic), {}).get(status_keys.PUBLISHED, '')
        received = counters['bag_recorder'].get(topic, 'n/a')
        print(f'{topic:32s} {published:>10s} {received:>10s} {count:10d} {lost:>18s}')
    print("* published, received: the nodes' last diagnostics, up to a second before the end")
    print(f'bag: {bag} ({sum(f.stat().st_size for f in bag.iterdir()) / 1e6:.1f} MB)')
