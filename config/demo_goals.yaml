# Goal poses of scripts/demo and the closed-loop cell test: table-top reaching
# around the two obstacles of config/scene.yaml (crate at y = +0.3, post at
# y = -0.3). panda_link0, position m, quaternion (x, y, z, w); (1, 0, 0, 0) is
# the tool pointing down, as at the ready pose.
goals:
  - name: between obstacles
    position: [0.5, 0.0, 0.2]
    orientation: [1.0, 0.0, 0.0, 0.0]
  - name: over the crate
    position: [0.5, 0.3, 0.45]
    orientation: [1.0, 0.0, 0.0, 0.0]
  - name: beside the post
    position: [0.38, -0.12, 0.3]
    orientation: [1.0, 0.0, 0.0, 0.0]
  - name: tool tilted 60 deg
    position: [0.45, 0.05, 0.45]
    orientation: [0.866025, 0.0, 0.0, 0.5]
