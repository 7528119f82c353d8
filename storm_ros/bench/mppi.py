"""
One MPPI iteration: storm_ros vs pytorch_mppi on the same problem.

Same dynamics (semi-implicit Euler over the same dt schedule), the same cost
code (storm_ros's cost stack: pose + stop + joint limits + manipulability),
particles and horizon; pytorch_mppi rolls out step by step, as its API asks.
"""

import dataclasses

import numpy as np
from storm_ros.bench.timing import machine, measure, ratio
from storm_ros.mpc.controller import MPPIController, RobotState
from storm_ros.mpc.rollout import Rollout
from storm_ros.mpc.schedule import time_to_end
from storm_ros.mpc.settings import MPPISettings
from storm_ros.robot.model import RobotModel
from storm_ros.runtime import configure_torch
import torch


def add_arguments(parser) -> None:
    parser.add_argument('--particles', type=int, nargs='+', default=[100, 200, 500, 1000])
    parser.add_argument('--horizon', type=int, default=30)
    parser.add_argument('--repeats', type=int, default=40)
    parser.add_argument('--no-peer', action='store_true', help='skip pytorch_mppi')


def pytorch_mppi_solver(controller: MPPIController, particles: int):
    """Build pytorch_mppi.MPPI around the controller's dynamics and cost stack."""
    from pytorch_mppi import MPPI

    settings = controller.settings
    dof = controller.robot.dof
    dt = controller.dt
    time_left = time_to_end(dt)
    limit = controller._acceleration_limit

    def dynamics(state, u, t):
        qd = state[:, dof:] + u * dt[t]
        return torch.cat([state[:, :dof] + qd * dt[t], qd], dim=1)

    def running_cost(state, u, t):
        q, qd = state[:, None, :dof], state[:, None, dof:]
        step = Rollout(q, qd, u[:, None], dt[t:t + 1], time_left[t:t + 1])
        step.kinematics = controller.kinematics(state[:, :dof].contiguous(),
                                                jacobian=settings.manipulability_weight > 0,
                                                spheres=False)
        cost, _ = controller.costs(step, settings)
        return cost[:, 0] * settings.discount ** t

    sigma = torch.eye(dof, dtype=controller.dtype) * settings.noise_std ** 2
    return MPPI(dynamics, running_cost, 2 * dof, sigma, num_samples=particles,
                horizon=settings.horizon, lambda_=settings.temperature, u_min=-limit,
                u_max=limit, step_dependent_dynamics=True)


def run(args) -> None:
    configure_torch()
    robot = RobotModel.load()
    defaults = MPPISettings.defaults()
    print(f'machine: {machine()}')
    print('task: one MPPI iteration, costs pose + stop + joint limits + manipulability, '
          f'horizon {args.horizon}, float32, CPU')
    state = RobotState(robot.ready, np.zeros(robot.dof), np.zeros(robot.dof))
    goal = ([0.45, 0.15, 0.35], [1.0, 0.0, 0.0, 0.0])
    for particles in args.particles:
        settings = dataclasses.replace(defaults, num_particles=particles, horizon=args.horizon,
                                       max_particles=max(particles, defaults.max_particles))
        controller = MPPIController(robot, settings)
        controller.set_goal(*goal)
        clock = iter(range(10 ** 9))
        ours = measure(lambda: controller.step(state, 0.01 * next(clock)), args.repeats)
        line = f'particles {particles:5d}  storm_ros    {ours}'
        if not args.no_peer:
            peer = pytorch_mppi_solver(controller, particles)
            x0 = torch.tensor(np.concatenate([state.q, state.qd]), dtype=torch.float32)
            theirs = measure(lambda: peer.command(x0), max(5, args.repeats // 4), warmup=2)
            line += (f'\nparticles {particles:5d}  pytorch_mppi {theirs}   '
                     f'storm_ros speed-up {ratio(theirs, ours):5.1f}x')
        print(line)
