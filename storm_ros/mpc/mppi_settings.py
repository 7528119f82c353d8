"""
MPPI settings: one dataclass, one field per planner ROS parameter.

The cost terms' settings form its section ``cost`` (storm_ros.mpc.costs.registry),
parameters ``cost.<term>.<field>``.

Values live in config/planner.yaml (``mppi_planner: ros__parameters``);
``MPPISettings.defaults()`` reads them. Fields marked read-only size buffers
and cannot change while running; everything else may change between steps.
"""

from dataclasses import dataclass

from storm_ros.mpc.costs.registry import CostSettings
from storm_ros.mpc.costs.term import TASKS
from storm_ros.settings import load_settings, setting

PLANNER_FILE = 'config/planner.yaml'
PLANNER_NODE = 'mppi_planner'

SPECIAL_SEQUENCES = 2
"""Sequences sampled besides the noise, the braking and the zero-acceleration ones: mean, best."""


SCHEDULE = 'schedule'
"""Settings group of the horizon's time steps and their discounts (rebuilt together)."""
SAMPLING = 'sampling'
"""Settings group of the noise sampler (storm_ros.mpc.sampling.NoiseSampler)."""


@dataclass(frozen=True)
class MPPISettings:
    """Sampler, horizon, update and cost-weight settings of the MPPI controller."""

    # Horizon and sampling.
    num_particles: int = setting('sampled acceleration sequences per iteration', 8, 20000)
    max_particles: int = setting('upper bound of num_particles (buffer size)', 8, 20000,
                                 read_only=True)
    horizon: int = setting('steps in the horizon', 2, 200, group=SCHEDULE)
    base_dt: float = setting('length of the first steps of the horizon (s)', 0.001, 1.0,
                             group=SCHEDULE)
    uniform_steps: int = setting('steps of length base_dt before the rising part', 0, 200,
                                 group=SCHEDULE)
    max_dt: float = setting('length of the last step; steps rise linearly to it (s)',
                            0.001, 2.0, group=SCHEDULE)
    control_period: float = setting('time between MPPI iterations / commands (s)',
                                    0.001, 1.0)
    sampler: str = setting('noise sampler', choices=('halton_bspline', 'random_comb', 'mixed'),
                           group=SAMPLING)
    bspline_fraction: float = setting('share of B-spline sequences in the mixed sampler',
                                      0.0, 1.0, group=SAMPLING)
    knot_scale: int = setting('horizon steps per B-spline knot', 1, 100, group=SAMPLING)
    comb_coefficients: list[float] = setting('comb filter b0, b1, b2', -10.0, 10.0,
                                             group=SAMPLING)
    fixed_samples: bool = setting('reuse one precomputed noise set (released STORM) '
                                  'instead of fresh noise every iteration', group=SAMPLING)
    flip_signs: bool = setting('flip the sign of the noise of every sequence on every joint '
                               'at random each iteration (fresh directions from fixed samples)',
                               group=SAMPLING)
    seed: int = setting('noise seed', 0, 2 ** 31 - 1, group=SAMPLING)
    zero_acceleration_particles: int = setting('particles that apply zero acceleration',
                                               0, 1000)
    braking_delays: list[float] = setting('one braking particle per value: follow the mean '
                                          'for this long, then brake to rest (s)', 0.0, 10.0)
    braking_acceleration_fraction: float = setting('fraction of the acceleration limits the '
                                                   'braking particles decelerate at', 0.01, 1.0)
    noise_std: float = setting('initial and reset standard deviation of the acceleration '
                               'noise (rad/s^2)', 1e-4, 100.0)
    min_noise_std: float = setting('lower bound of the adapted noise std (rad/s^2)',
                                   1e-6, 100.0)
    update_covariance: bool = setting('adapt the per-joint noise std from the weighted '
                                      'samples')
    covariance_step_size: float = setting('step size of the noise std update', 0.0, 1.0)
    temperature: float = setting('MPPI temperature beta of the softmax weights', 1e-6, 1e6)
    relative_temperature: bool = setting('scale the temperature by the median minus the '
                                         'minimum of the sampled costs, so the weights do not '
                                         'depend on the cost scale or on colliding outliers')
    discount: float = setting('discount gamma of the cost-to-go', 0.0, 1.0, group=SCHEDULE)
    mean_step_size: float = setting('step size of the mean update', 0.0, 1.0)
    reset_on_new_goal: bool = setting('reset mean and noise when the goal changes')
    start_tolerance: float = setting('delay compensation: plan from the commanded state while '
                                     'the measured one is within this of it on every joint, '
                                     'else from the measured state moved on (rad)', 0.0, 10.0)
    restart_threshold: float = setting('a state farther than this from what the sent plans '
                                       'command, on some joint, starts a new episode: the '
                                       'planner starts over and holds the pose until the '
                                       'next goal (rad)', 0.0, 10.0)
    # Cost terms (paper Eq 7), parameters cost.<term>.<field>, and their checked steps.
    cost: CostSettings
    collision_first_steps: int = setting('the collision costs check each of the first steps '
                                         'of the horizon', 0, 200)
    collision_step_stride: int = setting('after them every stride-th step and the last, with '
                                         'a swept margin for the steps between (1: every '
                                         'step)', 1, 200)
    # Task (reach: the pose goal only; balance: paper section 4.1).
    task: str = setting('reach: the pose goal; balance: also keep the ball on the hand-held '
                        'tray at its centre (the pose goal then holds the tray)',
                        choices=TASKS)
    balance_scene_file: str = setting('scene file whose tray (held by the hand) the balance '
                                      'task models (absolute, or relative to the package '
                                      'share)', read_only=True)
    device: str = setting('torch device of the rollouts: cpu, cuda, cuda:N', read_only=True)

    def check(self) -> None:
        """Raise ValueError for values that are wrong together."""
        if self.num_particles > self.max_particles:
            raise ValueError(f'num_particles {self.num_particles} exceeds max_particles '
                             f'{self.max_particles}')
        if not self.braking_delays:
            raise ValueError('braking_delays needs at least one value')
        special = self.zero_acceleration_particles + len(self.braking_delays)
        if self.num_particles <= special + SPECIAL_SEQUENCES:
            raise ValueError(f'num_particles must exceed zero_acceleration_particles + '
                             f'len(braking_delays) + {SPECIAL_SEQUENCES} (the mean and the '
                             'previous best)')
        if self.max_dt < self.base_dt:
            raise ValueError('max_dt must be >= base_dt')
        if self.min_noise_std > self.noise_std:
            raise ValueError('min_noise_std must be <= noise_std')
        if len(self.comb_coefficients) != 3:
            raise ValueError('comb_coefficients needs 3 values (b0, b1, b2)')

    @classmethod
    def defaults(cls) -> 'MPPISettings':
        """Read the defaults from config/planner.yaml."""
        return load_settings(cls, PLANNER_FILE, PLANNER_NODE)


