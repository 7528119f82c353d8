"""``main()`` boilerplate shared by every node: init, spin, clean shutdown on Ctrl-C/SIGTERM."""

import signal

import rclpy
from rclpy.executors import ExternalShutdownException


def _raise_interrupt(*_):
    raise KeyboardInterrupt


def run_node(node_factory, args=None, executor=None) -> None:
    """
    Create the node with ``node_factory()``, spin it until shutdown, then clean up.

    SIGTERM is handled like Ctrl-C so that a node stopped by a supervisor (or a
    test) still runs its cleanup (e.g. closes a bag).
    """
    rclpy.init(args=args)
    signal.signal(signal.SIGTERM, _raise_interrupt)
    node = None
    try:
        node = node_factory()
        if executor is None:
            rclpy.spin(node)
        else:
            executor.add_node(node)
            executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            close = getattr(node, 'close', None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
