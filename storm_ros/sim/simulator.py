"""
MuJoCo simulation of the Panda cell at 1 ms: true state, noisy measurement, contacts.

The arm is torque-driven: ``step(tau)`` applies joint torques (n,) Nm for one
physics step. Between steps the model holds the dynamics of the current state
(MuJoCo mj_step1 done), so ``mass_matrix()`` and ``bias()`` are those of
``position``/``velocity``, as a torque law at that instant needs them.
Time is counted in whole steps, so stamps are exact multiples of 1 ms.

With a tray and a ball in the scene (balancing task) the ball is one more
free body: the arm keeps the first n entries of qpos/qvel, every reset puts the
ball at rest at a random offset on the tray (Ball.initial_offset), and
``measure_ball`` stands in for the paper's blob tracker (true centre plus
Gaussian noise, base frame). Contacts of the tray and the ball are not robot
contacts.

Every reset starts the measurement and camera noise over from ``noise_seed``,
so an episode sees the same noise wherever it falls in a run; the ball's
offsets come from a stream of their own that runs on across resets.

Moving obstacles (Scene.moving_obstacles) follow their script in the time
elapsed since the last reset (``motion_origin``); their contacts with the arm
count as obstacle contacts.
"""

from dataclasses import dataclass

import mujoco
import numpy as np
from storm_ros.robot.model import RobotModel
from storm_ros.settings import setting
from storm_ros.sim.mujoco_model import (
    BALL_BODY, build_model, MOVING_GEOM_GROUP, PHYSICS_TIMESTEP, TASK_GEOM_GROUP, TRAY_BODY)
from storm_ros.world.scene import Scene


@dataclass(frozen=True)
class SimulatorSettings:
    """Model and measurement settings of the simulator."""

    scene_file: str = setting('scene file (absolute, or relative to the package share)',
                              read_only=True)
    rotor_inertia: list[float] = setting('rotor inertia (MuJoCo armature) per joint (kg m^2)',
                                         0.0, 10.0, read_only=True)
    initial_configuration: str = setting(
        'configuration of start-up and ~/reset: a named configuration of config/robot.yaml '
        "(e.g. 'ready') or one number per joint (rad), separated by spaces or commas")
    position_noise: float = setting('standard deviation of measured joint positions (rad)',
                                    0.0, 0.1)
    velocity_noise: float = setting('standard deviation of measured joint velocities (rad/s)',
                                    0.0, 1.0)
    noise_seed: int = setting('seed of the measurement and camera noise', 0, 2**31 - 1,
                              read_only=True)
    ball_position_noise: float = setting('standard deviation of the measured ball position '
                                         'per axis (m; scenes with a ball)', 0.0, 0.1)


def parse_configuration(text: str, robot: RobotModel) -> np.ndarray:
    """
    Return the configuration (n,) rad named by ``text``.

    ``text`` is a named configuration of the robot model or n numbers separated
    by spaces or commas; raises ValueError unless it is inside the joint limits.
    """
    if text in robot.named_configurations:
        return robot.named_configurations[text].copy()
    try:
        q = np.array([float(item) for item in text.replace(',', ' ').split()])
    except ValueError:
        q = np.zeros(0)
    if q.shape != (robot.dof,) or not np.all(np.isfinite(q)):
        raise ValueError(f'configuration {text!r} is neither one of '
                         f'{sorted(robot.named_configurations)} nor {robot.dof} numbers')
    if not robot.limits.within_position(q):
        raise ValueError(f'configuration {text!r} is outside the joint limits')
    return q


@dataclass(frozen=True)
class ContactCounts:
    """Active contacts of one state: robot against scene objects, robot against itself."""

    obstacle: int
    self_collision: int

    @property
    def total(self) -> int:
        """Return all robot contacts."""
        return self.obstacle + self.self_collision


