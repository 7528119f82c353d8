"""
Lockstep: the filter predicts with the command planned from its last output.

In lockstep the simulator steps past the tick of a state only once it holds the
command planned from that state. The same command reaches the joint-state
filter on another path (planner -> filter) and can arrive after the
simulator's next states (simulator -> filter): the filter would then predict
them with the previous command in one run and with the new one in another.
``LockstepOrder`` holds such states until the command is in, so every run
filters the same way. No ROS here: the node feeds it messages and stamps.
"""

import time


class LockstepOrder:
    """
    Hold the states that follow a published one until a command from that state is in.

    timeout: longest wall-clock wait (s) for that command. Past it (no planner,
    or its command refused) the held states go through and later ones no longer
    wait until the next command arrives; a timeout of 0 never holds anything.
    """

    def __init__(self, timeout: float, clock=time.monotonic):
        self.timeout = timeout
        self.clock = clock
        self.clear()

    def clear(self) -> None:
        """Forget stamps and held states (the simulator restarted)."""
        self._published = None  # stamp (s) of the last published state
        self._newest_command = None  # stamp (s) of the newest accepted command
        self._absent = False
        self._held = []  # states not filtered yet, in arrival order
        self._held_since = None

    def arrive(self, state) -> bool:
        """Queue one state (any object) behind the ones held; return whether it must wait."""
        if not self._held:
            self._held_since = self.clock()
        self._held.append(state)
        return len(self._held) > 1 or not self._may_pass()

    def published(self, stamp: float) -> None:
        """Note that the filter published its state stamped ``stamp`` (s)."""
        self._published = stamp

    def command(self, stamp: float) -> None:
        """Note an accepted command stamped ``stamp`` (s)."""
        self._newest_command = stamp
        self._absent = False
        self._held_since = self.clock()

    def next_state(self):
        """Return the next state the filter may take now, or None."""
        if not self._held:
            return None
        if not self._may_pass():
            if self.clock() - self._held_since <= self.timeout:
                return None
            self._absent = True
        state = self._held.pop(0)
        if self._held:  # the next one waits from now
            self._held_since = self.clock()
        return state

    def _may_pass(self) -> bool:
        if self.timeout <= 0.0 or self._absent or self._published is None:
            return True
        return (self._newest_command is not None
                and self._newest_command >= self._published - 1e-9)
