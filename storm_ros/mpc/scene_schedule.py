"""
Which scene grid a plan uses: the newest one whose cloud is older than the state.

A grid that arrives while the planner works on the state of its own camera
frame (or an earlier one) waits for the first state stamped after that frame.
With the lockstep simulator holding its physics until the grid is in
(storm_ros.sim.frame_gate), every run thus uses each grid from the same tick.
Stamps are seconds on the ROS clock (sim time in the simulated cell). No ROS
here: the planner node feeds it grids and state stamps.
"""

SCENE_MAX_LEAD = 1.0
"""A cloud stamped this far (s) ahead of the newest state is from an earlier clock run
(e.g. the filter's latched scene after the simulator restarted): it is used at once."""


class SceneSchedule:
    """Grids (any object) waiting for a state stamped after their cloud."""

    def __init__(self, max_lead: float = SCENE_MAX_LEAD):
        self.max_lead = max_lead
        self._waiting = []  # (cloud stamp s, grid), oldest first

    def offer(self, stamp: float, grid, newest_state: float | None) -> None:
        """
        Queue a grid from the cloud stamped ``stamp`` (s).

        newest_state: stamp (s) of the newest joint state, None before the
        first (the grid is then used by the first state). Grids from clouds
        stamped after this one are dropped (their clock run ended).
        """
        if newest_state is None or stamp > newest_state + self.max_lead:
            stamp = -float('inf')
        self._waiting = [item for item in self._waiting if item[0] < stamp]
        self._waiting.append((stamp, grid))

    def due(self, state_stamp: float):
        """Return (cloud stamp, grid) for a plan from ``state_stamp`` (s), or None if unchanged."""
        ready = [item for item in self._waiting if item[0] < state_stamp - 1e-6]
        if not ready:
            return None
        self._waiting = self._waiting[len(ready):]
        return ready[-1]

    def flush(self):
        """Return the newest waiting (cloud stamp, grid) and forget every one (clock reset)."""
        newest = self._waiting[-1] if self._waiting else None
        self._waiting = []
        return newest
