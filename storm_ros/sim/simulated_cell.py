"""
The simulated cell on one clock: MuJoCo arm, Eq 8 torque controller, depth camera.

The core object of the torque_controller node (no ROS). Each ``step()``
computes the torque for the current state from the held command and advances
the physics by 1 ms. Control ticks are the multiples of ``control_period``; in
lockstep the node calls ``step()`` at a tick only once ``command_ready()`` (or
its wall-clock timeout has passed). A reset moves time on to the next tick, so
every state the planner sees after it is stamped after the reset. With a
``latency`` (s, whole physics steps) a received command reaches the
controller only that much later, as if in transit: the lockstep gate opens on
its receipt, the arm follows the previous trajectory until its delivery.
"""

from collections import Counter, deque
import math

import numpy as np
from storm_ros.camera_settings import CameraSettings, load_camera_settings
from storm_ros.control.reference import JointCommand
from storm_ros.control.torque_law import (
    ACCEPTED, ControllerSettings, REJECTED, STALE, TIME_TOLERANCE, TorqueController)
from storm_ros.robot.model import RobotModel
from storm_ros.settings import load_settings, parameter_file_values
from storm_ros.sim.depth_camera import DepthCamera, DepthFrame, DepthNoiseSettings
from storm_ros.sim.mujoco_model import PHYSICS_TIMESTEP
from storm_ros.sim.simulator import (
    ContactCounts, parse_configuration, Simulator, SimulatorSettings)
from storm_ros.world.scene import Scene
import torch

PARAMETER_FILE = 'config/torque_controller.yaml'
STEP_COUNTERS = ('obstacle_contact', 'self_contact', 'limit_violation')
"""Counters of physics steps (the rest count commands)."""
START_ERRORS = 200
"""Takeovers whose start error the cell keeps (the diagnostics' window)."""
NODE_NAME = 'torque_controller'


