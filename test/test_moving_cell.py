"""A box crossing the arm's goal in the closed-loop cell (lockstep): seen or not, reproducible."""

import numpy as np
from ros_harness import fresh_domain_id
from storm_ros.tooling.evaluation.moving import CrossingCell, experiment, moving_scene

REPEATED_GOAL_STAMP = 1.0  # s of sim time
REPEATED_FROM, REPEATED_UNTIL = 0.5, 2.5  # s of sim time: the monitor may join after 0
CLOSE_BY = 0.1  # m: the box comes this close to the arm's spheres, so the scene matters


def test_a_crossing_box_is_avoided_when_the_scene_streams_and_hits_the_arm_when_not(tmp_path):
    # Issue 19, item 5, at the package scene's speed (0.3 m/s). First the paper's static
    # scene: the filter captures the box at rest at start-up, so the planner never sees
    # it move. Then the streaming filter of config/moving_obstacle.yaml.
    goal = experiment()['goals'][0]
    crossing = CrossingCell(fresh_domain_id(), log_dir=tmp_path / 'logs',
                            parameters={'pointcloud_filter': {'mode': 'static'}})
    try:
        crossing.start()
        unseen = crossing.cross(goal, settle=0.2)
        result = crossing.monitor.set_parameters('pointcloud_filter', {'mode': 'streaming'})[0]
        assert result.successful, result.reason
        seen = crossing.cross(goal, settle=5.0)
    finally:
        crossing.close()
    assert unseen.contact_steps > 100 and unseen.min_clearance_mm < -10.0, unseen
    assert seen.contact_steps == 0, seen
    assert seen.reached_after_s <= 5.0, f'the goal is held again once the box passed: {seen}'
    assert 0.0 <= seen.scene_age_median_ms < 1e3, 'the planner reports its scene latency'


def commands_of_a_crossing(scene, log_dir) -> tuple[dict[float, np.ndarray], float, dict]:
    """
    Run a fresh lockstep cell of ``scene`` to a goal stamped ahead while the box crosses.

    Return {stamp: q} of the commands from REPEATED_FROM to REPEATED_UNTIL, the
    smallest sphere clearance to the obstacles (m) and the simulator's diagnostics.
    """
    goal = experiment()['goals'][0]
    crossing = CrossingCell(fresh_domain_id(), scene, log_dir)
    monitor = crossing.monitor
    try:
        crossing.start()
        monitor.send_goal(goal['position'], goal['orientation'], stamp=REPEATED_GOAL_STAMP)
        monitor.wait_for(lambda: monitor.sim_time() > REPEATED_UNTIL, 300.0,
                         f'sim time {REPEATED_UNTIL} s')
        applied = monitor.wait_for(
            lambda: monitor.status_values('mppi_planner/controller').get('goal_applied_at'),
            10.0, 'the goal to take effect')
        assert applied == f'{REPEATED_GOAL_STAMP:.3f}'
        return ({stamp: q for stamp, q in monitor.commands()
                 if REPEATED_FROM <= stamp <= REPEATED_UNTIL},
                monitor.min_clearance_since(REPEATED_FROM), monitor.status_values('simulator'))
    finally:
        crossing.close()


def test_two_lockstep_runs_of_a_crossing_box_send_the_same_commands(tmp_path):
    # Issue 19, item 1: the goal takes effect at its stamp, the joint-state filter predicts
    # with the command planned from its last output (lockstep_wait), and the simulator holds
    # the physics after each camera frame until the planner holds its grid, which it uses
    # from the first state after the frame (frame_gate, scene_schedule): however the
    # messages race. The streaming filter gives a new grid from every frame (15 Hz).
    scene = moving_scene(tmp_path / 'crossing.yaml', position=[0.45, 0.35, 0.5],
                         motion_end=[0.45, -0.35, 0.5], motion_start=1.0, speed=0.5)
    (first, clearance, simulator), (second, _, _) = (
        commands_of_a_crossing(scene, tmp_path / f'run{i}') for i in range(2))
    assert len(first) > 150 and first.keys() == second.keys()
    differing = [stamp for stamp in first if not np.array_equal(first[stamp], second[stamp])]
    assert not differing, (
        f'{len(differing)} commands differ, the first at {min(differing)} s, by up to '
        f'{max(np.abs(first[s] - second[s]).max() for s in differing):.3g} rad; simulator: '
        f'{simulator}')
    assert np.abs(first[max(first)] - first[min(first)]).max() > 0.05, 'the goal moved the arm'
    assert clearance < CLOSE_BY, f'the box passed {clearance:.3f} m from the arm'
    assert int(simulator['lockstep_frames_held']) > 30, simulator
