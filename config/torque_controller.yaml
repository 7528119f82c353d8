# torque_controller: MuJoCo cell + Eq 8 torque law at 1 kHz (storm_ros.nodes.torque_controller).
# The camera (pose, intrinsics, ranges) is config/camera.yaml, the scene config/scene.yaml,
# joint limits and named configurations config/robot.yaml.
torque_controller:
  ros__parameters:
    # realtime: physics paced at 1 kHz against the wall clock; lockstep: at every
    # control tick wait for the command planned from that tick's state (tests, evaluations).
    mode: realtime
    control_period: 0.01
    # Realtime: physics steps run back to back per wake-up of the physics thread (each
    # control tick ends a burst; the torque law still runs every step). A wake-up per 5 ms
    # instead of per 1 ms: the cell 3.4 % of a core less here, latency +0.5 ms
    # (docs/realtime.md).
    realtime_burst: 5
    # Lockstep: longest wall-clock wait for the command of a tick; after it the cell
    # runs at wall-clock pace (watchdog braking) until the next command.
    lockstep_timeout: 5.0
    # ... and for the very first command, while the planner process starts up.
    lockstep_startup_timeout: 120.0
    # Lockstep: after a streamed camera frame, longest wall-clock wait for its scene to be
    # settled (the planner holds its grid, or the filter needs none); 0: no wait.
    lockstep_frame_timeout: 2.0
    # Lockstep: a command reaches the controller this long after it came in (s, whole
    # 1 ms steps), so a slow planner's effect is reproduced on any machine; 0: none.
    lockstep_latency: 0.0
    # stream: clouds at camera_rate (Hz of sim time, best effort); latched: one cloud
    # after start-up and each reset, transient-local (static scenes); disabled.
    camera_mode: stream
    camera_rate: 15.0
    # Period of /diagnostics (s of steady wall time): physics rate, real-time factor, watchdog.
    diagnostics_period: 1.0
    # Scenes with a ball: rate of /ball/position and /ball/ground_truth (Hz of sim time),
    # the paper's 30 Hz perception.
    ball_rate: 30.0
    controller:
      # Kp: franka_ros joint impedance example (Nm/rad). Kd (Nm s/rad): critical damping
      # 2 sqrt(Kp M_ii) at the ready pose with the rotor inertia below (the example's
      # [50, 50, 50, 20, 20, 20, 10] leaves joint 4 at damping ratio 0.4, the wrist at 2).
      kp: [600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0]
      kd: [40.0, 60.0, 50.0, 50.0, 12.0, 10.0, 5.0]
      # Watchdog: brake when the time runs trajectory_timeout (s) past the stamp of the held
      # trajectory (the state it was planned from) with no newer one; the brake decelerates
      # all joints together at most brake_deceleration x their acceleration limits (0.5
      # keeps the measured peak below 0.7 x the limits).
      trajectory_timeout: 0.3
      brake_deceleration: 0.5
    sim:
      scene_file: config/scene.yaml
      # Reflected rotor inertia per joint (MuJoCo armature, kg m^2), Menagerie's value for
      # the Panda's geared drives. Also what keeps the explicit 1 ms PD robust: without
      # it joint 7 has 0.0067 kg m^2 and chatters for Kd above 2 M / h = 13 Nm s/rad.
      rotor_inertia: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
      # A named configuration of config/robot.yaml, or one number per joint (rad).
      initial_configuration: ready
      # Noise of the published /joint_states (rad, rad/s; the torque law uses the true
      # state). Velocity noise as raw Franka dq, large enough that the filter matters.
      position_noise: 1.0e-4
      velocity_noise: 0.02
      noise_seed: 0
      # Noise of the measured ball position (scenes with a ball), per axis (m): a
      # blob tracker on an aligned depth image, as in the paper's perception.
      ball_position_noise: 0.002
    # Depth camera errors: range noise along each ray (m), share of pixels with no return.
    depth:
      range_noise: 0.002
      dropout: 0.01
