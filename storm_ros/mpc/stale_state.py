"""
When the planner's input state is stale, and when it is fresh again.

The planner stops commanding while its newest filtered state is older than a
timeout by its own clock (the controller's watchdog then brakes). A periodic
check finds a stream that stopped; the first fresh state ends the staleness
at once. The second half matters in lockstep: the simulator's clock stands
while it waits for the command of its newest state, so a periodic check on
that clock never runs again, the planner would drop the plan from that state,
and the simulator would wait out its lockstep_timeout. No ROS here.
"""

from typing import Callable


class StaleStateWatch:
    """
    The staleness of one state stream, stamped on the clock ``now`` (() -> s).

    ``last`` is the newest state's stamp (s), None before the first.
    """

    def __init__(self, now: Callable[[], float]):
        self.now = now
        self.clear()

    def clear(self) -> None:
        """Forget the stream (the clock restarted)."""
        self.last = None
        self.stale = False

    def heard(self, stamp: float, timeout: float) -> bool:
        """Note a state stamped ``stamp`` (s); return whether it ended the staleness."""
        self.last = stamp
        if self.stale and self.now() - stamp <= timeout:
            self.stale = False
            return True
        return False

    def check(self, timeout: float) -> bool:
        """Mark the stream stale once its newest state is ``timeout`` s old; return if changed."""
        stale = self.last is not None and self.now() - self.last > timeout
        changed = stale != self.stale
        self.stale = stale
        return changed
