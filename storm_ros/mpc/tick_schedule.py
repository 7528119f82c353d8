"""
Which filtered joint states the planner plans from: the first one of each control tick.

Control ticks are the multiples of ``period`` (s) on the ROS clock (sim time in
the simulated cell). A state stamped at or after the next tick starts a plan.
An earlier state is skipped, except in lockstep: the simulator re-sends the
state of a tick while it waits for that tick's command, so a state repeating
the stamp of the last plan has its command sent again (it may have been lost),
and a state repeated between this planner's ticks means the simulator waits
at a tick this planner never plans from: their control periods differ. No ROS
here: the node feeds it stamps.
"""

import math

STAMP_TOLERANCE = 1e-6
"""Stamps (s) this close are the same time."""
PLAN = 'plan'
RESEND = 'resend'
SKIP = 'skip'
OFF_TICK_WAIT = 'off-tick wait'


class TickSchedule:
    """The next control tick, and what a state stamped before it means."""

    def __init__(self, period: float):
        self.period = period
        self.clear()

    def clear(self) -> None:
        """Forget the ticks (the clock went back)."""
        self.next_tick = -math.inf
        self._skipped = None  # stamp (s) of the last state skipped
        self._reported = False  # whether its repeat was reported
        self._overrun_tick = None

    def on_tick(self, stamp: float) -> bool:
        """Whether ``stamp`` (s) is a multiple of the period."""
        ticks = stamp / self.period
        return abs(ticks - round(ticks)) * self.period < STAMP_TOLERANCE

    def classify(self, stamp: float, planned: float | None) -> str:
        """
        Return what to do with a state stamped ``stamp`` (s).

        planned: stamp (s) of the state the last plan came from, None without
        one. PLAN: start a plan (then ``started``); RESEND: send the last plan's
        command again; OFF_TICK_WAIT: a repeated state between two ticks (the
        first repeat of each stamp only); SKIP: nothing to do.
        """
        if stamp + STAMP_TOLERANCE >= self.next_tick:
            return PLAN
        if planned is not None and abs(planned - stamp) < STAMP_TOLERANCE:
            return RESEND
        if self._skipped is None or abs(self._skipped - stamp) >= STAMP_TOLERANCE:
            self._skipped, self._reported = stamp, False
            return SKIP
        if self._reported or self.on_tick(stamp):
            return SKIP
        self._reported = True
        return OFF_TICK_WAIT

    def started(self, stamp: float) -> None:
        """Note a plan from the state stamped ``stamp`` (s): the next tick follows it."""
        self.next_tick = (math.floor(stamp / self.period + STAMP_TOLERANCE) + 1) * self.period

    def refused(self, tick: float) -> None:
        """Keep ``tick`` (s) due: the worker could not take its plan."""
        self.next_tick = tick

    def first_overrun(self, tick: float) -> bool:
        """Note that the busy worker missed ``tick`` (s); return whether it is the first time."""
        first = tick != self._overrun_tick
        self._overrun_tick = tick
        return first
