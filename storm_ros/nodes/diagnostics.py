"""
Fault bookkeeping of a node: throttled log lines and a /diagnostics status.

Every kind of fault (bad joint names, NaN, old stamp, ...) is counted; the
first one of a kind is logged at once, later ones of the same kind at most
once per period, with the number left unlogged in between. A steady-clock
timer publishes the counters as one ``diagnostic_msgs/DiagnosticStatus``.
Watched input topics that fall silent (their publisher died, or its clock
stopped) are named in that status within INPUT_TIMEOUT + INPUT_CHECK_PERIOD
of steady time, and again when they come back.
"""

import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from storm_ros import topics
from storm_ros.nodes.qos import RELIABLE

INPUT_TIMEOUT = 0.5
"""Steady time (s) without a message after which a watched input counts as lost.

The slowest healthy stream is a lockstep cell's 100 Hz state: one tick per
planner step, about 0.05-0.2 s of wall time here.
"""
INPUT_CHECK_PERIOD = 0.1
"""Period (s, steady) of the check for lost inputs."""
SILENT_KEY = 'silent_s: '
"""Prefix of the status value that names a lost input (the value: seconds of silence)."""


def median_and_p95(name: str, samples, digits: int = 2) -> dict[str, str]:
    """
    Return the diagnostic values name % 'median' and name % 'p95' of samples.

    name: a key with one %s (e.g. 'latency_%s_ms'); samples: numbers already in
    the key's unit; {} when there are none.
    """
    if not len(samples):
        return {}
    samples = np.asarray(samples, float)
    return {name % 'median': f'{np.median(samples):.{digits}f}',
            name % 'p95': f'{np.percentile(samples, 95):.{digits}f}'}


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


class InputWatch:
    """
    The steady time of the last message on each watched input, and which fell silent.

    An input is watched from its first message on (a node may start before its
    sources); it is lost once ``timeout`` s pass without another.
    """

    def __init__(self, timeout: float = INPUT_TIMEOUT, clock=time.monotonic):
        self.timeout = timeout
        self.clock = clock
        self._heard: dict[str, float] = {}
        self.lost: dict[str, float] = {}
        """Lost inputs: topic -> steady time (s) of its last message."""

    def heard(self, topic: str) -> float | None:
        """Note a message on ``topic``; return how long it had been lost (s), else None."""
        now = self.clock()
        self._heard[topic] = now
        last = self.lost.pop(topic, None)
        return None if last is None else now - last

    def newly_lost(self) -> list[str]:
        """Return the inputs that fell silent since the last call (they join ``lost``)."""
        now = self.clock()
        found = [topic for topic, last in self._heard.items()
                 if topic not in self.lost and now - last > self.timeout]
        for topic in found:
            self.lost[topic] = self._heard[topic]
        return found

    def silence(self) -> dict[str, float]:
        """Return how long (s) each lost input has been silent."""
        now = self.clock()
        return {topic: now - last for topic, last in self.lost.items()}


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
        self._inputs = InputWatch()
        self._publisher = node.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, RELIABLE)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._timer = node.create_timer(period, self.publish, clock=steady)
        self._input_timer = node.create_timer(INPUT_CHECK_PERIOD, self._check_inputs,
                                              clock=steady)

    def count(self, name: str, increment: int = 1) -> None:
        """Add to a plain counter (messages received, published, ...)."""
        self._counters[name] = self._counters.get(name, 0) + increment

    def log(self, kind: str, text: str, warning: bool = False) -> None:
        """Log an event line of ``kind`` (info or warning), throttled like the faults."""
        suffix = self._throttle.admit(kind)
        if suffix is None:
            return
        logger = self._node.get_logger()
        if warning:  # one call site per severity, as in fault()
            logger.warning(text + suffix)
        else:
            logger.info(text + suffix)

    def heard(self, topic: str) -> None:
        """Note a message on a watched input ``topic``; say so if it had been lost."""
        silent = self._inputs.heard(topic)
        if silent is None:
            return
        self.log(f'back {topic}', f'{topic} is back after {silent:.1f} s')
        self.publish()

    def _check_inputs(self) -> None:
        lost = self._inputs.newly_lost()
        for topic in lost:
            self.fault(f'lost {topic}', f'no message for {self._inputs.timeout} s',
                       rejected=False)
        if lost:
            self.publish()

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
        """
        Publish the counters: WARN naming lost inputs and recent fault kinds, or OK.

        Each lost input is a value SILENT_KEY + topic: seconds since its last message.
        """
        values = [KeyValue(key=key, value=str(n)) for key, n in self._counters.items()]
        values += [KeyValue(key=f'rejected: {kind}' if self._rejected[kind] else kind,
                            value=str(n)) for kind, n in self._faults.items()]
        silence = self._inputs.silence()
        values += [KeyValue(key=SILENT_KEY + topic, value=f'{seconds:.1f}')
                   for topic, seconds in sorted(silence.items())]
        recent = sorted(self._recent)
        self._recent.clear()
        parts = [f'{label}: ' + ', '.join(items) for label, items in
                 (('lost', sorted(silence)), ('faults', recent)) if items]
        status = DiagnosticStatus(
            level=DiagnosticStatus.WARN if parts else DiagnosticStatus.OK,
            name=self._node.get_fully_qualified_name(),
            message='; '.join(parts) or 'ok', values=values)
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self._node.get_clock().now().to_msg()
        self._publisher.publish(msg)
