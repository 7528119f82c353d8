# The simulated cell (torque_controller's MuJoCo scene): a table the robot stands
# on and static obstacles. Frame panda_link0 (m); orientation is a quaternion
# (x, y, z, w), identity when left out. Shapes and their size:
#   box [x, y, z] full extents; sphere [radius]; cylinder [radius, height] (axis z);
#   plane [x, y] full extents (0 = infinite), the half-space below it is solid.
# The table top lies 1 mm below the base (z = 0) so the base stands on it without
# touching it. The two obstacles flank the reaching workspace in front of the robot
# (x 0.4-0.6 m, |y| 0.25-0.35 m): the ready-pose arm and goals between and above
# them stay reachable.
table:
  name: table
  shape: box
  position: [0.45, 0.0, -0.026]
  size: [1.6, 1.4, 0.05]
obstacles:
  - name: crate
    shape: box
    position: [0.5, 0.3, 0.149]
    size: [0.2, 0.1, 0.3]
  - name: post
    shape: cylinder
    position: [0.5, -0.3, 0.199]
    size: [0.05, 0.4]
