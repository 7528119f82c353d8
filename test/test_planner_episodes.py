"""
Episodes: after a reset the planner starts over, so an episode does not depend on the one before.

Core only (no ROS): the Planner in closed loop with the MuJoCo cell, the
lockstep cell's loop without the middleware. An evaluation resets the arm
before every goal (issue 19, item 1: the same trial gave 0.25-1.93 mm in
different places of runs while the planner carried its warm start over).
"""

import numpy as np
from storm_ros.data import load_yaml
from storm_ros.mpc.mppi_settings import CollisionSettings, MPPISettings
from storm_ros.mpc.planner import Planner
from storm_ros.settings import updated
from storm_ros.sim.simulated_cell import SimulatedCell
from storm_ros.tooling.demo import load_goals

FAR_GOAL = load_yaml('config/table2_goals.yaml')['goals'][0]
"""Episode A: 0.84 m and 105 deg from the ready pose, so the reset is a jump."""
GOAL = load_goals()[0]
"""Episode B, planned after a hold of HOLD s."""
HOLD, SECONDS = 0.1, 1.2


def make_planner(robot, **settings) -> Planner:
    mppi = updated(MPPISettings.defaults(), {
        'num_particles': 100, 'cost.self_collision.model': 'none',
        'cost.scene_collision.mode': 'off', **settings}, start_up=True)
    return Planner(mppi, CollisionSettings.defaults(), robot)


def run_episode(planner, cell, goal, seconds: float) -> list:
    """Reset the cell, hold HOLD s, then plan for ``goal``; return the commands' positions."""
    cell.reset()
    period = planner.controller.settings.control_period
    qdd, positions = np.zeros(cell.robot.dof), []
    for tick in range(round((HOLD + seconds) / period)):
        if tick == round(HOLD / period):
            planner.set_goal(goal['position'], goal['orientation'])
        stamp = cell.time
        q, qd = cell.simulator.measure()
        plan = planner.step(stamp, q, qd, qdd)
        qdd = plan.qdd
        command = plan.command(stamp)
        cell.submit(command)
        positions.append(command.position)
        while cell.time < stamp + period - 1e-9:
            cell.step()
    return positions


def episode_after_another(robot, **settings) -> tuple[list, list]:
    """Return episode B's commands in a fresh cell and after episode A in another."""
    fresh = run_episode(make_planner(robot, **settings), SimulatedCell.from_files(robot), GOAL,
                        SECONDS)
    planner, cell = make_planner(robot, **settings), SimulatedCell.from_files(robot)
    run_episode(planner, cell, FAR_GOAL, 1.5)
    assert np.abs(cell.simulator.position - robot.ready).max() > 0.5, 'episode A moved far'
    return fresh, run_episode(planner, cell, GOAL, SECONDS)


def test_an_episode_after_another_plans_as_in_a_fresh_cell(robot):
    fresh, later = episode_after_another(robot)
    difference = np.abs(np.array(fresh) - np.array(later)).max()
    # The stamps differ (the later episode starts 1.6 s on), and so does the rounding of
    # time differences: the one source left (measured 3.6e-15 rad), bounded here.
    assert difference < 1e-9, f'commands differ by up to {difference:.3g} rad'
    assert np.abs(fresh[-1] - fresh[0]).max() > 0.05, 'episode B moved the arm'


def test_without_the_restart_the_episode_before_changes_the_plans(robot):
    fresh, later = episode_after_another(robot, restart_threshold=10.0)
    assert np.abs(np.array(fresh) - np.array(later)).max() > 1e-2


def test_a_state_off_the_plan_restarts_and_holds_until_the_next_goal(robot):
    planner, zeros = make_planner(robot), np.zeros(robot.dof)
    planner.set_goal(GOAL['position'], GOAL['orientation'])
    first = planner.step(0.0, robot.ready, zeros, zeros)
    assert not first.restarted and not first.holding
    moved = robot.ready + 0.6 * np.eye(robot.dof)[3]
    plan = planner.step(0.01, moved, zeros, zeros + 1.0)
    assert plan.restarted and plan.holding and len(planner.sent) == 1
    position, _ = robot.ee_pose(moved)
    np.testing.assert_allclose(planner.controller.goal_position, position)
    assert not planner.step(0.02, moved, zeros, zeros).restarted


def test_a_goal_given_just_before_the_jump_belongs_to_the_new_episode(robot):
    planner, zeros = make_planner(robot), np.zeros(robot.dof)
    planner.step(0.0, robot.ready, zeros, zeros)
    planner.set_goal(GOAL['position'], GOAL['orientation'])
    plan = planner.step(0.01, robot.ready + 0.6, zeros, zeros)
    assert plan.restarted and not plan.holding
    np.testing.assert_allclose(planner.controller.goal_position, GOAL['position'])
