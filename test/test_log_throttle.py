"""The log throttle of the fault reporter and the watchdog's transition log."""

from storm_ros.nodes.diagnostics import LogThrottle


def test_one_line_per_kind_per_period_with_the_count_held_back():
    now = [0.0]
    throttle = LogThrottle(1.0, clock=lambda: now[0])
    assert throttle.admit('braking invalid command') == ''
    assert throttle.admit('tracking command') == '', 'another kind has its own budget'
    for _ in range(9):
        now[0] += 0.1
        assert throttle.admit('braking invalid command') is None
    now[0] += 0.15
    assert throttle.admit('braking invalid command') == ' (9 more since the last report)'
    now[0] += 2.0
    assert throttle.admit('braking invalid command') == ''
