"""
Lockstep: hold the physics after a camera frame until the planner's scene is settled.

A streaming frame travels simulator -> pointcloud_filter -> mppi_planner and
becomes the planner's distance grid, which the planner uses from the first
state stamped after the frame (storm_ros.mpc.scene_schedule). If the simulator
stepped on meanwhile, which state that is would depend on how fast the
messages went. ``FrameGate`` holds the physics after each published frame
until a stamp at or after it is settled: the planner holds its grid, or the
filter reports that the frame gives no new scene (a static capture's first
frames, a frame refused or not needed). Every lockstep run then uses each grid
from the same tick. No ROS here: the node feeds it stamps (s of sim time).
"""

import time


class FrameGate:
    """
    Hold the physics after a published frame until its stamp is settled.

    timeout: longest wall-clock wait (s) for one frame; 0 never holds. Past it
    (no filter or planner answers) later frames no longer hold the physics
    until a settled stamp arrives again. ``held`` counts the frames held for,
    ``timeouts`` the waits that ran out.
    """

    def __init__(self, timeout: float, clock=time.monotonic):
        self.timeout = timeout
        self.clock = clock
        self.held = 0
        self.timeouts = 0
        self._absent = False
        self._due = None  # stamp (s) of the frame the physics waits for
        self._since = 0.0

    @property
    def waiting_for(self) -> float | None:
        """Return the stamp (s) of the frame the physics waits for, or None."""
        return self._due

    def published(self, stamp: float) -> None:
        """Note a frame stamped ``stamp`` (s): hold the physics until it is settled."""
        if not self._absent and self.timeout > 0.0:
            self._due, self._since = stamp, self.clock()
            self.held += 1

    def settled(self, stamp: float) -> None:
        """Note that every frame up to ``stamp`` (s) is settled."""
        self._absent = False
        if self._due is not None and stamp >= self._due - 1e-9:
            self._due = None

    def remaining(self) -> float:
        """
        Return the wall time (s) still to hold the physics; 0: step on.

        A wait that has run past the timeout ends here and counts in ``timeouts``.
        """
        if self._due is None:
            return 0.0
        left = self._since + self.timeout - self.clock()
        if left > 0.0:
            return left
        self._due = None
        self._absent = True
        self.timeouts += 1
        return 0.0
