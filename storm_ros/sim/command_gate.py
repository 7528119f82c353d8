"""
Lockstep: hold the physics at each control tick until the tick's command is ready.

The simulator publishes the state of tick t_k and may step on only once a
command stamped at or after t_k has arrived, so every run sees the same
command at the same tick however slow the planner is. A planner that never
answers must not freeze the cell: after a wait of ``timeout`` (``startup_timeout``
before the first accepted command, while the planner starts) the planner
counts as absent, the cell runs at wall-clock pace and the watchdog brakes and
holds, until the next well-formed command arrives; then the gate waits at
every tick again. No ROS here: the node feeds it sim times (s) and counts.
"""

import time


class CommandGate:
    """
    Decide how long the physics still waits for the command of a tick.

    timeout, startup_timeout: longest wall-clock waits (s) for one tick's
    command, after and before the first accepted command. ``timeouts`` counts
    the waits that ran out.
    """

    def __init__(self, timeout: float, startup_timeout: float, clock=time.monotonic):
        self.timeout = timeout
        self.startup_timeout = startup_timeout
        self.clock = clock
        self.timeouts = 0
        self._absent_at = None  # well-formed command count when the last wait ran out
        self._tick = None  # sim time (s) of the tick waited for
        self._since = 0.0

    @property
    def planner_absent(self) -> bool:
        """Return whether no well-formed command came since the last wait ran out."""
        return self._absent_at is not None

    def commands(self, well_formed: int) -> None:
        """Note the count of well-formed commands so far; a new one ends planner absence."""
        if well_formed != self._absent_at:
            self._absent_at = None

    def remaining(self, tick: float, started: bool, well_formed: int) -> float:
        """
        Return the wall time (s) still to wait for the command of the tick at ``tick`` (s).

        started: a command has been accepted before (the shorter timeout applies).
        0 means the wait ran out: it counts in ``timeouts`` and the planner is
        absent until ``well_formed`` (the current count) changes.
        """
        if self._tick != tick:
            self._tick, self._since = tick, self.clock()
        left = self._since + self.wait_limit(started) - self.clock()
        if left > 0.0:
            return left
        self.timeouts += 1
        self._absent_at = well_formed
        return 0.0

    def wait_limit(self, started: bool) -> float:
        """Return the longest wait (s) for one tick: the start-up one until started."""
        return self.timeout if started else self.startup_timeout
