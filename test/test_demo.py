"""The demo's report helpers (the closed-loop demo itself runs in test_cell's cell tests)."""

from storm_ros.tooling.demo import stale_command_hint


def test_a_realtime_run_with_mostly_stale_commands_says_why():
    values = {'commands_stale': '180', 'commands_accepted': '20',
              'command_latency_median_ms': '98.50'}
    hint = stale_command_hint(values)
    assert '180 of 200' in hint and '98.50 ms' in hint and '--lockstep' in hint


def test_no_hint_while_most_commands_arrive_in_time():
    assert stale_command_hint({'commands_stale': '3', 'commands_accepted': '900'}) is None
    assert stale_command_hint({}) is None