class SimulatedCell:
    """
    Simulator + TorqueController + DepthCamera stepped together at 1 ms.

    ``counters`` counts since start-up the commands by outcome ('accepted',
    'stale', 'rejected'), the physics steps with robot contacts
    ('obstacle_contact', 'self_contact') and those with a joint outside its
    position or velocity limits ('limit_violation'); ``ball_off_tray_steps`` the steps
    with the ball (if the scene has one) off the tray since the last reset.
    ``start_errors()`` gives, for the latest trajectories taken over, the distance
    (m) between the end effector at their first point's desired q and the
    arm's at that moment: the error of the planner's predicted start state.
    """

    def __init__(self, robot: RobotModel, scene: Scene, simulator_settings: SimulatorSettings,
                 controller_settings: ControllerSettings, camera_settings: CameraSettings,
                 noise_settings: DepthNoiseSettings, control_period: float,
                 on_transition=None):
        self.robot = robot
        self.simulator = Simulator(robot, scene, simulator_settings)
        self.controller = TorqueController(robot.limits, controller_settings,
                                           self.simulator.timestep, on_transition)
        self.camera = DepthCamera(self.simulator.model, camera_settings, noise_settings,
                                  self.simulator.rng)
        self.steps_per_tick = physics_steps(control_period, 'control_period')
        if self.steps_per_tick < 1:
            raise ValueError('control_period must be at least one physics step')
        self.counters = Counter(dict.fromkeys(
            (ACCEPTED, STALE, REJECTED, *STEP_COUNTERS), 0))
        self.contacts = ContactCounts(0, 0)
        self._has_ball = scene.ball is not None
        self.latency = 0.0
        self._takeover_q = deque(maxlen=START_ERRORS)  # (2, n): desired and arm q, rad
        self._ee_kinematics = None
        self.reset()

    @classmethod
    def from_files(cls, robot: RobotModel | None = None, on_transition=None,
                   **settings) -> 'SimulatedCell':
        """
        Build the cell from config/torque_controller.yaml and config/camera.yaml.

        settings: replacements by name: simulator (SimulatorSettings),
        controller (ControllerSettings), camera (CameraSettings), noise
        (DepthNoiseSettings), control_period (float, s).
        """
        defaults = {
            'simulator': lambda: file_settings(SimulatorSettings, 'sim.'),
            'controller': lambda: file_settings(ControllerSettings, 'controller.'),
            'camera': load_camera_settings,
            'noise': lambda: file_settings(DepthNoiseSettings, 'depth.'),
            'control_period': lambda: parameter_file_values(PARAMETER_FILE,
                                                            NODE_NAME)['control_period']}
        unknown = sorted(set(settings) - set(defaults))
        if unknown:
            raise ValueError(f'unknown cell settings {unknown}')
        values = {key: settings[key] if key in settings else make()
                  for key, make in defaults.items()}
        simulator = values['simulator']
        return cls(robot or RobotModel.load(), Scene.load(simulator.scene_file), simulator,
                   values['controller'], values['camera'], values['noise'],
                   values['control_period'], on_transition)

    @property
    def time(self) -> float:
        """Return the simulation clock in seconds."""
        return self.simulator.time

    def at_tick(self) -> bool:
        """Whether the current time is a control tick."""
        return self.simulator.steps % self.steps_per_tick == 0

    @property
    def latency(self) -> float:
        """Delay (s) between a command's receipt and its delivery to the controller."""
        return self._latency_steps * self.simulator.timestep

    @latency.setter
    def latency(self, seconds: float) -> None:
        self._latency_steps = max(physics_steps(seconds, 'latency'), 0)

    def command_ready(self) -> bool:
        """Whether a command planned from the state at or after the current time came in."""
        return self._received_stamp >= self.time - TIME_TOLERANCE

    def submit(self, command: JointCommand) -> str | None:
        """
        Take a received command; return its outcome (controller.submit).

        With a latency the command is queued for delivery and None returned;
        its outcome is counted when it reaches the controller.
        """
        if self._latency_steps:
            self._in_transit.append((self.simulator.steps + self._latency_steps, command))
            self._received_stamp = max(self._received_stamp, command.stamp)
            return None
        outcome = self._deliver(command)
        if outcome == ACCEPTED:
            self._received_stamp = max(self._received_stamp, command.stamp)
        return outcome

    def _deliver(self, command: JointCommand) -> str:
        outcome = self.controller.submit(self.time, command)
        self.counters[outcome] += 1
        return outcome

    def reject(self, reason: str) -> None:
        """Brake for an invalid command (reason: one line)."""
        self.counters[REJECTED] += 1
        self._received_stamp = -math.inf
        self.controller.reject(self.time, reason)

    def reset(self, q=None) -> None:
        """
        Put the arm at rest at q (n,) rad (default: the initial configuration).

        Time moves on to the next control tick (it never goes back); the
        controller holds q and ignores commands stamped before the reset.
        """
        if q is None:
            q = parse_configuration(self.simulator.settings.initial_configuration, self.robot)
        steps = self.simulator.steps
        next_tick = (steps // self.steps_per_tick + 1) * self.steps_per_tick if steps else 0
        self.simulator.reset(q, next_tick)
        self.controller.reset(self.time, q, self.simulator.bias())
        self.simulator.torque = self.controller.torque.copy()
        self.contacts = self.simulator.contacts()
        self.ball_off_tray_steps = 0
        self._received_stamp = -math.inf
        self._followed = None  # the command of the last step, to see takeovers
        self._in_transit = deque()  # (delivery step, command), in order of receipt

    def step(self) -> None:
        """Apply the torque law to the current state and advance the physics by one step."""
        sim = self.simulator
        while self._in_transit and self._in_transit[0][0] <= sim.steps:
            self._deliver(self._in_transit.popleft()[1])
        tau = self.controller.compute(self.time, sim.arm_position, sim.arm_velocity,
                                      sim.mass_matrix(), sim.bias())
        followed = self.controller.command
        if followed is not self._followed and followed is not None:
            self._takeover_q.append(np.stack([followed.desired(self.time)[0], sim.arm_position]))
        self._followed = followed
        sim.step(tau)
        self.contacts = sim.contacts()
        self.counters['obstacle_contact'] += self.contacts.obstacle > 0
        self.counters['self_contact'] += self.contacts.self_collision > 0
        limits = self.robot.limits
        self.counters['limit_violation'] += not limits.within(sim.arm_position, sim.arm_velocity)
        if self._has_ball:
            self.ball_off_tray_steps += not sim.ball_on_tray()

    def start_errors(self) -> np.ndarray:
        """
        Return the start errors (T,) m of the latest T <= START_ERRORS takeovers, oldest first.

        Computed when asked, in one batch: two end-effector poses at every
        takeover (100 a second) cost the physics thread more than a whole step.
        """
        if not self._takeover_q:
            return np.zeros(0)
        if self._ee_kinematics is None:
            self._ee_kinematics = self.robot.kinematics('cpu', torch.float64)
        q = torch.from_numpy(np.array(self._takeover_q).reshape(-1, self.robot.dof))
        ee = self._ee_kinematics(q, jacobian=False, spheres=False).ee_pose12[:, 9:]
        return ee.reshape(-1, 2, 3).diff(dim=1).norm(dim=-1)[:, 0].numpy()

    def render(self) -> DepthFrame:
        """Render the depth camera at the current state."""
        return self.camera.render(self.simulator.data)


def physics_steps(seconds: float, name: str) -> int:
    """Return ``seconds`` as a whole number of physics steps; ValueError naming it if not."""
    steps = round(seconds / PHYSICS_TIMESTEP)
    if not math.isclose(steps * PHYSICS_TIMESTEP, seconds, abs_tol=1e-9):
        raise ValueError(f'{name} {seconds} s is not a whole number of {PHYSICS_TIMESTEP} s '
                         'physics steps')
    return steps


def file_settings(cls, prefix: str = ''):
    """Return settings ``cls`` from the torque_controller parameter file (names under prefix)."""
    return load_settings(cls, PARAMETER_FILE, NODE_NAME, prefix)
