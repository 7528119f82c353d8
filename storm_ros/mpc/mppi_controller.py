"""
STORM's MPPI controller: one object, ``set_goal(...)`` then ``step(state, t)``.

Each step shifts the mean acceleration sequence by the time elapsed since the
last step, samples K sequences around it, rolls them out, scores them with the
cost stack, and moves the mean towards their softmax-weighted average
(paper section 1; the README maps each equation to its code). The command is
the updated mean's first acceleration, applied from the state the step
planned from.
"""

from dataclasses import asdict, dataclass, field

import numpy as np
from storm_ros.control.reference import JointCommand
from storm_ros.mpc.costs.registry import TERM_NAMES
from storm_ros.mpc.costs.stack import CostStack
from storm_ros.mpc.mppi_settings import MPPISettings, SAMPLING, SCHEDULE, SPECIAL_SEQUENCES
from storm_ros.mpc.rollout import integrate, Rollout
from storm_ros.mpc.sampling import NoiseSampler
from storm_ros.mpc.schedule import resample, shift_in_time, start_times, time_steps
from storm_ros.robot.model import RobotModel
from storm_ros.robot.transforms import quat_xyzw_to_matrix
from storm_ros.settings import changed_read_only, settings_from_mapping, settings_group
import torch

BEST_ROLLOUTS = 5
"""How many of the cheapest rollouts a plan carries the end-effector paths of (markers)."""


