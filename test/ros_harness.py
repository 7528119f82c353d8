"""
Run real storm_ros nodes in subprocesses and talk to them over DDS from a test.

Every harness uses its own ROS_DOMAIN_ID so concurrent runs never hear each
other, and ends every process it started.
"""

import itertools
import os
from pathlib import Path
import signal
import subprocess
import sys
import tempfile
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor

_domains = itertools.count()


def fresh_domain_id() -> int:
    """Pick a ROS domain id (1..200) that no other test run on this machine is likely to use."""
    return 1 + (os.getpid() * 7 + next(_domains)) % 200


class NodeProcess:
    """One node started as ``python -m <module>`` with ROS arguments, in a domain."""

    def __init__(self, module: str, domain_id: int, parameters: dict | None = None,
                 params_file: str | None = None, remaps: dict | None = None,
                 name: str | None = None):
        self.module = module
        args = [sys.executable, '-m', module, '--ros-args']
        if params_file:
            args += ['--params-file', str(params_file)]
        for key, value in (parameters or {}).items():
            args += ['-p', f'{key}:={_ros_value(value)}']
        for old, new in (remaps or {}).items():
            args += ['-r', f'{old}:={new}']
        if name:
            args += ['-r', f'__node:={name}']
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), PYTHONUNBUFFERED='1')
        self.log = tempfile.NamedTemporaryFile(
            'w+', prefix=module.rsplit('.', 1)[-1] + '-', suffix='.log', delete=False)
        self.process = subprocess.Popen(args, env=env, stdout=self.log,
                                        stderr=subprocess.STDOUT)

    def output(self) -> str:
        return Path(self.log.name).read_text()

    def alive(self) -> bool:
        return self.process.poll() is None

    def stop(self, timeout: float = 10.0) -> int:
        """SIGINT, then SIGTERM, then SIGKILL; returns the exit code."""
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            if self.process.poll() is not None:
                break
            self.process.send_signal(sig)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                continue
        return self.process.wait()


def _ros_value(value) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, (list, tuple)):
        return '[' + ','.join(_ros_value(v) for v in value) + ']'
    return str(value)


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
