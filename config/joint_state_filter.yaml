# Parameters of the joint_state_filter node; also the defaults of the ROS-free
# filter (storm_ros.estimation.predictive_ema.JointStateFilterSettings).
joint_state_filter:
  ros__parameters:
    # EMA weights of a new measurement (1: raw), chosen on the simulator's reaching
    # motion (test/data/joint_state_reaching.npz; python -m storm_ros.estimation.filter_accuracy).
    # Velocity 0.1: 4.1x lower RMS error than raw, no lag; a model error (commanded
    # vs actual acceleration) decays in (1 - 0.1) / 0.1 = 9 ms, about one control
    # period (0.05 would give 5.3x but 19 ms). Position 0.2: near the RMS optimum
    # (2.7x lower than raw; 0.1 gives 2.6x, 0.5 1.7x).
    position_coefficient: 0.2
    velocity_coefficient: 0.1
    # A joint measured this far from the prediction (rad) resets the filter.
    reset_threshold: 0.2
    # Commands stamped longer ago than this (s) stop driving the prediction: the
    # torque controller's usable trajectory (controller.trajectory_timeout).
    command_timeout: 0.3
    # Publish the first filtered state of every control period (s): the planner and the
    # point-cloud filter read 100 Hz instead of the 1 kHz measurements.
    publish_period: 0.01
    # Lockstep only (the cell launcher sets it there): the states after a published one
    # wait for the command planned from it, so every run predicts with the same command
    # (storm_ros.estimation.lockstep_order). 0 here: never wait.
    lockstep_wait: 0.0
    # Real time: after publishing a state, sleep until 2 ms before the next one is due and
    # fold the 1 kHz states between in one burst: 12-13 % of a core against 17 % taking
    # each as it arrives (fast host state, docs/realtime.md). Off with publish_period 0
    # or lockstep_wait > 0.
    pause_between_ticks: true
