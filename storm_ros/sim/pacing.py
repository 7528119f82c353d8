"""Wall-clock pacing of physics steps, the physics thread's inbox, the rate meter (no ROS)."""

import math
import queue
import time


class RealtimePacer:
    """
    Say how many steps of ``timestep`` (s) are due to keep simulation time on the wall clock.

    Simulation time follows the wall clock from ``start()``; when it falls more
    than ``max_lag`` (s) behind, the difference is dropped (``dropped``, s) so
    the loop runs in short bursts instead of racing to catch up; ahead of the
    clock (e.g. after a reset moved time on) nothing is due until it catches up.
    With ``burst`` > 1, ``wait`` lets the steps gather until the next multiple
    of ``burst`` steps is due, so a loop that sleeps on it wakes once per
    ``burst`` steps and runs them back to back.
    """

    def __init__(self, timestep: float, max_lag: float = 0.05, clock=time.monotonic,
                 burst: int = 1):
        self.timestep = timestep
        self.burst = burst
        self.max_lag = max_lag
        self.clock = clock
        self.dropped = 0.0
        self.start(0.0)

    def start(self, sim_time: float) -> None:
        """Anchor simulation time sim_time (s) to the wall clock now."""
        self._offset = sim_time - self.clock()

    def now(self) -> float:
        """Return the simulation time (s) that the wall clock stands at now."""
        return self.clock() + self._offset

    def lag(self, sim_time: float) -> float:
        """Return how far (s) simulation time sim_time is behind the wall clock."""
        return self.clock() + self._offset - sim_time

    def due(self, sim_time: float) -> int:
        """Return the number of steps to run now at simulation time sim_time (s)."""
        lag = self.lag(sim_time)
        if lag > self.max_lag:
            self.dropped += lag - self.max_lag
            self._offset -= lag - self.max_lag
            lag = self.max_lag
        return max(0, math.floor(lag / self.timestep + 1e-9))

    def wait(self, sim_time: float) -> float:
        """Return the wall time (s) until the last step of the burst after sim_time (s) is due."""
        span = self.burst * self.timestep
        burst_end = (math.floor(sim_time / span + 1e-9) + 1) * span
        return max(0.0, burst_end - sim_time - self.lag(sim_time))


class ActionQueue:
    """
    Actions handed to the physics thread, each run once the simulation reaches its time.

    ``put(action, due)`` from any thread: due is the simulation time (s) from
    which the action may take effect (a command received in real time: the
    time the wall clock stood at); without one it runs at the next ``run``.
    Actions run in the order put, so one not yet due holds back those behind it
    (they came in later).
    """

    def __init__(self):
        self._queue = queue.SimpleQueue()
        self._held = None  # the (due, action) taken from the queue and not yet due

    def put(self, action, due: float = -math.inf) -> None:
        """Queue a callable to run on the physics thread from simulation time due (s) on."""
        self._queue.put((due, action))

    def run(self, until: float = math.inf, timeout: float = 0.0) -> None:
        """
        Run the actions due at or before simulation time until (s), in order.

        Waits up to timeout (s of wall time) for the first action. One that is
        not due yet ends the wait when it comes in (the caller runs the steps
        before it); with one already held, the timeout is slept out.
        """
        if self._held is not None and self._held[0] > until:
            time.sleep(timeout)
            return
        deadline = time.monotonic() + timeout
        while True:
            if self._held is None:
                remaining = deadline - time.monotonic()
                try:
                    self._held = (self._queue.get(timeout=remaining) if remaining > 0
                                  else self._queue.get_nowait())
                except queue.Empty:
                    return
            if self._held[0] > until:
                return
            action, self._held = self._held[1], None
            action()
            deadline = time.monotonic()  # the rest only if already queued


class RateMeter:
    """Physics steps per wall second and real-time factor between two readings."""

    def __init__(self, clock=time.monotonic):
        self.clock = clock
        self.restart(0, 0.0)

    def restart(self, steps: int, sim_time: float) -> None:
        """Start a new interval at the given step count and simulation time (s)."""
        self._wall, self._steps, self._sim = self.clock(), steps, sim_time

    def read(self, steps: int, sim_time: float) -> tuple[float, float]:
        """Return (steps per wall second, simulation s per wall s) since restart; restart."""
        wall = max(self.clock() - self._wall, 1e-9)
        rates = (steps - self._steps) / wall, (sim_time - self._sim) / wall
        self.restart(steps, sim_time)
        return rates


class Periodic:
    """Fire once per period of simulation time: at the first call in each period since origin."""

    def __init__(self, origin: float = 0.0):
        self.restart(origin)

    def restart(self, origin: float) -> None:
        """Count the periods from ``origin`` (s) on; the next call fires."""
        self._origin, self._index = origin, None

    def due(self, sim_time: float, period: float) -> bool:
        """Whether sim_time (s) is the first call in a new period (s)."""
        index = math.floor((sim_time - self._origin) / period + 1e-9)
        due, self._index = index != self._index, index
        return due
