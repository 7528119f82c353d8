# Parameters of the mppi_planner node; also the defaults of the ROS-free
# MPPI controller (storm_ros.mpc.mppi_settings.MPPISettings).
mppi_planner:
  ros__parameters:
    num_particles: 500
    max_particles: 2000
    horizon: 30
    base_dt: 0.02
    uniform_steps: 15
    max_dt: 0.2
    control_period: 0.01
    sampler: mixed
    bspline_fraction: 0.6
    knot_scale: 4
    comb_coefficients: [0.3, 0.4, 0.3]
    # One fixed noise set (released STORM) with random signs per sequence and joint every
    # iteration: with the same directions every iteration the mean stalled 1-9 mm short
    # of 6 of the 10 Table 2 goals; with fresh signs all 10 reached, 0.37 mm (docs/decisions.md).
    fixed_samples: true
    flip_signs: true
    seed: 0
    zero_acceleration_particles: 2
    braking_delays: [0.0]
    braking_acceleration_fraction: 0.5
    noise_std: 0.3
    min_noise_std: 0.02
    update_covariance: true
    covariance_step_size: 0.7
    temperature: 0.1
    relative_temperature: true
    discount: 0.98
    mean_step_size: 0.9
    reset_on_new_goal: false
    # Delay compensation (the node's delay_compensation): plan from the state the sent
    # trajectories command for the plan's start, so a new plan takes over without a jump;
    # the measured one moved on by the delay feeds each switch-over's tracking error back
    # 0.1 s late, which in the cell grew into oscillation (docs/realtime.md). A measured
    # state this far (rad) from the commanded one (a collision, a push) re-anchors on it.
    start_tolerance: 0.02
    # A state this far (rad) from what the plans command starts a new episode (a reset,
    # a hand-guided move). Each plan starts from a measured state, so a late or dropped
    # command leaves the arm at most one planning period behind: 0.26 rad at the fastest
    # joint limit (2.61 rad/s) over 0.1 s.
    restart_threshold: 0.5
    # One section per cost term (storm_ros.mpc.costs.registry): cost.<term>.<field>.
    cost:
      pose:
        position_weight: 150.0
        orientation_weight: 20.0
        position_axis_weights: [1.0, 1.0, 1.0]
        orientation_axis_weights: [1.0, 1.0, 1.0]
        norm: linear
      stop:
        weight: 100.0
        acceleration_fraction: 0.05
      velocity:
        weight: 5.0
      joint_limits:
        weight: 100.0
        margin: 0.1
        # The position cost starts 2 mrad inside the soft limits: without it the plan
        # crossed them by up to 0.13 mrad (paper Table 4, docs/decisions.md).
        back_off: 0.002
      manipulability:
        weight: 10.0
        threshold: 0.05
      self_collision:
        weight: 1000.0
        margin: 0.02
        model: pruned
        fallback: true
      scene_collision:
        weight: 1000.0
        mode: binary
        margin: 0.03
        interpolation: nearest
      tray_tilt:
        weight: 100.0
        limit: 0.1
      ball:
        weight: 300.0
        timeout: 0.2
    # With a stride > 1 the collision terms check steps 0..first-1, then every stride-th
    # step and the last; the others take their nearest checked step's cost, whose spheres
    # are inflated by how far they can move in between (storm_ros.mpc.costs.collision_steps).
    # Every step by default: at stride 3 (30 % faster) the inflation kept the arm out of the
    # gap between the obstacles (docs/compute.md).
    collision_first_steps: 3
    collision_step_stride: 1
    # Task: reach, or balance (ball on the hand-held tray of balance_scene_file; the
    # evaluation's settings are config/balance.yaml).
    task: reach
    balance_scene_file: config/scene_balance.yaml
    device: cpu
    # Collision kernels and scene grid (storm_ros.mpc.mppi_settings.CollisionSettings).
    compile_kernels: true
    scene_grid_resolution: 0.02
    scene_grid_lower: [-0.3, -0.8, -0.1]
    scene_grid_upper: [1.1, 0.8, 1.2]
    # Node (storm_ros.nodes.mppi_planner.PlannerNodeSettings).
    base_frame: panda_link0
    stale_state_timeout: 0.05
    shoulder_link: panda_link2
    max_reach: 0.95
    markers_period: 0.1
    diagnostics_period: 1.0
    worker_threads: 1
    worker_cpu: -1
    # Ball tracker (task balance): the measurement noise of the simulated perception
    # (torque_controller sim.ball_position_noise), white-noise acceleration, restart gate.
    ball_measurement_noise: 0.002
    ball_acceleration_noise: 0.5
    ball_gate: 0.03
    # Plan for the moment the command takes effect: 'auto' (the 90th percentile of the
    # recent state-to-command latencies, 0 in lockstep), 'off', or seconds.
    delay_compensation: auto
    # Rate governor (opt-in): lower num_particles down to min_particles while a plan takes
    # longer than the control period, raise it back when there is time.
    adaptive_particles: false
    min_particles: 100