@dataclass(frozen=True)
class RobotState:
    """Joint state at one instant: q (rad), qd (rad/s), qdd (rad/s^2), each (n,)."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


@dataclass
class Plan:
    """
    Result of one MPPI step, in numpy.

    time: the state time the plan starts at (s); q, qd, qdd (n,): the desired
    state at ``time`` and the acceleration to hold over the next control
    period; ee_position (3,) m and ee_quaternion (4,) x y z w: the end
    effector at q (base frame). step_times (H,): end time of every horizon
    step relative to ``time``; mean_q/mean_qd/mean_qdd (H, n): the mean
    trajectory after the update. best_ee_positions (k, H, 3): end-effector
    paths of the k <= BEST_ROLLOUTS cheapest rollouts (base frame, m). costs:
    each weighted cost term of the cheapest rollout summed over the horizon;
    total_cost: its discounted total. restarted: the planner started a new
    episode at this step; holding: it holds the pose (no goal since its start
    or restart) (both set by storm_ros.mpc.planner).

    Each field's metadata gives its largest shape ('n' joints, 'H' horizon
    steps; none: a scalar) or, for ``costs``, its key names: the planner
    worker's shared memory is laid out from them (storm_ros.mpc.worker).
    """

    time: float
    q: np.ndarray = field(metadata={'shape': ('n',)})
    qd: np.ndarray = field(metadata={'shape': ('n',)})
    qdd: np.ndarray = field(metadata={'shape': ('n',)})
    ee_position: np.ndarray = field(metadata={'shape': (3,)})
    ee_quaternion: np.ndarray = field(metadata={'shape': (4,)})
    step_times: np.ndarray = field(metadata={'shape': ('H',)})
    mean_q: np.ndarray = field(metadata={'shape': ('H', 'n')})
    mean_qd: np.ndarray = field(metadata={'shape': ('H', 'n')})
    mean_qdd: np.ndarray = field(metadata={'shape': ('H', 'n')})
    best_ee_positions: np.ndarray = field(metadata={'shape': (BEST_ROLLOUTS, 'H', 3)})
    costs: dict[str, float] = field(metadata={'names': TERM_NAMES})
    total_cost: float
    restarted: bool = field(default=False, kw_only=True)
    holding: bool = field(default=False, kw_only=True)

    def trajectory(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """
        Return the plan as the trajectory the torque controller follows, unchecked.

        times (H + 1,) s, when each point is due; position, velocity,
        acceleration (H + 1, n). Point 0 is (q, qd) at ``time``, point k the
        mean state at the end of step k, each with the acceleration of the step
        that starts there (the last one's repeated). The positions are
        integrated at constant acceleration, as the controller samples them:
        the rollout's semi-implicit Euler puts each knot a further qdd dt^2 / 2
        along (velocities agree), which would leave a step at every knot.
        """
        h, n = self.mean_qd.shape
        times = np.empty(h + 1)
        times[0] = 0.0
        times[1:] = self.step_times
        dt = np.diff(times)[:, None]
        times += self.time
        velocity = np.empty((h + 1, n))
        velocity[0] = self.qd
        velocity[1:] = self.mean_qd
        acceleration = np.empty((h + 1, n))
        acceleration[:h] = self.mean_qdd
        acceleration[h] = self.mean_qdd[-1]
        position = np.empty((h + 1, n))
        position[0] = 0.0
        np.cumsum((velocity[:h] + 0.5 * dt * self.mean_qdd) * dt, axis=0, out=position[1:])
        position += self.q
        return times, position, velocity, acceleration

    def command(self, stamp: float) -> JointCommand:
        """
        Return ``trajectory()`` as a checked JointCommand.

        stamp: the time (s) of the state the plan came from (<= ``time``).
        """
        times, position, velocity, acceleration = self.trajectory()
        return JointCommand(stamp, position, velocity, acceleration, times)


class MPPIController:
    """MPPI over joint accelerations for a RobotModel, on one torch device."""

    def __init__(self, robot: RobotModel, settings: MPPISettings | None = None,
                 dtype: torch.dtype = torch.float32):
        settings = settings or MPPISettings.defaults()
        self.robot = robot
        self.device = torch.device(settings.device)
        self.dtype = dtype
        self.kinematics = robot.kinematics(self.device, dtype)
        self.costs = CostStack(self.kinematics, settings)
        self._acceleration_limit = self._tensor(robot.limits.acceleration)
        self.settings = settings
        self._build(settings)
        self.goal_position = None
        self.goal_quaternion = None
        self.reset()

    def _tensor(self, array) -> torch.Tensor:
        return torch.as_tensor(np.asarray(array), dtype=self.dtype, device=self.device)

    def _build(self, settings: MPPISettings) -> None:
        self.sampler = NoiseSampler(settings, self.robot.dof, self.device, self.dtype)
        self.dt64 = time_steps(settings.horizon, settings.base_dt, settings.uniform_steps,
                               settings.max_dt)
        self.dt = self.dt64.to(self.device, self.dtype)
        self._step_starts = start_times(self.dt64).to(self.device, self.dtype)
        self._step_ends = torch.cumsum(self.dt64, 0).numpy()
        self._discounts = settings.discount ** torch.arange(
            settings.horizon, dtype=self.dtype, device=self.device)

    @property
    def settings(self) -> MPPISettings:
        return self._settings

    @settings.setter
    def settings(self, settings: MPPISettings) -> None:
        self._settings = settings_from_mapping(type(settings), asdict(settings))
        self.costs.configure(self._settings)

    def update_settings(self, settings: MPPISettings) -> None:
        """
        Apply new settings between steps, keeping the optimiser's state.

        A new horizon or schedule resamples the mean over the new steps; a new
        sampler configuration rebuilds the noise; read-only fields must not change.
        """
        old = self.settings
        frozen = changed_read_only(old, settings)
        if frozen:
            raise ValueError(f'read-only: {", ".join(frozen)}')
        self.settings = settings
        if any(settings_group(settings, group) != settings_group(old, group)
               for group in (SCHEDULE, SAMPLING)):
            old_times = start_times(self.dt64)
            self._build(settings)
            self.mean = resample(self.mean, old_times, start_times(self.dt64))
            self.best = resample(self.best, old_times, start_times(self.dt64))
        if settings.noise_std != old.noise_std or not settings.update_covariance:
            self.std = torch.full_like(self.std, settings.noise_std)

    def reset(self) -> None:
        """Forget the optimiser state: zero mean, initial noise, no warm start, sampler afresh."""
        h, n = self.settings.horizon, self.robot.dof
        self.mean = torch.zeros(h, n, dtype=self.dtype, device=self.device)
        self.best = self.mean.clone()
        self.std = torch.full((n,), self.settings.noise_std, dtype=self.dtype,
                              device=self.device)
        self._last_time = None
        self.sampler.restart()

    def set_goal(self, position, quaternion_xyzw) -> None:
        """Set the end-effector goal: position (3,) m, quaternion (x, y, z, w), base frame."""
        position = np.asarray(position, float)
        rotation = quat_xyzw_to_matrix(quaternion_xyzw)
        changed = self.goal_position is not None and not (
            np.allclose(position, self.goal_position)
            and np.allclose(quaternion_xyzw, self.goal_quaternion))
        self.goal_position = position
        self.goal_quaternion = np.asarray(quaternion_xyzw, float)
        self.costs['pose'].set_goal(position, rotation)
        if changed and self.settings.reset_on_new_goal:
            self.reset()

    def clear_goal(self) -> None:
        """Forget the goal: ``step`` needs a new one."""
        self.goal_position = self.goal_quaternion = None

    def _braking(self, qd0: torch.Tensor) -> torch.Tensor:
        """
        Return coast-then-brake sequences (D, H, n), one per braking delay.

        Sequence d follows the mean over the steps that start before delay d,
        then decelerates every joint from its velocity there (start velocity
        qd0 (n,) rad/s) at braking_acceleration_fraction of the limits until it
        is at rest, then applies zero. They give MPPI candidates that arrive
        and stop, which the noise around a moving mean rarely contains.
        """
        s = self.settings
        deceleration = s.braking_acceleration_fraction * self._acceleration_limit
        starts = self._step_starts
        delays = torch.as_tensor(s.braking_delays, dtype=self.dtype, device=self.device)
        coasting = (starts[None] < delays[:, None] - 1e-6).to(self.dtype)
        coast = coasting[..., None] * self.mean
        velocity = qd0 + torch.einsum('dhn,h->dn', coast, self.dt)
        stop_time = (coasting @ self.dt)[:, None] + velocity.abs() / deceleration
        braking = (stop_time[:, None] - starts[None, :, None]).clamp(min=0)
        braking = braking.minimum(self.dt[:, None]) * (1 - coasting)[..., None]
        return coast - torch.sign(velocity)[:, None] * deceleration * braking / self.dt[:, None]

    def _sample(self, qd0: torch.Tensor) -> torch.Tensor:
        """
        Return acceleration sequences (K, H, n): noise around the mean + special ones.

        The special sequences are the mean itself, the previous best, the
        braking ones and zero_acceleration_particles of zero acceleration.
        """
        s = self.settings
        special = SPECIAL_SEQUENCES + len(s.braking_delays) + s.zero_acceleration_particles
        count = s.num_particles - special
        samples = torch.empty(s.num_particles, s.horizon, self.robot.dof, dtype=self.dtype,
                              device=self.device)
        torch.addcmul(self.mean, self.std, self.sampler.sample(count, s.horizon),
                      out=samples[:count])
        braking = count + SPECIAL_SEQUENCES
        zero = braking + len(s.braking_delays)
        samples[count] = self.mean
        samples[count + 1] = self.best
        samples[braking:zero] = self._braking(qd0)
        samples[zero:] = 0.0
        return samples.clamp_(-self._acceleration_limit, self._acceleration_limit)

    def rollout(self, state: RobotState, sequences: torch.Tensor) -> Rollout:
        """Roll out sequences (K, H, n) from ``state``, with the kinematics the costs need."""
        rollout = integrate(self._tensor(state.q), self._tensor(state.qd), sequences, self.dt)
        rollout.kinematics = self.kinematics(
            rollout.q.reshape(-1, self.robot.dof), jacobian=False,
            spheres=self.costs.needs_spheres())
        return rollout

    def evaluate(self, state: RobotState, sequences: torch.Tensor):
        """Roll out sequences (K, H, n) from ``state``; return (rollout, cost (K, H), terms)."""
        rollout = self.rollout(state, sequences)
        cost, terms = self.costs(rollout)
        return rollout, cost, terms

    @torch.inference_mode()
    def step(self, state: RobotState, t: float) -> Plan:
        """Run one MPPI iteration from ``state`` at time ``t`` (s) and return the plan."""
        if self.goal_position is None:
            raise RuntimeError('set_goal() before step()')
        s = self.settings
        if self._last_time is not None and t > self._last_time:
            both = shift_in_time(torch.stack([self.mean, self.best]), self.dt64,
                                 t - self._last_time)
            self.mean, self.best = both[0], both[1]
        self._last_time = t

        sequences = self._sample(self._tensor(state.qd))
        rollout, cost, terms = self.evaluate(state, sequences)
        total = cost @ self._discounts
        excess = total - total.min()
        # Relative: the median sample gets weight exp(-1 / temperature) of the best one.
        scale = excess.median().clamp(min=1e-12) if s.relative_temperature else 1.0
        weights = torch.softmax(-excess / (s.temperature * scale), dim=0)
        # Products on the (K, H n) view: 70 against 109 us for einsum at 200 x 30.
        flat = sequences.view(len(weights), -1)
        weighted_mean = (weights @ flat).view_as(self.mean)
        if s.update_covariance:
            spread = (weights @ (flat - self.mean.view(-1)).square_()).view_as(self.mean).sum(0)
            variance = ((1 - s.covariance_step_size) * self.std.square()
                        + s.covariance_step_size * spread / s.horizon)
            self.std = variance.sqrt().clamp(min=s.min_noise_std)
        self.mean = (1 - s.mean_step_size) * self.mean + s.mean_step_size * weighted_mean
        best = int(torch.argmin(total))
        self.best = sequences[best].clone()
        return self._plan(state, t, rollout, terms, total, best)

    def _plan(self, state: RobotState, t: float, rollout: Rollout, terms, total,
              best: int) -> Plan:
        """Return the Plan of a step; the mean's states integrated in float64 on the CPU."""
        k, h = rollout.shape
        q, qd = np.array(state.q, float), np.array(state.qd, float)
        mean_qdd = self.mean.cpu().double()
        mean = integrate(torch.from_numpy(q), torch.from_numpy(qd), mean_qdd[None], self.dt64)
        cheapest = torch.topk(total, min(BEST_ROLLOUTS, k), largest=False).indices
        ee = rollout.kinematics.ee_pose12.view(k, h, 12)[cheapest, :, 9:]
        best_costs = torch.stack([term[best] for term in terms.values()]).sum(1).tolist()
        ee_position, ee_quaternion = self.robot.ee_pose(q)
        return Plan(
            time=t, q=q, qd=qd, ee_position=ee_position, ee_quaternion=ee_quaternion,
            qdd=mean_qdd[0].numpy(), step_times=self._step_ends, mean_q=mean.q[0].numpy(),
            mean_qd=mean.qd[0].numpy(), mean_qdd=mean_qdd.numpy(),
            best_ee_positions=ee.cpu().numpy().astype(float),
            costs=dict(zip(terms, best_costs)), total_cost=float(total[best]))
