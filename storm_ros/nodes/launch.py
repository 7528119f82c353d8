"""``main()`` boilerplate shared by every node: init, spin, clean shutdown on Ctrl-C/SIGTERM."""

import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from storm_ros.gc_freeze import freeze_start_up_objects

SPIN_TIMEOUT = 0.1
"""Longest wait (s) of one spin_once, so shutdown is noticed within it."""


def run_node(node_factory, args=None) -> None:
    """
    Create the node with ``node_factory()``, spin it until shutdown, then clean up.

    rclpy's own signal handlers turn SIGINT and SIGTERM into a shutdown of the
    spin, so a node stopped by a supervisor (or a test) still runs ``close()``.
    The executor is rclpy's EventsExecutor, driven by ``spin_once``: measured
    here with a 1 kHz JointState subscription, 15 % of a core against 63 % for
    the SingleThreadedExecutor (and 47 % for its raw subscriptions), every
    message and timer served. Its ``spin()`` of the pinned rclpy 7.1.6 busy-loops
    and serves nothing, hence the loop. What start-up left alive is frozen out
    of garbage collection first (``freeze_start_up_objects``). A node with an
    ``idle_time()`` method (s) has the loop sleep that long between spins.
    """
    rclpy.init(args=args)
    node = None
    try:
        node = node_factory()
        freeze_start_up_objects()
        executor = EventsExecutor(context=node.context)
        executor.add_node(node)
        idle_time = getattr(node, 'idle_time', lambda: 0.0)
        while rclpy.ok(context=node.context):
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
            pause = idle_time()
            if pause > 0:
                time.sleep(pause)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            close = getattr(node, 'close', None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
