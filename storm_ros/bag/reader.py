"""
Read a recorded cell bag (bag_recorder's) into arrays for the metrics and plots.

Times are the messages' header stamps: sim time in the cell. A goal is timed
as the planner applies it (storm_ros.mpc.goal.goal_takes_effect_at): at the
filtered joint state received just before it (``ros2 topic pub`` leaves the
stamp zero), or at its own stamp if that lies ahead.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rosbags.highlevel import AnyReader
from storm_ros import status_keys, topics
from storm_ros.mpc.goal import goal_takes_effect_at


@dataclass
class Goal:
    """A goal pose: time (s, sim), position (3,) m, quaternion (4,) x, y, z, w, frame."""

    time: float
    position: np.ndarray
    quaternion: np.ndarray
    frame_id: str


@dataclass
class CellRecord:
    """
    What a cell bag holds, as arrays in the robot's joint order.

    state_time (N,) s, position (N, n) rad, velocity (N, n) rad/s: the filtered
    joint states. command_time (M,) s, command_acceleration (M, n) rad/s^2:
    point 0 of each command. latency_time (L,) s, latency_ms (L,): the planner's
    per-iteration compute times, stamped with the diagnostics that reported them.
    counts: messages per topic in the bag.
    """

    state_time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    command_time: np.ndarray
    command_acceleration: np.ndarray
    goals: list[Goal]
    latency_time: np.ndarray
    latency_ms: np.ndarray
    counts: dict[str, int]

    def between(self, start: float, end: float) -> 'CellRecord':
        """Return the part of the record stamped in [start, end) s (counts: the whole bag's)."""
        def inside(times):
            return (times >= start) & (times < end)
        states, commands, latencies = (inside(self.state_time), inside(self.command_time),
                                       inside(self.latency_time))
        return CellRecord(self.state_time[states], self.position[states], self.velocity[states],
                          self.command_time[commands], self.command_acceleration[commands],
                          [g for g in self.goals if start <= g.time < end],
                          self.latency_time[latencies], self.latency_ms[latencies], self.counts)


def _stamp(header) -> float:
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


def _ordered(names, values, joint_names) -> np.ndarray:
    index = {name: i for i, name in enumerate(names)}
    return np.asarray(values, float)[[index[name] for name in joint_names]]


def read_cell_bag(path: str | Path, joint_names: list[str]) -> CellRecord:
    """Read the filtered states, commands, goals and planner latencies of a bag."""
    states, commands, latencies = [], [], []
    goals, goal_receipts = [], []
    received = []  # (receive time ns, stamp s) of the filtered states
    with AnyReader([Path(path)]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        wanted = [c for c in reader.connections
                  if c.topic in (topics.FILTERED_JOINT_STATES, topics.COMMAND, topics.GOAL,
                                 topics.DIAGNOSTICS)]
        for connection, timestamp, raw in reader.messages(connections=wanted):
            msg = reader.deserialize(raw, connection.msgtype)
            if connection.topic == topics.FILTERED_JOINT_STATES:
                stamp = _stamp(msg.header)
                states.append((stamp, _ordered(msg.name, msg.position, joint_names),
                               _ordered(msg.name, msg.velocity, joint_names)))
                received.append((timestamp, stamp))
            elif connection.topic == topics.COMMAND and msg.points:
                commands.append((_stamp(msg.header), _ordered(
                    msg.joint_names, msg.points[0].accelerations, joint_names)))
            elif connection.topic == topics.GOAL:
                p, o = msg.pose.position, msg.pose.orientation
                goals.append(([p.x, p.y, p.z], [o.x, o.y, o.z, o.w], msg.header.frame_id,
                              _stamp(msg.header)))
                goal_receipts.append(timestamp)
            elif connection.topic == topics.DIAGNOSTICS:
                latencies += _planner_latencies(msg)
    if not states:
        raise ValueError(f'{path}: no {topics.FILTERED_JOINT_STATES} messages')
    state_time, position, velocity = (np.array(column) for column in zip(*states))
    receive_ns, receive_stamp = (np.array(column) for column in zip(*received))
    goal_list = []
    for (goal_position, quaternion, frame, goal_stamp), receipt in zip(goals, goal_receipts):
        before = max(np.searchsorted(receive_ns, receipt, side='right') - 1, 0)
        goal_list.append(Goal(goal_takes_effect_at(goal_stamp, float(receive_stamp[before])),
                              np.array(goal_position), np.array(quaternion), frame))
    n = len(joint_names)
    command_time, command_acceleration = ((np.array(c) for c in zip(*commands)) if commands
                                          else (np.zeros(0), np.zeros((0, n))))
    latency_time, latency_ms = (np.array(c) for c in zip(*latencies)) if latencies else (
        np.zeros(0), np.zeros(0))
    return CellRecord(state_time, position, velocity, command_time, command_acceleration,
                      goal_list, latency_time, latency_ms, counts)


def _planner_latencies(msg) -> list[tuple[float, float]]:
    """Return (stamp s, latency ms) of every iteration a planner diagnostics message lists."""
    out = []
    for status in msg.status:
        if status.name.endswith(status_keys.PLANNER):
            values = {kv.key: kv.value for kv in status.values}
            listed = values.get(status_keys.WORKER_STEPS, '').split()
            out += [(_stamp(msg.header), float(v)) for v in listed]
    return out
