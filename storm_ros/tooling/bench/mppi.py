"""
One MPPI iteration: storm_ros vs pytorch_mppi on the same problem, then the full stack.

Same dynamics (semi-implicit Euler over the same dt schedule), the same cost
code (storm_ros's cost stack: pose + stop + velocity + joint limits +
manipulability), particles and horizon; pytorch_mppi rolls out step by step,
as its API asks.

The full stack is the planner as config/planner.yaml sets it: its
self-collision model, the binary scene cost on the distance grid of the
default scene (config/scene.yaml), every weight; at each torch thread count,
with the time of each part of an iteration (sampling, rollout with
kinematics, the checked collision steps, each cost term, the plan) timed
twice. Inside the steps, the medians of the parts and 'rest', the step's
median less theirs: the sum of the terms, the weights, the mean and noise
update, the warm start's shift, the planner's start state and its command.
Alone, each part called again on the same inputs, which are then in cache,
so they add up to less than the step (docs/compute.md, "The eighth session").
"""

import dataclasses
import time

import numpy as np
from storm_ros.collision.scene_grid import DistanceGrid
from storm_ros.mpc.mppi_controller import MPPIController, RobotState
from storm_ros.mpc.mppi_settings import CollisionSettings, MPPISettings
from storm_ros.mpc.planner import Planner
from storm_ros.mpc.rollout import Rollout
from storm_ros.mpc.schedule import time_to_end
from storm_ros.robot.model import RobotModel
from storm_ros.runtime import configure_torch
from storm_ros.tooling.bench.scene import scene_points
from storm_ros.tooling.bench.timing import header, measure, ratio, Timing
import torch


def add_arguments(parser) -> None:
    parser.add_argument('--particles', type=int, nargs='+', default=[100, 200, 500, 1000])
    parser.add_argument('--horizon', type=int, default=30)
    parser.add_argument('--repeats', type=int, default=40)
    parser.add_argument('--no-peer', action='store_true', help='skip pytorch_mppi')
    parser.add_argument('--threads', type=int, nargs='+', default=[1, 2],
                        help='torch thread counts of the full-stack rows')
    parser.add_argument('--no-full-stack', action='store_true', help='skip the full stack')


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
        step.kinematics = controller.kinematics(state[:, :dof].contiguous(), jacobian=False,
                                                spheres=False)
        cost, _ = controller.costs(step)
        return cost[:, 0] * settings.discount ** t

    sigma = torch.eye(dof, dtype=controller.dtype) * settings.noise_std ** 2
    return MPPI(dynamics, running_cost, 2 * dof, sigma, num_samples=particles,
                horizon=settings.horizon, lambda_=settings.temperature, u_min=-limit,
                u_max=limit, step_dependent_dynamics=True)


GOAL = ([0.45, 0.15, 0.35], [1.0, 0.0, 0.0, 0.0])


def full_stack_planner(robot: RobotModel, settings: MPPISettings) -> Planner:
    """Return the planner of config/planner.yaml with the default scene's grid and GOAL."""
    collision = CollisionSettings.defaults()
    planner = Planner(settings, collision, robot)
    grid = DistanceGrid.from_points(scene_points(), collision.scene_grid_lower,
                                    collision.scene_grid_upper, collision.scene_grid_resolution)
    planner.set_scene(grid.distances, grid.lower, grid.resolution, grid.occupied)
    planner.controller.set_goal(*GOAL)
    return planner


class _PartClock:
    """Times (s) of the parts of the steps a controller runs while installed on it."""

    METHODS = (('_sample', 'sampling'), ('rollout', 'rollout'), ('_plan', 'plan'))

    def __init__(self, controller: MPPIController):
        self.times: dict[str, list[float]] = {}
        self._controller = controller
        for name, label in self.METHODS:
            setattr(controller, name, self._timed(getattr(controller, name), label))
        # Building the deferred terms builds the collision terms' checked steps.
        deferred = self._timed(controller.costs.deferred, 'collision steps')
        controller.costs.deferred = lambda rollout: {
            name: self._timed(call, name) for name, call in deferred(rollout).items()}

    def _timed(self, function, label: str):
        def timed(*args):
            start = time.perf_counter()
            result = function(*args)
            self.times.setdefault(label, []).append(time.perf_counter() - start)
            return result
        return timed

    def remove(self) -> None:
        """Put the controller's own methods back."""
        for name, _ in self.METHODS:
            delattr(self._controller, name)
        del self._controller.costs.deferred

    def medians_ms(self) -> dict[str, float]:
        return {label: 1e3 * float(np.median(times)) for label, times in self.times.items()}


