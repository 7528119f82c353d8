"""When the joint-state filter may stop listening: between two control ticks, in real time."""

import math

WAKE_MARGIN = 0.002
"""Wall time (s) before the next tick's state is due at which the filter listens again."""


class TickPause:
    """
    The wall time until which a filter that has just published a tick's state has nothing due.

    In real time the next tick's state comes one publish period later. Waking
    ``margin`` s before it, the node folds the states between the two ticks in
    one burst instead of waking for each 1 kHz message: each then costs its
    hot-loop time, not a cold wake-up (docs/realtime.md). The states wait in
    the subscription's queue meanwhile, none is lost.
    """

    def __init__(self, margin: float = WAKE_MARGIN):
        self.margin = margin
        self._until = -math.inf

    def published(self, now: float, period: float) -> None:
        """Note a tick's state published at wall time now (s); period: publish period (s)."""
        self._until = now + period - self.margin

    def remaining(self, now: float) -> float:
        """Return how long (s) from wall time now the node may pause; 0 when it must listen."""
        return max(0.0, self._until - now)
