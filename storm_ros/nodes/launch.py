"""``main()`` boilerplate shared by every node: init, spin, clean shutdown on Ctrl-C/SIGTERM."""

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.task import Future

SPIN_TIMEOUT = 0.1
"""Longest time (s) callbacks are served before ``spin_events`` checks whether to go on."""


def spin_events(executor: EventsExecutor, running) -> None:
    """
    Serve the executor's callbacks for as long as ``running()`` is true.

    The pinned rclpy 7.1.6's ``EventsExecutor.spin()`` busy-loops and serves
    nothing; ``spin_once`` returns to Python after every callback;
    ``spin_until_future_complete`` on a future that never completes serves
    them all in C++ and returns at its timeout. A bare 1 kHz JointState
    subscriber measured here: 12-13 % of a core against 15 % with spin_once,
    every message and timer served.
    """
    never = Future()
    while running():
        executor.spin_until_future_complete(never, timeout_sec=SPIN_TIMEOUT)


def run_node(node_factory, args=None) -> None:
    """
    Create the node with ``node_factory()``, spin it until shutdown, then clean up.

    rclpy's own signal handlers turn SIGINT and SIGTERM into a shutdown of the
    spin, so a node stopped by a supervisor (or a test) still runs ``close()``.
    The executor is rclpy's EventsExecutor (``spin_events``): measured here
    with a 1 kHz JointState subscription, 15 % of a core against 63 % for the
    SingleThreadedExecutor (and 47 % for its raw subscriptions).
    """
    rclpy.init(args=args)
    node = None
    try:
        node = node_factory()
        executor = EventsExecutor(context=node.context)
        executor.add_node(node)
        spin_events(executor, lambda: rclpy.ok(context=node.context))
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            close = getattr(node, 'close', None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
