"""The bookkeeping behind /diagnostics: the log throttle and the watch on input topics."""

from storm_ros import topics
from storm_ros.nodes.diagnostics import InputWatch, LogThrottle, median_and_p95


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


def test_an_input_is_lost_after_the_timeout_and_back_with_its_next_message():
    now = [0.0]
    watch = InputWatch(0.5, clock=lambda: now[0])
    assert watch.newly_lost() == [], 'nothing is watched before its first message'
    watch.heard(topics.JOINT_STATES)
    watch.heard(topics.COMMAND)
    now[0] = 0.4
    watch.heard(topics.COMMAND)
    now[0] = 0.6
    assert watch.newly_lost() == [topics.JOINT_STATES]
    assert watch.newly_lost() == [], 'reported once'
    now[0] = 1.0
    assert watch.newly_lost() == [topics.COMMAND]
    assert watch.silence() == {topics.JOINT_STATES: 1.0, topics.COMMAND: 0.6}
    now[0] = 1.5
    assert watch.heard(topics.JOINT_STATES) == 1.5, 'silent for 1.5 s'
    assert watch.heard(topics.JOINT_STATES) is None
    assert set(watch.silence()) == {topics.COMMAND}


def test_median_and_p95_fill_the_key_and_skip_empty_windows():
    assert median_and_p95('latency_%s_ms', []) == {}
    values = median_and_p95('age_%s_ms', [1.0, 2.0, 3.0, 4.0, 100.0], digits=1)
    assert values == {'age_median_ms': '3.0', 'age_p95_ms': '80.8'}
