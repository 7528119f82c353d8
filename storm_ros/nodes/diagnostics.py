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


class LogThrottle:
    """Let one log line per kind through per ``period`` (s); count the ones held back."""

    def __init__(self, period: float = 1.0, clock=time.monotonic):
        self.period = period
        self.clock = clock
        self._last: dict[str, float] = {}
        self._held: dict[str, int] = {}

    def admit(self, kind: str) -> str | None:
        """Return None to hold a line of ``kind`` back, else a suffix naming those held."""
        now = self.clock()
        if now - self._last.get(kind, -float('inf')) < self.period:
            self._held[kind] = self._held.get(kind, 0) + 1
            return None
        self._last[kind] = now
        held = self._held.pop(kind, 0)
        return f' ({held} more since the last report)' if held else ''


class FaultReporter:
    """Counters, throttled fault logs and the periodic diagnostic status of one node."""

    def __init__(self, node: Node, period: float = 1.0):
        """Log each fault kind at most once per ``period`` (s); publish every ``period``."""
        self._node = node
        self._counters: dict[str, int] = {}
        self._faults: dict[str, int] = {}
        self._rejected: dict[str, bool] = {}
        self._throttle = LogThrottle(period)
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
        suffix = self._throttle.admit(kind)
        if suffix is None:
            return
        logger = self._node.get_logger()
        if rejected:  # one call site per severity: rclpy refuses to change it at a call site
            logger.error(f'{kind}: {reason}{suffix}')
        else:
            logger.warning(f'{kind}: {reason}{suffix}')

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
