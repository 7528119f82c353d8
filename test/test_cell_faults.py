"""
Each cell node killed (SIGKILL) mid-motion and restarted, in one lockstep cell.

The others keep running and name the inputs they lost in /diagnostics; the arm
brakes within its limits where its commands stop; after the restart the cell
reaches its goal without a contact or a limit violation. The tests share one
cell (module fixture) and leave it whole: a killed node is always restarted.
The cell runs on UDP only (storm_ros.tooling.cell_launcher.UDP_ONLY): with Fast DDS's shared
memory a restarted node is sometimes never heard from again.
"""

import time

import pytest
from ros_harness import lockstep_cell
from storm_ros import topics
from storm_ros.nodes.diagnostics import INPUT_CHECK_PERIOD, INPUT_TIMEOUT
from storm_ros.tooling.cell_launcher import Cell, UDP_ONLY
from storm_ros.tooling.demo import load_goals

FILTERED = topics.FILTERED_JOINT_STATES
LOST_INPUTS = {
    'torque_controller': {('/joint_state_filter', topics.JOINT_STATES),
                          ('/pointcloud_filter', FILTERED), ('/mppi_planner', FILTERED)},
    'joint_state_filter': {('/mppi_planner', FILTERED), ('/pointcloud_filter', FILTERED),
                           ('/torque_controller', topics.COMMAND)},
    'pointcloud_filter': set(),  # the static scene is latched: the planner keeps its grid
    'mppi_planner': {('/torque_controller', topics.COMMAND),
                     ('/joint_state_filter', topics.COMMAND)},
}
"""For each node killed: (diagnostic status, topic) of every input the others lose."""
REPORT_DUE = INPUT_TIMEOUT + INPUT_CHECK_PERIOD
"""Wall time (s) from a kill to the loss reports."""
REPORT_WAIT = 5.0
"""Wall time (s) the test waits for the loss reports (slack for a loaded machine)."""


@pytest.fixture(scope='module')
def cell(tmp_path_factory):
    with lockstep_cell(tmp_path_factory.mktemp('fault_logs'), env=UDP_ONLY) as running:
        yield running


def simulator(monitor) -> dict:
    return monitor.status_values('simulator')


def assert_safe(monitor) -> None:
    """No joint-limit violation and no contact so far in this simulator's run."""
    values = simulator(monitor)
    for counter in ('limit_violation_steps', 'obstacle_contact_steps', 'self_contact_steps'):
        assert int(values[counter]) == 0, counter


def log_tails(running: Cell, lines: int = 15) -> str:
    """Return the last lines of every node's log (a failure's record: pytest prunes tmp)."""
    return '\n'.join(f'--- {name}\n' + '\n'.join(process.output().splitlines()[-lines:])
                     for name, process in running.processes.items())


def wait_for_losses(monitor, expected: set, since: float) -> dict:
    """Wait until every (status, topic) of ``expected`` was reported lost; return when."""
    def all_reported():
        reports = monitor.losses_reported(since)
        return expected <= set(reports) and reports
    return monitor.wait_for(all_reported, REPORT_WAIT, f'the losses {sorted(expected)}')


def test_the_loss_report_is_due_within_one_second():
    assert REPORT_DUE <= 1.0


@pytest.mark.parametrize('node, goal_index', [
    ('mppi_planner', 1), ('joint_state_filter', 2), ('pointcloud_filter', 3),
    ('torque_controller', 0)])
def test_a_killed_node_is_reported_and_a_restart_recovers(cell, node, goal_index):
    running, monitor = cell
    goal = load_goals()[goal_index]
    monitor.send_goal_until_accepted(goal['position'], goal['orientation'])
    moving_from = monitor.sim_time()
    monitor.wait_for(lambda: monitor.sim_time() > moving_from + 0.3, 120.0, 'motion')
    assert_safe(monitor)
    scenes = monitor.scene_clouds()
    killed_at = time.monotonic()
    running.kill(node)
    try:
        expected = LOST_INPUTS[node]
        reports = wait_for_losses(monitor, expected, killed_at) if expected else {}
        delays = {key: round(at - killed_at, 2) for key, at in reports.items()}
        print(f'{node} killed: loss reported after {delays} s')
        if node in ('mppi_planner', 'joint_state_filter'):
            monitor.wait_for(lambda: simulator(monitor)['watchdog_state'] == 'holding',
                             120.0, 'the arm to brake and hold')
            assert_safe(monitor)
        if node == 'pointcloud_filter':
            time.sleep(REPORT_DUE + 1.0)
            assert not monitor.losses_reported(killed_at), 'nothing the others need is lost'
            assert simulator(monitor)['watchdog_state'] == 'tracking'
        if node == 'torque_controller':
            time.sleep(INPUT_TIMEOUT)
            commands = len(monitor.commands())
            time.sleep(1.0)
            assert len(monitor.commands()) == commands, 'the planner stops commanding'
    finally:
        running.start(node, Cell.time_parameters(node, lockstep=True))
    restarted_at = time.monotonic()
    if node == 'torque_controller':
        monitor.wait_for(lambda: monitor.sim_time() < moving_from, 120.0, 'the new clock')

        def new_simulator_tracking() -> bool:
            # The dead simulator's last status stays until the new one reports, and it may
            # predate moving_from: only a status no later than the new clock is the new one's.
            values = simulator(monitor)
            return (values.get('watchdog_state') == 'tracking'
                    and float(values['sim_time']) <= min(monitor.sim_time() + 0.1, moving_from))
        monitor.wait_for(new_simulator_tracking, 120.0, 'the new simulator to follow commands')
        print(f'restarted controller tracking after {time.monotonic() - restarted_at:.1f} s')
    if node == 'pointcloud_filter':
        try:
            monitor.wait_for_scene(120.0, after=scenes)  # the scene captured again
        except TimeoutError as exc:
            raise AssertionError(f'{exc}: the filter says '
                                 f'{monitor.status_values("/pointcloud_filter")}\n'
                                 f'{log_tails(running)}') from exc
    monitor.send_goal_until_accepted(goal['position'], goal['orientation'], 240.0)
    # From wherever the arm braked (it depends on the machine's pace): more time than a
    # fresh cell's reaching test gives.
    reached = monitor.wait_until_reached(goal, timeout=12.0, position_tolerance=2e-3,
                                         quaternion_tolerance=0.2)
    assert reached is not None, (f'{goal["name"]}: {monitor.goal_errors(goal)}; '
                                 f'{monitor.status_values("mppi_planner/controller")}; '
                                 f'{simulator(monitor)}\n{log_tails(running)}')
    print(f'{node} restarted: goal reached {time.monotonic() - restarted_at:.1f} s later')
    assert_safe(monitor)
    assert not running.dead()
