"""``main()`` boilerplate shared by every node: init, spin, clean shutdown on Ctrl-C/SIGTERM."""

import rclpy
from rclpy.executors import ExternalShutdownException


def run_node(node_factory, args=None) -> None:
    """
    Create the node with ``node_factory()``, spin it until shutdown, then clean up.

    rclpy's own signal handlers turn SIGINT and SIGTERM into a shutdown of the
    spin, so a node stopped by a supervisor (or a test) still runs ``close()``.
    """
    rclpy.init(args=args)
    node = None
    try:
        node = node_factory()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            close = getattr(node, 'close', None)
            if close is not None:
                close()
            node.destroy_node()
        rclpy.try_shutdown()
