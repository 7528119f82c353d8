"""The whole simulated cell closed-loop: four node processes over DDS, lockstep sim time."""

import math

from conftest import load_test_data
import numpy as np
import pytest
from ros_harness import lockstep_cell
from storm_ros import topics
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.tooling.cell_monitor import CellMonitor
from storm_ros.tooling.demo import load_goals

PERIOD = MPPISettings.defaults().control_period
DETOUR = load_test_data('cell_detour.yaml')


@pytest.fixture
def cell(request, tmp_path):
    """Start a lockstep cell with per-test parameter overrides (mark ``cell_parameters``)."""
    marker = request.node.get_closest_marker('cell_parameters')
    with lockstep_cell(tmp_path / 'logs', marker.args[0] if marker else {}) as running:
        yield running


def simulator_values(monitor) -> dict:
    """Return the torque_controller's latest diagnostic values."""
    return monitor.status_values('simulator')


def contact_steps(monitor, kind: str) -> int:
    """Return the physics steps with robot contacts of ``kind`` (obstacle, self) so far."""
    monitor.wait_for(lambda: simulator_values(monitor), 30.0, 'simulator diagnostics')
    return int(simulator_values(monitor)[f'{kind}_contact_steps'])


def shortfall(monitor, goal, seconds: float) -> str:
    """Describe how far the cell is from ``goal`` and how its lockstep went (failure text)."""
    position_error, quaternion_error = monitor.goal_errors(goal)
    values = simulator_values(monitor)
    return (f'{goal["name"]}: {1e3 * position_error:.2f} mm, {quaternion_error:.3f} % after '
            f'{seconds} s; watchdog {values["watchdog_state"]}, lockstep timeouts '
            f'{values["lockstep_timeouts"]}, planner latency {monitor.planner_latency()}')


def assert_commands_within_limits(robot, monitor):
    q = np.array([c[1] for c in monitor.commands()])
    assert robot.limits.within_position(q).all()


def test_reaches_goals_around_the_obstacles(robot, cell):
    running, monitor = cell
    lean = CellMonitor(running.domain_id, motion=False)  # as scripts/bench loop watches
    try:
        for goal in load_goals():
            monitor.send_goal(goal['position'], goal['orientation'])
            reached = monitor.wait_until_reached(goal, timeout=8.0, position_tolerance=2e-3,
                                                 quaternion_tolerance=0.2)
            assert reached is not None, shortfall(monitor, goal, 8.0)
        assert contact_steps(monitor, 'obstacle') == 0
        assert contact_steps(monitor, 'self') == 0
        assert int(simulator_values(monitor)['limit_violation_steps']) == 0
        assert monitor.min_clearance_since(0.0) > 0.0
        assert_commands_within_limits(robot, monitor)
        lean.wait_until_ready(timeout=30.0, cell=running)
        _, accepted = lean.accepted_commands(0.0)
        heard = len(monitor.commands())  # later than the status: a few more, in flight
        assert 0.5 * heard < accepted <= heard + 10
        assert lean.commands() == [] and lean.ee_pose() is None and lean.sim_time() > 0.0
        assert lean.subscribers(topics.COMMAND) == 3  # the controller, the filter, ``monitor``
    finally:
        lean.close()
    assert not running.dead()


def run_detour(monitor) -> tuple[float | None, float]:
    goal = DETOUR['goal']
    monitor.send_goal(goal['position'], goal['orientation'])
    reached = monitor.wait_until_reached(goal, timeout=8.0, position_tolerance=2e-3,
                                         quaternion_tolerance=0.2)
    return reached, monitor.min_clearance_since(0.0)


def test_obstacle_across_the_path_is_avoided(cell):
    _, monitor = cell
    reached, clearance = run_detour(monitor)
    assert reached is not None, shortfall(monitor, DETOUR['goal'], 8.0)
    assert clearance > 0.0
    assert contact_steps(monitor, 'obstacle') == 0


@pytest.mark.cell_parameters({'mppi_planner': {'cost.scene_collision.mode': 'off'}})
def test_without_the_collision_cost_the_same_goal_collides(cell):
    _, monitor = cell
    _, clearance = run_detour(monitor)
    assert clearance < 0.0
    assert contact_steps(monitor, 'obstacle') > 0


def planner_values(monitor) -> dict:
    """Return the planner's latest controller diagnostic values."""
    return monitor.status_values('mppi_planner/controller')


