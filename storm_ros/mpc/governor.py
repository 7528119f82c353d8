"""
Rate governor: the particle count that holds the control period (opt-in, no ROS).

After every plan the measured compute time moves the count: above the
control period it shrinks in proportion (with some headroom), well below it
it grows by a tenth, always between ``floor`` and ``ceiling`` (the
num_particles parameter). The count changes only by at least ``MIN_CHANGE``
of itself, so the worker is not sent new settings for every plan.
"""

import math

HEADROOM = 0.8
"""Share of the control period the governor aims the compute time at."""
MIN_CHANGE = 0.05


class ParticleGovernor:
    """Particle count between floor and ceiling from measured compute times (s)."""

    def __init__(self, floor: int, ceiling: int, period: float):
        self.floor, self.ceiling, self.period = floor, max(floor, ceiling), period
        self.count = self.ceiling

    def configure(self, floor: int, ceiling: int, period: float) -> None:
        """Take new bounds and period; the count stays, clamped to the bounds."""
        self.floor, self.ceiling, self.period = floor, max(floor, ceiling), period
        self.count = min(max(self.count, self.floor), self.ceiling)

    def update(self, compute_time: float) -> bool:
        """Fold in one plan's compute time (s); return whether the count changed."""
        target = HEADROOM * self.period
        if compute_time > target:
            wanted = math.floor(self.count * target / compute_time)
        elif compute_time < 0.5 * target:
            wanted = math.ceil(self.count * 1.1)
        else:
            return False
        wanted = min(max(wanted, self.floor), self.ceiling)
        if abs(wanted - self.count) < max(1, MIN_CHANGE * self.count) and wanted not in (
                self.floor, self.ceiling):
            return False
        changed = wanted != self.count
        self.count = wanted
        return changed
