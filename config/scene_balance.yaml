# The ball-balancing cell (STORM paper section 4.1): the table of config/scene.yaml
# (base: its sections are the defaults here) without the obstacles, a flat tray
# rigidly held by the hand and a ball free to roll on it.
# tray: the tray frame (origin at the centre of the top surface, z its normal) in the
#   end-effector frame panda_hand_tcp: position (m) and quaternion (x, y, z, w);
#   (1, 0, 0, 0) turns the tray normal against the tool z axis, so the tray is level
#   (and aligned with panda_link0) when the tool points down. The surface lies 6 cm
#   past the tool centre, so a ball on it passes below the fingertips.
#   size: full extents x, y and thickness (m); mass (kg).
# ball: radius (m), mass (kg) of a hollow ball (a table-tennis ball: 40 mm, 2.7 g; its
#   weight on the tray is not in the torque law's model, a heavier ball sags the arm);
#   each episode starts with it at rest at a distance from the tray centre drawn
#   uniformly from initial_offset [min, max] (m), in a random direction.
base: config/scene.yaml
obstacles: []
tray:
  position: [0.0, 0.0, 0.06]
  orientation: [1.0, 0.0, 0.0, 0.0]
  size: [0.3, 0.3, 0.01]
  mass: 0.2
ball:
  radius: 0.02
  mass: 0.0027
  initial_offset: [0.05, 0.1]