@dataclass(frozen=True)
class CollisionSettings:
    """How the planner builds its collision terms: compiled kernels and the scene grid."""

    compile_kernels: bool = setting('run the pruned self-collision pairs, the nearest '
                                    'scene lookup, the manipulability and the joint limits '
                                    'through torch.compile (a few seconds at start-up, cached '
                                    'on disk; eager if it fails)', read_only=True)
    scene_grid_resolution: float = setting('voxel size of the scene distance grid (m)',
                                           0.005, 0.2)
    scene_grid_lower: list[float] = setting('minimum corner of the scene grid in '
                                            'panda_link0 (m)', -5.0, 5.0)
    scene_grid_upper: list[float] = setting('maximum corner of the scene grid in '
                                            'panda_link0 (m)', -5.0, 5.0)

    def check(self) -> None:
        """Raise ValueError for an empty grid box."""
        if len(self.scene_grid_lower) != 3 or len(self.scene_grid_upper) != 3:
            raise ValueError('scene grid corners need 3 values')
        if any(hi <= lo for lo, hi in zip(self.scene_grid_lower, self.scene_grid_upper)):
            raise ValueError('scene_grid_upper must exceed scene_grid_lower on every axis')

    @classmethod
    def defaults(cls) -> 'CollisionSettings':
        """Read the defaults from config/planner.yaml."""
        return load_settings(cls, PLANNER_FILE, PLANNER_NODE)
