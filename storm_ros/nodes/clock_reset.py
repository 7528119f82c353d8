"""
React to the ROS clock going backwards: a restarted simulator begins again at t = 0.

A node on sim time keeps stamps, ticks and histories of the old run of the
clock; after a restart of the clock source they all lie in the future and the
node would refuse or ignore every new input until the new clock passed the old
one. ``on_clock_reset`` lets the node forget them at the jump instead.
"""

from rclpy.clock import JumpHandle, JumpThreshold
from rclpy.duration import Duration
from rclpy.node import Node
from storm_ros.nodes.diagnostics import LogThrottle

MIN_BACKWARD_JUMP = Duration(nanoseconds=-1)
"""Any step back counts: the simulator's clock only moves forward while it runs."""


def on_clock_reset(node: Node, callback) -> JumpHandle:
    """
    Call ``callback(before, after)`` (s) whenever the node's ROS clock jumps backwards.

    It runs in the executor thread that received the new /clock, after the
    node's clock took the new time, and logs the jump (at most once a second). Keep the returned
    handle as long as the callback should stay registered.
    """
    logs = LogThrottle()

    def post(jump) -> None:
        after = node.get_clock().now().nanoseconds * 1e-9
        before = after - jump.delta.nanoseconds * 1e-9
        suffix = logs.admit('clock reset')
        if suffix is not None:
            node.get_logger().warning(
                f'the clock went back from {before:.3f} s to {after:.3f} s (the clock source '
                f'restarted): state of the old run forgotten{suffix}')
        callback(before, after)

    return node.get_clock().create_jump_callback(
        JumpThreshold(min_forward=None, min_backward=MIN_BACKWARD_JUMP, on_clock_change=False),
        post_callback=post)
