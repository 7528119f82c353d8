"""StaleStateWatch: a timer finds a stopped stream, the first fresh state ends it."""

from storm_ros.mpc.stale_state import StaleStateWatch


def test_a_fresh_state_ends_staleness_while_the_clock_stands():
    clock = [1.0]
    watch = StaleStateWatch(lambda: clock[0])
    assert not watch.check(0.05) and not watch.stale, 'nothing heard yet'
    assert not watch.heard(1.0, 0.05)
    clock[0] = 1.2  # the stream stops, the clock runs on
    assert watch.check(0.05) and watch.stale
    assert not watch.check(0.05), 'no change'
    assert not watch.heard(1.1, 0.05) and watch.stale, 'a late state is still stale'
    assert watch.heard(1.2, 0.05) and not watch.stale, 'no timer needed'
    assert watch.last == 1.2
    watch.clear()
    assert watch.last is None and not watch.stale


def test_the_timer_alone_also_ends_staleness():
    clock = [2.0]
    watch = StaleStateWatch(lambda: clock[0])
    watch.heard(1.0, 0.05)
    assert watch.check(0.05) and watch.stale
    clock[0] = 1.01  # e.g. a state heard just before the clock went back
    assert watch.check(0.05) and not watch.stale