class Simulator:
    """The MuJoCo cell: torque-driven arm, static scene, 1 ms steps."""

    timestep = PHYSICS_TIMESTEP

    def __init__(self, robot: RobotModel, scene: Scene, settings: SimulatorSettings):
        self.robot = robot
        self.scene = scene
        self.settings = settings
        self.model = build_model(robot, scene, settings.rotor_inertia)
        self.data = mujoco.MjData(self.model)
        self.rng = np.random.default_rng(settings.noise_seed)  # measurement and camera noise
        self._ball_rng = np.random.default_rng(settings.noise_seed)
        self._task_geom = self.model.geom_group == TASK_GEOM_GROUP
        self._robot_geom = ((self.model.geom_bodyid > 0) & ~self._task_geom
                            & (self.model.geom_group != MOVING_GEOM_GROUP))
        self._movers = [(self.model.body_mocapid[self.model.body(item.name).id], item)
                        for item in scene.moving_obstacles]
        self._mass = np.zeros((self.model.nv, self.model.nv))
        self._arm = slice(0, robot.dof)
        if scene.tray is not None:
            self._tray_body = self.model.body(TRAY_BODY).id
        if scene.ball is not None:
            self._ball_body = self.model.body(BALL_BODY).id
            self._ball_qpos = self.model.jnt_qposadr[self.model.joint(BALL_BODY).id]
        self.steps = 0
        self.torque = np.zeros(robot.dof)
        self.reset(parse_configuration(settings.initial_configuration, robot))

    @property
    def time(self) -> float:
        """Return the simulation clock in seconds."""
        return self.steps * self.timestep

    @property
    def position(self) -> np.ndarray:
        """Return the true joint positions (n,) rad (a copy)."""
        return self.data.qpos[self._arm].copy()

    @property
    def velocity(self) -> np.ndarray:
        """Return the true joint velocities (n,) rad/s (a copy)."""
        return self.data.qvel[self._arm].copy()

    @property
    def arm_position(self) -> np.ndarray:
        """Return the true joint positions (n,) rad (a view into MuJoCo's state)."""
        return self.data.qpos[self._arm]

    @property
    def arm_velocity(self) -> np.ndarray:
        """Return the true joint velocities (n,) rad/s (a view into MuJoCo's state)."""
        return self.data.qvel[self._arm]

    def configure(self, settings: SimulatorSettings) -> None:
        """Apply changed run-time settings (noise, initial configuration)."""
        self.settings = settings

    def reset(self, q, steps: int | None = None) -> None:
        """
        Put the arm at rest at q (n,) rad; optionally set the step counter (time).

        A ball is put at rest on the tray at a random offset (Ball.initial_offset).
        """
        q = np.asarray(q, float)
        if q.shape != (self.robot.dof,) or not self.robot.limits.within_position(q):
            raise ValueError(f'reset configuration {q} is not {self.robot.dof} in-limit values')
        mujoco.mj_resetData(self.model, self.data)
        self.rng.bit_generator.state = np.random.default_rng(
            self.settings.noise_seed).bit_generator.state
        self.data.qpos[self._arm] = q
        if self.scene.ball is not None:
            mujoco.mj_kinematics(self.model, self.data)
            self._place_ball()
        self.torque = np.zeros(self.robot.dof)
        if steps is not None:
            self.steps = steps
        self.motion_origin = self.time
        self._move_obstacles()
        mujoco.mj_step1(self.model, self.data)

    def _move_obstacles(self) -> None:
        """Put the moving obstacles where their script has them at the current time."""
        elapsed = self.time - self.motion_origin
        for mocap, item in self._movers:
            self.data.mocap_pos[mocap] = item.displacement(elapsed)

    def mass_matrix(self) -> np.ndarray:
        """Return the joint-space inertia M(q) (n, n) kg m^2 of the current state, rotors incl."""
        mujoco.mj_fullM(self.model, self.data, self._mass)
        return self._mass[self._arm, self._arm]

    def bias(self) -> np.ndarray:
        """Return C(q, qd) qd + g(q) (n,) Nm of the current state (MuJoCo qfrc_bias)."""
        return self.data.qfrc_bias[self._arm]

    def step(self, tau) -> None:
        """Apply joint torques tau (n,) Nm for one step and advance the time."""
        self.torque = np.asarray(tau, float).copy()
        self.data.ctrl[:] = self.torque
        mujoco.mj_step2(self.model, self.data)
        self.steps += 1
        if self._movers:
            self._move_obstacles()
        mujoco.mj_step1(self.model, self.data)

    def measure(self) -> tuple[np.ndarray, np.ndarray]:
        """Return measured joint positions (n,) rad and velocities (n,) rad/s, with noise."""
        noise = self.rng.standard_normal((2, self.robot.dof))
        return (self.data.qpos[self._arm] + self.settings.position_noise * noise[0],
                self.data.qvel[self._arm] + self.settings.velocity_noise * noise[1])

    def _place_ball(self) -> None:
        """Put the ball at rest on the tray, at a random offset from its centre."""
        ball = self.scene.ball
        distance = self._ball_rng.uniform(*ball.initial_offset)
        angle = self._ball_rng.uniform(0.0, 2 * np.pi)
        rotation, origin = self.tray_pose()
        local = np.array([distance * np.cos(angle), distance * np.sin(angle), ball.radius])
        address = self._ball_qpos
        self.data.qpos[address:address + 3] = origin + rotation @ local
        self.data.qpos[address + 3:address + 7] = [1.0, 0.0, 0.0, 0.0]

    def tray_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Return the tray frame: rotation (3, 3) and origin (3,) m in panda_link0."""
        body = self._tray_body
        return self.data.xmat[body].reshape(3, 3).copy(), self.data.xpos[body].copy()

    def ball_position(self) -> np.ndarray:
        """Return the true ball centre (3,) m in panda_link0."""
        return self.data.xpos[self._ball_body].copy()

    def ball_in_tray(self) -> np.ndarray:
        """Return the true ball centre (3,) m in the tray frame (z = radius when on it)."""
        rotation, origin = self.tray_pose()
        return rotation.T @ (self.ball_position() - origin)

    def ball_on_tray(self) -> bool:
        """Whether the ball centre is over the tray surface (not past an edge, not below)."""
        return bool(self.scene.tray.on_surface(self.ball_in_tray()))

    def measure_ball(self) -> np.ndarray:
        """Return the measured ball centre (3,) m in panda_link0, with noise."""
        noise = self.settings.ball_position_noise * self.rng.standard_normal(3)
        return self.ball_position() + noise

    def contacts(self) -> ContactCounts:
        """Count the active contacts of the current state by kind."""
        count = self.data.ncon
        if count == 0:
            return ContactCounts(0, 0)
        pairs = self.data.contact.geom[:count]
        robot = self._robot_geom[pairs[~self._task_geom[pairs].any(axis=1)]]
        both = int(np.count_nonzero(robot.all(axis=1)))
        return ContactCounts(int(np.count_nonzero(robot.any(axis=1))) - both, both)
