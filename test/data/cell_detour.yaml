# A goal low behind the crate of config/scene.yaml. The straight line from the
# ready pose's tool point (0.31, 0.00, 0.49) to it crosses the crate (x 0.4-0.6,
# y 0.25-0.35, z 0-0.3) at y = 0.3, x 0.42, z 0.29, so the hand must go over the
# crate; a configuration reaching the goal with 4 cm clearance exists.
goal:
  name: behind the crate
  position: [0.5, 0.52, 0.15]
  orientation: [1.0, 0.0, 0.0, 0.0]
