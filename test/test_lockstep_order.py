"""LockstepOrder: states after a published one wait for the command planned from it."""

from storm_ros.estimation.lockstep_order import LockstepOrder


def drain(order) -> list:
    states = []
    while (state := order.next_state()) is not None:
        states.append(state)
    return states


def test_states_after_a_published_one_wait_for_its_command(wall_clock):
    order = LockstepOrder(timeout=0.5, clock=wall_clock)
    order.arrive(0.0)
    assert drain(order) == [0.0], 'nothing published yet: nothing waits'
    order.published(0.0)
    assert order.arrive(0.001) and order.arrive(0.002), 'both must wait'
    wall_clock.now = 0.4
    assert drain(order) == []
    order.command(0.0)
    assert drain(order) == [0.001, 0.002], 'in arrival order'


def test_an_older_command_does_not_release_them(wall_clock):
    order = LockstepOrder(timeout=0.5, clock=wall_clock)
    order.command(0.0)
    order.published(0.01)
    order.arrive(0.011)
    order.command(0.0)
    assert drain(order) == []
    order.command(0.01)
    assert drain(order) == [0.011]


def test_without_a_command_they_go_through_after_the_timeout_and_no_longer_wait(wall_clock):
    order = LockstepOrder(timeout=0.5, clock=wall_clock)
    order.published(0.0)
    order.arrive(0.001)
    wall_clock.now = 0.6
    order.arrive(0.002)
    assert drain(order) == [0.001, 0.002]
    order.published(0.01)  # planner absent: later ticks do not wait
    order.arrive(0.011)
    assert drain(order) == [0.011]
    order.command(0.005)  # a command is back: the next published state waits again
    order.published(0.02)
    order.arrive(0.021)
    assert drain(order) == []


def test_a_zero_timeout_never_holds_a_state(wall_clock):
    order = LockstepOrder(timeout=0.0, clock=wall_clock)
    order.published(0.0)
    assert not order.arrive(0.001)
    assert drain(order) == [0.001]
