# The paper's reaching experiments in the simulated cell (scripts/evaluate reaching).
# Every trial starts at the ready pose (torque_controller ~/reset), sends one goal
# and lasts trial_duration s of sim time (an experiment may set its own); its metrics
# are storm_ros.bag.reaching_metrics'. Each experiment's title and about text head its section
# of docs/results.md (scripts/evaluate report).
trial_duration: 6.0
# Topics the evaluation records (the scene cloud is left out: it would make the
# bag 3x larger and the metrics do not read it).
topics:
  - /joint_states
  - /storm/joint_states_filtered
  - /storm/command
  - /goal_pose
  - /diagnostics
# Goal sets: a file of the package and the goals of it to use (indices).
goal_sets:
  hard_poses:
    file: config/reaching_goals.yaml
    key: goals
    indices: [0, 1, 3, 4, 6, 7]
  self_collision_targets:
    file: config/self_collision_targets.yaml
    key: targets
    indices: [0, 1, 2, 3, 4]
  translations:
    file: config/overshoot_goals.yaml
    key: goals
    indices: [0, 1, 2, 3, 4, 5]
  # As far from the ready pose as the paper's Table 2 poses (storm_ros.tooling.evaluation.table2_goals).
  paper_poses:
    file: config/table2_goals.yaml
    key: goals
    indices: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
# Table 2 (planner defaults): reaches of 0.7-0.8 m take longer than the ablations' trials.
table2:
  title: 'Table 2 analogue: long reaches from the ready pose (paper 4.2, Table 2)'
  about: >-
    Ten goals of `config/table2_goals.yaml` (`python -m
    storm_ros.tooling.evaluation.table2_goals`): tool poses 0.70-0.84 m (straight line) and
    66-145 deg from the ready pose's, 0.27-0.76 m high, on both sides of the robot
    beyond the crate and the post, each with a solution inside the inner 60 % of
    every joint range. The paper's row is the real Franka with its own low-level
    controller (median over 5 poses, each reached from the previous one); ours is
    MuJoCo with the Eq 8 torque law, so the errors compare in kind, not one to one.
  goals: paper_poses
  trial_duration: 10.0
# Paper Table 2 (real Franka), STORM ("Ours") row: medians over 5 poses.
paper_table2:
  position_error_mm: 4.822
  quaternion_error_pct: 0.4619
  joint_path_length_rad: 3.41792
  ee_path_length_m: 1.087688
  max_joint_velocity_rad_s: 1.2701
