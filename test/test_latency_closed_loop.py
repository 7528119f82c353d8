"""
Planner + MuJoCo cell closed loop with an emulated command latency (core, no ROS).

The loop of the lockstep cell without the middleware: at every control tick
the planner plans from the measured state, its command reaches the torque
controller ``latency`` later (SimulatedCell.latency, the torque_controller's
lockstep_latency), the physics runs on in between.
"""

import numpy as np
import pytest
from storm_ros.mpc.mppi_settings import CollisionSettings, MPPISettings
from storm_ros.mpc.planner import Planner
from storm_ros.settings import updated
from storm_ros.sim.simulated_cell import SimulatedCell
from storm_ros.tooling.demo import load_goals

GOAL = load_goals()[0]
"""Between the obstacles, 0.35 m from the ready pose (the collision costs are off here and
the path is free)."""
SECONDS = 4.0


def reach(robot, goal, latency: float, delay: float | None) -> dict:
    """Run SECONDS of closed loop; return the EE distance to the goal per tick and counters."""
    settings = updated(MPPISettings.defaults(), {
        'num_particles': 200, 'cost.self_collision.model': 'none',
        'cost.scene_collision.mode': 'off'}, start_up=True)
    planner = Planner(settings, CollisionSettings.defaults(), robot)
    planner.controller.set_goal(goal['position'], goal['orientation'])
    cell = SimulatedCell.from_files(robot)
    cell.latency = latency
    qdd, distance = np.zeros(robot.dof), []
    for _ in range(round(SECONDS / settings.control_period)):
        stamp = cell.time
        q, qd = cell.simulator.measure()
        plan = planner.step(stamp, q, qd, qdd, delay)
        qdd = plan.qdd
        cell.submit(plan.command(stamp))
        for _ in range(cell.steps_per_tick):
            cell.step()
        position, _ = planner.robot.ee_pose(cell.simulator.arm_position)
        distance.append(np.linalg.norm(position - goal['position']))
    return {'distance': np.array(distance), 'start_errors': cell.start_errors(),
            **cell.counters}


@pytest.mark.parametrize('latency', [0.06, 0.12])
def test_compensated_delay_reaches_the_goal(robot, one_thread, latency):
    run = reach(robot, GOAL, latency, delay=latency)
    assert run['distance'][-1] < 2e-3, f'{1e3 * run["distance"][-1]:.2f} mm'
    assert run['rejected'] == 0 and run['limit_violation'] == 0
    assert run['obstacle_contact'] == 0 and run['self_contact'] == 0
    errors = run['start_errors']
    print(f'latency {latency} s: start error median {1e6 * np.median(errors):.0f} um, '
          f'p95 {1e6 * np.percentile(errors, 95):.0f} um')
    assert np.percentile(errors, 95) < 1e-3, 'each plan starts where the arm is'


def test_without_compensation_a_latency_of_120_ms_fails(robot, one_thread):
    run = reach(robot, GOAL, 0.12, delay=None)
    print(f'uncompensated: final {1e3 * run["distance"][-1]:.1f} mm, {run["rejected"]} '
          f'commands rejected, {run["limit_violation"]} steps beyond the limits, start error '
          f'median {1e3 * np.median(run["start_errors"]):.1f} mm')
    assert run['distance'][-1] > 0.05, 'far from the goal'
    assert run['rejected'] > 0 or run['limit_violation'] > 0


def test_plans_from_the_commanded_state_keep_the_measurement_noise_out(robot, one_thread):
    # No latency, as in lockstep: delay 0 starts each plan where the plans sent put the arm,
    # None from the measured state, whose noise (raw here: no filter) every command copies.
    commanded, measured = (reach(robot, GOAL, 0.0, delay=delay) for delay in (0.0, None))
    print(f'final error from the commanded state {1e3 * commanded["distance"][-1]:.2f} mm, '
          f'from the measured state {1e3 * measured["distance"][-1]:.2f} mm')
    assert commanded['distance'][-1] < 2e-3
    assert measured['distance'][-1] > 3 * commanded['distance'][-1]
