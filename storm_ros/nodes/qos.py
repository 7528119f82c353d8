"""The QoS profiles of the storm_ros topics: sensor streams, reliable, latched."""

from rclpy.qos import (
    DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy)

SENSOR = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST,
                    depth=10)
"""High-rate state streams (joint states, camera clouds): newest wins, no retransmits."""

SENSOR_QUEUE = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT,
                          history=HistoryPolicy.KEEP_LAST, depth=100)
"""A SENSOR stream read in bursts (joint_state_filter's pauses): 0.1 s of 1 kHz queued."""

RELIABLE = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                      depth=10)
"""Commands, goals, diagnostics."""

LATCHED = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                     depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
"""Scene clouds and one-shot data: a late subscriber still gets the last message."""
