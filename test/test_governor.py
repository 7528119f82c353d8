"""The particle governor (opt-in rate governor of the planner; core, no ROS)."""

from storm_ros.mpc.governor import HEADROOM, ParticleGovernor


def test_count_follows_compute_time_between_floor_and_ceiling():
    governor = ParticleGovernor(100, 500, 0.01)
    assert governor.count == 500
    assert governor.update(0.02) and governor.count == int(500 * HEADROOM * 0.01 / 0.02)
    for _ in range(10):
        governor.update(0.05)
    assert governor.count == 100, 'never below the floor'
    assert not governor.update(0.05)
    for _ in range(40):
        governor.update(0.001)
    assert governor.count == 500, 'back up to num_particles when there is time'
    assert not governor.update(0.0075), 'near the target: unchanged'
    governor.configure(100, 300, 0.01)
    assert governor.count == 300
