# Published Panda reference values, used by test_kinematics.py: the modified DH table and
# the control-parameters table of frankaemika/docs, the FCI echo_robot_state example.

# Frame origins (m) and orientations (quaternion w x y z, 4 decimals) from the DH table
# in panda_link0.
frames_at_zero:
  q: [0, 0, 0, 0, 0, 0, 0]
  frames:
    panda_link1: [0, 0, 0.333, 1, 0, 0, 0]
    panda_link2: [0, 0, 0.333, 0.7071, -0.7071, 0, 0]
    panda_link3: [0, 0, 0.649, 1, 0, 0, 0]
    panda_link4: [0.0825, 0, 0.649, 0.7071, 0.7071, 0, 0]
    panda_link5: [0, 0, 1.033, 1, 0, 0, 0]
    panda_link6: [0, 0, 1.033, 0.7071, 0.7071, 0, 0]
    panda_link7: [0.088, 0, 1.033, 0, 1, 0, 0]
    panda_link8: [0.088, 0, 0.926, 0, 1, 0, 0]
    panda_hand: [0.088, 0, 0.926, 0, 0.9239, 0.3827, 0]
    panda_hand_tcp: [0.088, 0, 0.8226, 0, 0.9239, 0.3827, 0]
frames_at_ready:
  q: [0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
  frames:
    panda_link1: [0, 0, 0.333, 1, 0, 0, 0]
    panda_link2: [0, 0, 0.333, 0.6533, -0.6533, -0.2706, -0.2706]
    panda_link3: [-0.2234, 0, 0.5564, 0.9239, 0, -0.3827, 0]
    panda_link4: [-0.1651, 0, 0.6148, 0.5, 0.5, 0.5, -0.5]
    panda_link5: [0.2189, 0, 0.6973, 0.7071, 0, 0.7071, 0]
    panda_link6: [0.2189, 0, 0.6973, 0.7071, 0.7071, 0, 0]
    panda_link7: [0.3069, 0, 0.6973, 0, 0.9239, -0.3827, 0]
    panda_link8: [0.3069, 0, 0.5903, 0, 0.9239, -0.3827, 0]
    panda_hand: [0.3069, 0, 0.5903, 0, 1, 0, 0]
    panda_hand_tcp: [0.3069, 0, 0.4869, 0, 1, 0, 0]

# The FCI echo_robot_state example, nominal FK of hand_tcp (m).
fci_example:
  q: [0.0167305, -0.762614, -0.0207622, -2.34352, -0.0305686, 1.53975, 0.753872]
  hand_tcp: [0.305468, -0.008141, 0.483199]

# Franka control-parameters table.
joint_limits:
  lower: [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973]
  upper: [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973]
  velocity: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
  acceleration: [15, 7.5, 10, 12.5, 15, 20, 20]
  jerk: [7500, 3750, 5000, 6250, 7500, 10000, 10000]
  effort: [87, 87, 87, 87, 12, 12, 12]
  effort_rate: [1000, 1000, 1000, 1000, 1000, 1000, 1000]