def in_the_step(planner: Planner, state: RobotState, repeats: int) -> tuple[Timing, dict]:
    """Time ``repeats`` planner steps; return their Timing and each part's median (ms) in them."""
    clock = iter(range(10 ** 9))

    def step():
        planner.step(0.01 * next(clock), state.q, state.qd, state.qdd)
    for _ in range(5):  # warm-up
        step()
    parts = _PartClock(planner.controller)
    try:
        timing = measure(step, repeats, warmup=0)
    finally:
        parts.remove()
    medians = parts.medians_ms()
    medians['rest'] = timing.median_ms - sum(medians.values())
    return timing, medians


def alone(controller: MPPIController, state: RobotState, repeats: int) -> dict[str, float]:
    """Return the median time (ms) of each part of one iteration, each called on its own."""
    s = controller.settings
    with torch.inference_mode():
        qd0 = controller._tensor(state.qd)
        sequences = controller._sample(qd0)
        rollout = controller.rollout(state, sequences)
        parts = {'sampling': lambda: controller._sample(qd0),
                 'rollout': lambda: controller.rollout(state, sequences)}
        costs = controller.costs
        if costs.checks_steps():
            parts['collision steps'] = lambda: costs.collision_steps(
                rollout, s.collision_first_steps, s.collision_step_stride)
        parts.update(costs.deferred(rollout))
        return {name: measure(call, repeats).median_ms for name, call in parts.items()}


def _listed(times_ms: dict[str, float]) -> str:
    return '  '.join(f'{name} {ms:.2f}' for name, ms in times_ms.items())


def run_full_stack(args, robot: RobotModel, defaults: MPPISettings,
                   state: RobotState) -> None:
    """Print the full stack's iteration time and its parts at each thread count."""
    cost = defaults.cost
    print(f'full stack: self-collision {cost.self_collision.model}, scene '
          f'{cost.scene_collision.mode} on the default scene, collision steps: first '
          f'{defaults.collision_first_steps}, then every {defaults.collision_step_stride}')
    for threads in args.threads:
        torch.set_num_threads(threads)
        for particles in args.particles:
            settings = dataclasses.replace(defaults, num_particles=particles,
                                           horizon=args.horizon,
                                           max_particles=max(particles, defaults.max_particles))
            planner = full_stack_planner(robot, settings)
            step, parts = in_the_step(planner, state, args.repeats)
            print(f'threads {threads}  particles {particles:5d}  full stack   {step}')
            lone = alone(planner.controller, state, max(10, args.repeats // 2))
            print(f'    in the step: {_listed(parts)}')
            print(f'    alone ({sum(lone.values()):.2f} in all): {_listed(lone)}')


def run(args) -> None:
    configure_torch()
    robot = RobotModel.load()
    defaults = MPPISettings.defaults()
    print(header())
    print('task: one MPPI iteration, costs pose + stop + velocity + joint limits + '
          f'manipulability, horizon {args.horizon}, float32, CPU, '
          f'{torch.get_num_threads()} threads')
    state = RobotState(robot.ready, np.zeros(robot.dof), np.zeros(robot.dof))
    for particles in args.particles:
        settings = dataclasses.replace(defaults, num_particles=particles, horizon=args.horizon,
                                       max_particles=max(particles, defaults.max_particles))
        controller = MPPIController(robot, settings)
        controller.set_goal(*GOAL)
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
    if not args.no_full_stack:
        run_full_stack(args, robot, defaults, state)
