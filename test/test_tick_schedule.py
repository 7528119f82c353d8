"""TickSchedule: the planner's choice of states, its re-sends and its control-period check."""

from storm_ros.mpc.tick_schedule import OFF_TICK_WAIT, PLAN, RESEND, SKIP, TickSchedule


def states_at(schedule: TickSchedule, stamps, planned=None) -> list[str]:
    """Classify each stamp (s); start a plan where one is due, as the node does."""
    actions = []
    for stamp in stamps:
        action = schedule.classify(stamp, planned)
        if action == PLAN:
            schedule.started(stamp)
            planned = stamp
        actions.append(action)
    return actions


def test_the_first_state_of_each_tick_starts_a_plan():
    schedule = TickSchedule(0.01)
    stamps = [1.000, 1.001, 1.009, 1.0101, 1.012, 1.02, 1.035]
    assert states_at(schedule, stamps) == [PLAN, SKIP, SKIP, PLAN, SKIP, PLAN, PLAN]
    assert abs(schedule.next_tick - 1.04) < 1e-9


def test_a_refused_plan_stays_due_and_its_overrun_is_counted_once():
    schedule = TickSchedule(0.01)
    tick = schedule.next_tick
    assert schedule.classify(1.0, None) == PLAN
    schedule.started(1.0)
    schedule.refused(tick)
    assert schedule.classify(1.001, None) == PLAN, 'the worker takes the next state instead'
    assert schedule.first_overrun(1.01) and not schedule.first_overrun(1.01)
    assert schedule.first_overrun(1.02)


def test_a_re_sent_state_of_the_last_plan_has_its_command_sent_again():
    schedule = TickSchedule(0.01)
    assert states_at(schedule, [1.0, 1.0, 1.0]) == [PLAN, RESEND, RESEND]


def test_a_state_re_sent_between_two_ticks_is_named_once():
    """The simulator waits at 1.01 s; a planner at 0.02 s never plans from it."""
    slower = TickSchedule(0.02)
    assert states_at(slower, [1.00, 1.005, 1.01, 1.01, 1.01]) == [
        PLAN, SKIP, SKIP, OFF_TICK_WAIT, SKIP]
    same = TickSchedule(0.01)
    assert OFF_TICK_WAIT not in states_at(same, [1.00, 1.005, 1.01, 1.01, 1.01])


def test_a_repeated_state_on_a_tick_of_the_planner_is_no_mismatch():
    """While the plan of a tick is still in the worker, its state may come again."""
    schedule = TickSchedule(0.01)
    schedule.classify(1.0, None)
    schedule.started(1.0)
    assert [schedule.classify(1.0, 0.99) for _ in range(3)] == [SKIP, SKIP, SKIP]


def test_clear_forgets_the_ticks():
    schedule = TickSchedule(0.01)
    states_at(schedule, [5.0])
    schedule.clear()
    assert schedule.classify(0.0, None) == PLAN, 'after the clock went back'
