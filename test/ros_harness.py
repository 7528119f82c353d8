"""
Talk to real storm_ros nodes (storm_ros.tooling.cell_launcher.NodeProcess) over DDS from a test.

Every harness uses its own ROS_DOMAIN_ID so concurrent runs never hear each
other, and ends every process it started.
"""

from contextlib import contextmanager
import itertools
import os
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor
from storm_ros.tooling.cell_launcher import Cell
from storm_ros.tooling.cell_monitor import CellMonitor

_domains = itertools.count()


def fresh_domain_id() -> int:
    """Pick a ROS domain id (1..200) that no other test run on this machine is likely to use."""
    return 1 + (os.getpid() * 7 + next(_domains)) % 200


@contextmanager
def lockstep_cell(log_dir, parameters: dict | None = None, env: dict | None = None):
    """Start a lockstep cell in a fresh domain; yield (Cell, CellMonitor) once it is ready."""
    domain = fresh_domain_id()
    running = Cell(domain, lockstep=True, parameters=parameters, log_dir=log_dir, env=env)
    monitor = CellMonitor(domain)
    try:
        monitor.wait_until_ready(timeout=240.0, cell=running)
        yield running, monitor
    finally:
        monitor.close()
        running.stop()


class TestPeer:
    """An rclpy node in the test process, in its own context and domain."""

    def __init__(self, domain_id: int, name: str = 'test_peer'):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(0.0, end - time.monotonic())))

    def wait_for(self, predicate, timeout: float, what: str = 'condition'):
        """Spin until predicate() is truthy; return its value or raise TimeoutError."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            value = predicate()
            if value:
                return value
            self.executor.spin_once(timeout_sec=0.05)
        raise TimeoutError(f'timed out after {timeout} s waiting for {what}')

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
