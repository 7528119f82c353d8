"""CommandGate: the physics waits at each tick for its command, and a silent planner is absent."""

import pytest
from storm_ros.sim.command_gate import CommandGate


def test_a_tick_waits_the_start_up_timeout_first_then_the_shorter_one(wall_clock):
    gate = CommandGate(timeout=0.5, startup_timeout=30.0, clock=wall_clock)
    assert gate.remaining(0.0, started=False, well_formed=0) == 30.0
    wall_clock.now = 10.0
    assert gate.remaining(0.0, started=False, well_formed=0) == 20.0, 'the same tick: one wait'
    assert gate.remaining(0.01, started=True, well_formed=1) == 0.5, 'a new tick: a new wait'
    wall_clock.now = 10.2
    assert gate.remaining(0.01, started=True, well_formed=1) == pytest.approx(0.3)
    assert gate.timeouts == 0 and not gate.planner_absent


def test_a_wait_that_runs_out_makes_the_planner_absent_until_a_new_command(wall_clock):
    gate = CommandGate(timeout=0.5, startup_timeout=30.0, clock=wall_clock)
    gate.remaining(0.01, started=True, well_formed=7)
    wall_clock.now = 0.6
    assert gate.remaining(0.01, started=True, well_formed=7) == 0.0
    assert gate.timeouts == 1 and gate.planner_absent
    gate.commands(7)
    assert gate.planner_absent, 'no command since the timeout: still absent'
    gate.commands(8)
    assert not gate.planner_absent
    assert gate.remaining(0.5, started=True, well_formed=8) == pytest.approx(0.5), (
        'it waits at ticks again')


def test_a_changed_timeout_applies_to_the_wait_under_way(wall_clock):
    gate = CommandGate(timeout=5.0, startup_timeout=30.0, clock=wall_clock)
    gate.remaining(0.01, started=True, well_formed=1)
    wall_clock.now = 1.0
    gate.timeout = 0.5
    assert gate.remaining(0.01, started=True, well_formed=1) == 0.0 and gate.timeouts == 1
