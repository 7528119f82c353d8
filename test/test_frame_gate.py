"""FrameGate and SceneSchedule: a streamed frame's grid is used from the same tick in every run."""

import pytest
from storm_ros.mpc.scene_schedule import SceneSchedule
from storm_ros.sim.frame_gate import FrameGate


def test_a_frame_holds_the_physics_until_its_stamp_is_settled(wall_clock):
    gate = FrameGate(timeout=2.0, clock=wall_clock)
    assert gate.remaining() == 0.0, 'no frame yet: nothing holds'
    gate.published(0.067)
    wall_clock.now = 0.5
    assert gate.remaining() == 1.5 and gate.waiting_for == 0.067
    gate.settled(0.0)
    assert gate.remaining() > 0.0, 'an older frame settled does not release it'
    gate.settled(0.067)
    assert gate.remaining() == 0.0 and gate.waiting_for is None
    assert (gate.held, gate.timeouts) == (1, 0)


def test_after_a_timeout_frames_hold_again_only_once_one_is_settled(wall_clock):
    gate = FrameGate(timeout=2.0, clock=wall_clock)
    gate.published(0.067)
    wall_clock.now = 2.1
    assert gate.remaining() == 0.0 and gate.timeouts == 1
    gate.published(0.133)
    assert gate.remaining() == 0.0, 'nobody answers: the next frame does not hold'
    gate.settled(0.133)
    gate.published(0.2)
    assert gate.remaining() == pytest.approx(2.0), 'answers are back: frames hold again'
    assert gate.held == 2


def test_a_zero_timeout_never_holds(wall_clock):
    gate = FrameGate(timeout=0.0, clock=wall_clock)
    gate.published(0.067)
    assert gate.remaining() == 0.0 and (gate.held, gate.timeouts) == (0, 0)


def test_a_grid_waits_for_the_first_state_after_its_cloud():
    scenes = SceneSchedule()
    scenes.offer(0.2, 'grid 0.2', newest_state=0.2)
    assert scenes.due(0.2) is None, 'the state of its own frame plans without it'
    scenes.offer(0.267, 'grid 0.267', newest_state=0.26)
    assert scenes.due(0.21) == (0.2, 'grid 0.2')
    assert scenes.due(0.26) is None
    assert scenes.due(0.27) == (0.267, 'grid 0.267')
    assert scenes.due(0.28) is None, 'each grid is handed over once'


def test_several_ready_grids_give_the_newest():
    scenes = SceneSchedule()
    for stamp in (0.1, 0.2, 0.3):
        scenes.offer(stamp, f'grid {stamp}', newest_state=stamp)
    assert scenes.due(0.25) == (0.2, 'grid 0.2')
    assert scenes.flush() == (0.3, 'grid 0.3') and scenes.due(1.0) is None


def test_a_grid_before_any_state_or_from_an_earlier_clock_run_is_used_at_once():
    scenes = SceneSchedule(max_lead=1.0)
    scenes.offer(0.0, 'latched', newest_state=None)
    assert scenes.due(0.0)[1] == 'latched'
    scenes.offer(50.0, 'old run', newest_state=2.0)
    assert scenes.due(2.01)[1] == 'old run'
