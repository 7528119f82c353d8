"""A box crossing the arm's held goal in the closed-loop cell (lockstep): seen or not."""

from ros_harness import fresh_domain_id
from storm_ros.evaluation.moving import CrossingCell, experiment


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
