"""
Fault bookkeeping of a node: throttled log lines and a /diagnostics status.

Every kind of fault (bad joint names, NaN, old stamp, ...) is counted; the
first one of a kind is logged at once, later ones of the same kind at most
once per period, with the number left unlogged in between. A steady-clock
timer publishes the counters as one ``diagnostic_msgs/DiagnosticStatus``.
"""

import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from storm_ros.nodes.qos import RELIABLE

DIAGNOSTICS_TOPIC = '/diagnostics'


class FaultReporter:
    """Counters, throttled fault logs and the periodic diagnostic status of one node."""

    def __init__(self, node: Node, period: float = 1.0):
        """Log each fault kind at most once per ``period`` (s); publish every ``period``."""
        self._node = node
        self._period = period
        self._counters: dict[str, int] = {}
        self._faults: dict[str, int] = {}
        self._rejected: dict[str, bool] = {}
        self._last_log: dict[str, float] = {}
        self._unlogged: dict[str, int] = {}
        self._recent: set[str] = set()
        self._publisher = node.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, RELIABLE)
        self._timer = node.create_timer(period, self.publish,
                                        clock=Clock(clock_type=ClockType.STEADY_TIME))

    def count(self, name: str, increment: int = 1) -> None:
        """Add to a plain counter (messages received, published, ...)."""
        self._counters[name] = self._counters.get(name, 0) + increment

    def faults(self, kind: str) -> int:
        """Return how many faults of ``kind`` were reported."""
        return self._faults.get(kind, 0)

    def fault(self, kind: str, reason: str, rejected: bool = True) -> None:
        """
        Count one fault of ``kind``; log ``reason`` unless this kind was logged recently.

        rejected: the input was dropped (logged as an error); otherwise the
        fault is an event worth a warning (e.g. a filter reset).
        """
        self._faults[kind] = self._faults.get(kind, 0) + 1
        self._rejected[kind] = rejected
        self._recent.add(kind)
        now = time.monotonic()
        if now - self._last_log.get(kind, -float('inf')) < self._period:
            self._unlogged[kind] = self._unlogged.get(kind, 0) + 1
            return
        skipped = self._unlogged.pop(kind, 0)
        suffix = f' ({skipped} more since the last report)' if skipped else ''
        logger = self._node.get_logger()
        if rejected:  # one call site per severity: rclpy refuses to change it at a call site
            logger.error(f'{kind}: {reason}{suffix}')
        else:
            logger.warning(f'{kind}: {reason}{suffix}')
        self._last_log[kind] = now

    def publish(self) -> None:
        """Publish the counters: WARN naming the fault kinds seen since the last status, or OK."""
        values = [KeyValue(key=key, value=str(n)) for key, n in self._counters.items()]
        values += [KeyValue(key=f'rejected: {kind}' if self._rejected[kind] else kind,
                            value=str(n)) for kind, n in self._faults.items()]
        recent = sorted(self._recent)
        self._recent.clear()
        status = DiagnosticStatus(
            level=DiagnosticStatus.WARN if recent else DiagnosticStatus.OK,
            name=self._node.get_fully_qualified_name(),
            message='faults: ' + ', '.join(recent) if recent else 'ok', values=values)
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self._node.get_clock().now().to_msg()
        self._publisher.publish(msg)
