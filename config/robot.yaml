# What the URDF cannot say about the Panda. Position, velocity and effort limits,
# frames and inertias live in urdf/panda.urdf; the collision spheres in
# config/spheres.yaml.

# Franka control-parameters table (frankaemika/docs control_parameters.rst; same values as
# libfranka 0.9.2 rate_limiting.h). Units rad/s^2, rad/s^3, Nm/s.
joint_limits:
  panda_joint1: {max_acceleration: 15.0, max_jerk: 7500.0, max_effort_rate: 1000.0}
  panda_joint2: {max_acceleration: 7.5, max_jerk: 3750.0, max_effort_rate: 1000.0}
  panda_joint3: {max_acceleration: 10.0, max_jerk: 5000.0, max_effort_rate: 1000.0}
  panda_joint4: {max_acceleration: 12.5, max_jerk: 6250.0, max_effort_rate: 1000.0}
  panda_joint5: {max_acceleration: 15.0, max_jerk: 7500.0, max_effort_rate: 1000.0}
  panda_joint6: {max_acceleration: 20.0, max_jerk: 10000.0, max_effort_rate: 1000.0}
  panda_joint7: {max_acceleration: 20.0, max_jerk: 10000.0, max_effort_rate: 1000.0}

base_link: panda_link0
end_effector_link: panda_hand_tcp

# Named joint configurations (rad), joint order panda_joint1..7.
# ready: libfranka examples' q_goal = franka_ros start_pose
# (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4).
named_configurations:
  ready: [0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966,
          0.7853981633974483]