def test_parameter_change_takes_effect_and_bad_values_are_refused(cell):
    _, monitor = cell
    goal = load_goals()[0]
    monitor.send_goal(goal['position'], goal['orientation'])
    monitor.wait_for(lambda: monitor.sim_time() > 1.0, 120.0, 'one second of motion')
    version = int(planner_values(monitor).get('settings_version', 0))
    result = monitor.set_parameters('mppi_planner', {'cost.pose.position_weight': 300.0})[0]
    assert result.successful, result.reason

    def applied():
        values = planner_values(monitor)
        return int(values.get('settings_version', 0)) > version and values
    values = monitor.wait_for(applied, 60.0, 'the new settings in the diagnostics')
    assert float(values['cost.pose.position_weight']) == 300.0
    # Sim time from the planner accepting the parameter to its first plan with it.
    delay = float(values['settings_applied_at']) - float(values['settings_accepted_at'])
    assert 0.0 <= delay <= 2 * PERIOD + 1e-6, f'applied {delay:.3f} s after acceptance'

    refused = monitor.set_parameters('mppi_planner', {'cost.pose.position_weight': -1.0})[0]
    assert not refused.successful and refused.reason
    monitor.wait_for(lambda: float(planner_values(monitor)['cost.pose.position_weight']) == 300.0,
                     30.0, 'the diagnostics to show the kept weight')
    reached = monitor.wait_until_reached(goal, timeout=8.0, position_tolerance=2e-3,
                                         quaternion_tolerance=0.2)
    assert reached is not None, shortfall(monitor, goal, 8.0)


GOVERNED = 1500  # particles: several times what fits the control period on these CPUs


GOVERNOR_FLOOR = 300  # particles: goal 0 needs more than 100 in 8 s


@pytest.mark.cell_parameters({'mppi_planner': {'num_particles': GOVERNED,
                                               'adaptive_particles': True,
                                               'min_particles': GOVERNOR_FLOOR}})
def test_rate_governor_lowers_the_particle_count_and_the_goal_is_reached(cell):
    """The governor on: the count falls to what holds the period; off: back to num_particles."""
    _, monitor = cell
    goal = load_goals()[0]
    monitor.send_goal(goal['position'], goal['orientation'])

    def in_use():
        return int(planner_values(monitor).get('particles_in_use', GOVERNED))
    lowered = monitor.wait_for(lambda: in_use() < GOVERNED / 2 and in_use(), 120.0,
                               'the governor to lower the particle count')
    assert lowered >= GOVERNOR_FLOOR
    reached = monitor.wait_until_reached(goal, timeout=8.0, position_tolerance=2e-3,
                                         quaternion_tolerance=0.2)
    assert reached is not None, shortfall(monitor, goal, 8.0) + f'; {in_use()} particles'
    assert contact_steps(monitor, 'obstacle') == 0
    result = monitor.set_parameters('mppi_planner', {'adaptive_particles': False})[0]
    assert result.successful, result.reason
    monitor.wait_for(lambda: in_use() == GOVERNED, 60.0, 'num_particles back in use')


def test_bad_goals_are_refused_and_the_last_good_goal_stays(cell):
    running, monitor = cell
    good = load_goals()[2]
    # Stamped ahead of the clock, the goal takes effect at the tick of its stamp, whenever
    # its message arrives (reproducible lockstep runs).
    stamp = round(monitor.sim_time() + 0.3, 2)
    monitor.send_goal(good['position'], good['orientation'], stamp=stamp)
    monitor.wait_for(lambda: monitor.sim_time() > stamp + 0.2, 120.0, 'motion towards the goal')
    monitor.send_goal([math.nan, 0.0, 0.3], [1.0, 0.0, 0.0, 0.0])
    monitor.send_goal([0.4, 0.0, 0.3], [0.0, 0.0, 0.0, 0.0])
    monitor.send_goal([0.4, 0.0, 0.3], [1.0, 0.0, 0.0, 0.0], frame_id='world')
    monitor.send_goal([3.0, 0.0, 0.3], [1.0, 0.0, 0.0, 0.0])
    reached = monitor.wait_until_reached(good, timeout=8.0, position_tolerance=2e-3,
                                         quaternion_tolerance=0.2)
    assert reached is not None
    assert planner_values(monitor)['goal_applied_at'] == f'{stamp:.3f}'
    log = running.processes['mppi_planner'].output()
    for reason in ('NaN or infinite', 'zero-norm quaternion', "frame 'world'", 'beyond'):
        assert reason in log, reason
