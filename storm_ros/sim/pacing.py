"""Wall-clock pacing of fixed physics steps and the achieved-rate meter (no ROS)."""

import math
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