# Ablations (paper section 5). Each row sets mppi_planner parameters live on top
# of the ablation's common ones; defaults are restored after the ablation.
ablations:
  particles:
    title: 'Number of particles (paper 5.1, Fig. 5)'
    about: >-
      The six hard poses at 100 to 1000 particles; everything else at the
      defaults.
    goals: hard_poses
    rows:
      - {label: '100', parameters: {num_particles: 100}}
      - {label: '200', parameters: {num_particles: 200}}
      - {label: '500', parameters: {num_particles: 500}}
      - {label: '1000', parameters: {num_particles: 1000}}
  self_collision_weight:
    title: 'Self-collision weight (paper Table 3)'
    about: >-
      Goals: the five targets of `config/self_collision_targets.yaml`, whose every
      IK solution penetrates; scene cost off. With the cost on, the arm should
      stay out of self-collision (0 steps) at the price of not reaching; without
      it, it reaches into collision.
    goals: self_collision_targets
    common: {cost.scene_collision.mode: 'off'}
    rows:
      - {label: '0', parameters: {cost.self_collision.weight: 0.0}}
      - {label: '50', parameters: {cost.self_collision.weight: 50.0}}
      - {label: '1000', parameters: {cost.self_collision.weight: 1000.0}}
  # The hard poses keep every joint inside the inner 60 % of its range; the
  # self-collision targets pull joints to their limits (paper Table 4).
  joint_limit_weight:
    title: 'Joint-limit weight (paper Table 4)'
    about: >-
      Goals: the five self-collision targets, which pull joints to their limits
      (the hard poses keep every joint in the inner 60 % of its range); scene cost
      off. Steps: control steps (10 ms) with a measured joint outside the soft
      limits (`cost.joint_limits.margin` of the range inside the hard limits), summed
      over a row's poses. The paper: 1624 / 218 / 49 / 0 / 0 steps at weights 0 /
      50 / 100 / 500 / 1000.
    goals: self_collision_targets
    common: {cost.scene_collision.mode: 'off'}
    rows:
      - {label: '0', parameters: {cost.joint_limits.weight: 0.0}}
      - {label: '50', parameters: {cost.joint_limits.weight: 50.0}}
      - {label: '100', parameters: {cost.joint_limits.weight: 100.0}}
      - {label: '500', parameters: {cost.joint_limits.weight: 500.0}}
      - {label: '1000', parameters: {cost.joint_limits.weight: 1000.0}}
      # The same weights with exact joint encoders (no measurement noise): are the steps
      # beyond at high weights the noise or the arm?
      - {label: '0 exact encoders', parameters: {cost.joint_limits.weight: 0.0},
         torque_controller: {sim.position_noise: 0.0}}
      - {label: '500 exact encoders', parameters: {cost.joint_limits.weight: 500.0},
         torque_controller: {sim.position_noise: 0.0}}
      - {label: '1000 exact encoders', parameters: {cost.joint_limits.weight: 1000.0},
         torque_controller: {sim.position_noise: 0.0}}
  manipulability_weight:
    title: 'Manipulability weight (paper Fig. 6)'
    about: >-
      The six hard poses at manipulability weights 0, 10 (default) and 100.
    goals: hard_poses
    rows:
      - {label: '0', parameters: {cost.manipulability.weight: 0.0}}
      - {label: '10', parameters: {cost.manipulability.weight: 10.0}}
      - {label: '100', parameters: {cost.manipulability.weight: 100.0}}
  stop_weight:
    title: 'Stop weight (paper Fig. 6)'
    about: >-
      The six hard poses at stop weights 0, 100 (default) and 1000.
    goals: hard_poses
    rows:
      - {label: '0', parameters: {cost.stop.weight: 0.0}}
      - {label: '100', parameters: {cost.stop.weight: 100.0}}
      - {label: '1000', parameters: {cost.stop.weight: 1000.0}}
  halton_vs_random:
    title: 'Halton vs pseudo-random sampling (paper Fig. 7)'
    about: >-
      The six hard poses with the Halton B-spline sampler and the pseudo-random
      comb sampler, each at 100 and 500 particles.
    goals: hard_poses
    rows:
      - {label: halton 100, parameters: {sampler: halton_bspline, num_particles: 100}}
      - {label: random 100, parameters: {sampler: random_comb, num_particles: 100}}
      - {label: halton 500, parameters: {sampler: halton_bspline, num_particles: 500}}
      - {label: random 500, parameters: {sampler: random_comb, num_particles: 500}}
  comb_vs_bspline:
    title: 'Comb filter vs B-spline smoothing (paper Figs. 8, 9)'
    about: >-
      The six hard poses with the comb-filtered sampler, the B-spline one and the
      default mix of both.
    goals: hard_poses
    rows:
      - {label: comb, parameters: {sampler: random_comb}}
      - {label: bspline, parameters: {sampler: halton_bspline}}
      - {label: mixed, parameters: {sampler: mixed}}
  pose_norm:
    title: 'Squared (Eq 1) vs linear pose norm'
    about: >-
      The six hard poses with Eq 1's squared norms and released STORM's linear
      ones (the default).
    goals: hard_poses
    rows:
      - {label: squared (Eq 1), parameters: {cost.pose.norm: squared}}
      - {label: linear (released STORM), parameters: {cost.pose.norm: linear}}
  # Issue 3's stopping options (docs/decisions.md, "Choices"): coast-then-brake particles,
  # random noise signs, and the acceleration that Eq 2's stop bound assumes.
  stopping:
    title: 'Stopping options'
    about: >-
      The six hard poses with the defaults (random noise signs), the fixed noise set
      without them (`flip_signs` off, the default until 2026-12-17), coast-then-brake
      particles (`braking_delays` 0.1 and 0.2 s at half the limits) and both options.
    goals: hard_poses
    rows:
      - {label: defaults, parameters: {}}
      - {label: fixed signs, parameters: {flip_signs: false}}
      - {label: brake, parameters: &braking {braking_delays: [0.1, 0.2],
                                              braking_acceleration_fraction: 0.5}}
      - {label: brake fixed signs, parameters: {<<: *braking, flip_signs: false}}
  stop_acceleration_fraction:
    title: "Acceleration of Eq 2's stop bound"
    about: >-
      The six hard poses with the default `cost.stop.acceleration_fraction` and 0.02.
    goals: hard_poses
    rows:
      - {label: default, parameters: {}}
      - {label: '0.02', parameters: {cost.stop.acceleration_fraction: 0.02}}
  # Paper section 5.2.4 / Fig. 6c on issue 3's overshoot goals: the stop cost on and
  # off, at the default horizon (1.95 s) and at 30 steps of 0.02 s (0.6 s), there
  # also with the paper's costs and sampler alone.
  stop_cost_translations:
    title: 'Stop cost on the overshoot goals (paper 5.2.4, Fig. 6c)'
    about: >-
      The six position-only reaches of `config/overshoot_goals.yaml`, the stop
      cost on (100) and off, at the default horizon (1.95 s) and at 30 steps of
      0.02 s (0.6 s), there also with the paper's costs and sampler alone (no
      velocity damping, no braking particle). Overshoot: the largest distance the
      tool regains after its closest approach.
    goals: translations
    rows:
      - {label: stop 100, parameters: {}}
      - {label: stop 0, parameters: {cost.stop.weight: 0.0}}
      - {label: 0.6 s stop 100, parameters: &short_horizon {horizon: 30, uniform_steps: 30,
                                                            max_dt: 0.02}}
      - {label: 0.6 s stop 0, parameters: {<<: *short_horizon, cost.stop.weight: 0.0}}
      # The paper's costs and sampler: no velocity damping, and no braking particle
      # (its delay outlasts the horizon, so it is the mean).
      - {label: 0.6 s paper stop 100, parameters: &paper_short {
          <<: *short_horizon, cost.velocity.weight: 0.0, braking_delays: [10.0]}}
      - {label: 0.6 s paper stop 0, parameters: {<<: *paper_short, cost.stop.weight: 0.0}}
  # Issue 17's emulated planner latency (the torque_controller's lockstep_latency) on
  # the Table 2 poses, the planner's delay compensation set to the latency and off. In
  # lockstep the planner measures no latency, so 'auto' (the default) would be off.
  latency:
    title: 'Emulated planner latency'
    about: >-
      Table 2's ten goals, trials of 10 s, with the torque_controller's
      `lockstep_latency` at 0, 60 and 120 ms: every command applies that long after
      the state it was planned from. The planner's `delay_compensation` is set to
      the latency or `off` (in lockstep the planner measures no latency, so its
      default `auto` would be off).
    goals: paper_poses
    trial_duration: 10.0
    rows:
      - {label: 0 ms, parameters: {}}
      - {label: 60 ms, parameters: {delay_compensation: '0.06'},
         torque_controller: {lockstep_latency: 0.06}}
      - {label: 60 ms off, parameters: {delay_compensation: 'off'},
         torque_controller: {lockstep_latency: 0.06}}
      - {label: 120 ms, parameters: {delay_compensation: '0.12'},
         torque_controller: {lockstep_latency: 0.12}}
      - {label: 120 ms off, parameters: {delay_compensation: 'off'},
         torque_controller: {lockstep_latency: 0.12}}
  # Table 2's goals with the fixed noise set, the default until 2026-12-17: without random
  # signs the mean stalled short of most of these goals (docs/decisions.md).
  paper_poses_options:
    title: 'Table 2 goals with fixed noise signs'
    about: >-
      Table 2's ten goals, trials of 10 s, with the fixed noise set used as it is
      (`flip_signs` off, the default until 2026-12-17); compare with Table 2's row.
      The rows with 1000 particles and `cost.pose.norm: axis_angle` that this
      experiment had before random signs are in docs/decisions.md.
    goals: paper_poses
    trial_duration: 10.0
    rows:
      - {label: fixed signs, parameters: {flip_signs: false}}
# The moving obstacle (scripts/evaluate moving; scene config/scene_moving.yaml, node
# settings config/moving_obstacle.yaml): per speed of the box (m/s) and goal one trial
# in a fresh lockstep cell: hold the goal while the box crosses it, then settle s of
# sim time to be back at the goal. Tool points inside the box's path (x 0.40-0.50,
# z 0.45-0.55 m), the gripper pointing down.
moving_obstacle:
  speeds: [0.1, 0.2, 0.3, 0.4, 0.5]
  settle: 5.0
  goals:
    - {position: [0.45, 0.0, 0.5], orientation: [1.0, 0.0, 0.0, 0.0]}
    - {position: [0.45, -0.1, 0.5], orientation: [1.0, 0.0, 0.0, 0.0]}
    - {position: [0.45, 0.1, 0.5], orientation: [1.0, 0.0, 0.0, 0.0]}
    - {position: [0.42, 0.0, 0.47], orientation: [1.0, 0.0, 0.0, 0.0]}
    - {position: [0.48, 0.05, 0.53], orientation: [1.0, 0.0, 0.0, 0.0]}
