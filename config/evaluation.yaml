# The paper's reaching experiments in the simulated cell (scripts/evaluate reaching).
# Every trial starts at the ready pose (torque_controller ~/reset), sends one goal
# and lasts trial_duration s of sim time; its metrics are storm_ros.bag.metrics'.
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
  # As far from the ready pose as the paper's Table 2 poses (storm_ros.evaluation.table2_goals).
  paper_poses:
    file: config/table2_goals.yaml
    key: goals
    indices: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
# Table 2 (planner defaults): reaches of 0.7-0.8 m take longer than the ablations' trials.
table2:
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
    goals: hard_poses
    rows:
      - {label: '100', parameters: {num_particles: 100}}
      - {label: '200', parameters: {num_particles: 200}}
      - {label: '500', parameters: {num_particles: 500}}
      - {label: '1000', parameters: {num_particles: 1000}}
  self_collision_weight:
    goals: self_collision_targets
    common: {scene_collision_mode: 'off'}
    rows:
      - {label: '0', parameters: {collision_weight: 0.0}}
      - {label: '50', parameters: {collision_weight: 50.0}}
      - {label: '1000', parameters: {collision_weight: 1000.0}}
  # The hard poses keep every joint inside the inner 60 % of its range; the
  # self-collision targets pull joints to their limits (paper Table 4).
  joint_limit_weight:
    goals: self_collision_targets
    common: {scene_collision_mode: 'off'}
    rows:
      - {label: '0', parameters: {joint_limit_weight: 0.0}}
      - {label: '50', parameters: {joint_limit_weight: 50.0}}
      - {label: '100', parameters: {joint_limit_weight: 100.0}}
      - {label: '500', parameters: {joint_limit_weight: 500.0}}
      - {label: '1000', parameters: {joint_limit_weight: 1000.0}}
  manipulability_weight:
    goals: hard_poses
    rows:
      - {label: '0', parameters: {manipulability_weight: 0.0}}
      - {label: '10', parameters: {manipulability_weight: 10.0}}
      - {label: '100', parameters: {manipulability_weight: 100.0}}
  stop_weight:
    goals: hard_poses
    rows:
      - {label: '0', parameters: {stop_weight: 0.0}}
      - {label: '100', parameters: {stop_weight: 100.0}}
      - {label: '1000', parameters: {stop_weight: 1000.0}}
  halton_vs_random:
    goals: hard_poses
    rows:
      - {label: halton 100, parameters: {sampler: halton_bspline, num_particles: 100}}
      - {label: random 100, parameters: {sampler: random_comb, num_particles: 100}}
      - {label: halton 500, parameters: {sampler: halton_bspline, num_particles: 500}}
      - {label: random 500, parameters: {sampler: random_comb, num_particles: 500}}
  comb_vs_bspline:
    goals: hard_poses
    rows:
      - {label: comb, parameters: {sampler: random_comb}}
      - {label: bspline, parameters: {sampler: halton_bspline}}
      - {label: mixed, parameters: {sampler: mixed}}
  pose_norm:
    goals: hard_poses
    rows:
      - {label: squared (Eq 1), parameters: {pose_norm: squared}}
      - {label: linear (released STORM), parameters: {pose_norm: linear}}
  # Issue 3's stopping options (README "Choices"): coast-then-brake particles,
  # random noise signs, and the acceleration that Eq 2's stop bound assumes.
  stopping:
    goals: hard_poses
    rows:
      - {label: defaults, parameters: {}}
      - {label: flips, parameters: {flip_signs: true}}
      - {label: brake, parameters: &braking {braking_delays: [0.1, 0.2],
                                              braking_acceleration_fraction: 0.5}}
      - {label: both, parameters: {<<: *braking, flip_signs: true}}
  stop_acceleration_fraction:
    goals: hard_poses
    rows:
      - {label: default, parameters: {}}
      - {label: '0.02', parameters: {stop_acceleration_fraction: 0.02}}
  # Paper section 5.2.4 / Fig. 6c on issue 3's overshoot goals: the stop cost on and
  # off, at the default horizon (1.95 s) and at 30 steps of 0.02 s (0.6 s), there
  # also with the paper's costs and sampler alone.
  stop_cost_translations:
    goals: translations
    rows:
      - {label: stop 100, parameters: {}}
      - {label: stop 0, parameters: {stop_weight: 0.0}}
      - {label: 0.6 s stop 100, parameters: &short_horizon {horizon: 30, uniform_steps: 30,
                                                            max_dt: 0.02}}
      - {label: 0.6 s stop 0, parameters: {<<: *short_horizon, stop_weight: 0.0}}
      # The paper's costs and sampler: no velocity damping, and no braking particle
      # (its delay outlasts the horizon, so it is the mean).
      - {label: 0.6 s paper stop 100, parameters: &paper_short {
          <<: *short_horizon, velocity_weight: 0.0, braking_delays: [10.0]}}
      - {label: 0.6 s paper stop 0, parameters: {<<: *paper_short, stop_weight: 0.0}}
  # Issue 17's emulated planner latency (the torque_controller's lockstep_latency) on
  # the Table 2 poses, the planner's delay compensation set to the latency and off. In
  # lockstep the planner measures no latency, so 'auto' (the default) would be off.
  latency:
    goals: hard_poses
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
# The moving obstacle (scripts/evaluate moving; scene config/scene_moving.yaml, node
# settings config/moving_obstacle.yaml): per speed of the box (m/s) one lockstep cell,
# one trial per goal: reset, hold the goal while the box crosses it, then settle s of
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
