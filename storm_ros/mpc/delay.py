"""
The start delay of a plan: how long after its state's stamp the command takes effect.

The planner plans for that moment (storm_ros.mpc.planner.Planner.predict), so
a command that arrives late still starts where the arm will be. The delay is
a fixed number of seconds, or 'auto': a high percentile of the recently
measured state-to-command latencies (ROS clock at publication minus the
state's stamp), rounded up to whole milliseconds and capped at
``MAX_AUTO_DELAY`` (zero in lockstep, where the plan then starts from what the
sent plans command at the stamp). 'off' (None here) plans from the measured
state at its stamp, as a planner without compensation does.
"""

from collections import deque
import math

AUTO, OFF = 'auto', 'off'
MAX_AUTO_DELAY = 0.2
"""Longest automatic delay (s): beyond it the plan's start would be a guess."""


def parse_delay(text: str) -> float | str:
    """Return the fixed delay (s) of a setting, or AUTO or OFF; ValueError if unusable."""
    text = str(text).strip().lower()
    if text in (AUTO, OFF):
        return text
    try:
        seconds = float(text)
    except ValueError:
        raise ValueError(f"delay_compensation must be 'auto', 'off' or seconds, "
                         f'got {text!r}') from None
    if not 0.0 <= seconds <= 1.0:
        raise ValueError(f'delay_compensation {seconds} s is outside 0 .. 1 s')
    return seconds


def _percentile(values, percentile: float) -> float:
    """Return numpy's default (linear) percentile of a few values: 2 us against 25 us."""
    ordered = sorted(values)
    rank = percentile / 100.0 * (len(ordered) - 1)
    low = math.floor(rank)
    high = min(low + 1, len(ordered) - 1)
    return ordered[low] + (ordered[high] - ordered[low]) * (rank - low)


class DelayEstimator:
    """Start delay (s) from a setting and the latencies measured so far."""

    def __init__(self, window: int = 50, percentile: float = 90.0):
        self.percentile = percentile
        self._latencies = deque(maxlen=window)

    def add(self, latency: float) -> None:
        """Record one measured state-to-command latency (s)."""
        self._latencies.append(max(float(latency), 0.0))

    def delay(self, setting: str) -> float | None:
        """Return the seconds to plan ahead under ``setting`` ('auto', seconds); 'off': None."""
        fixed = parse_delay(setting)
        if fixed == OFF:
            return None
        if fixed != AUTO:
            return fixed
        if not self._latencies:
            return 0.0
        measured = _percentile(self._latencies, self.percentile)
        return min(math.ceil(measured * 1e3 - 1e-6) * 1e-3, MAX_AUTO_DELAY)
