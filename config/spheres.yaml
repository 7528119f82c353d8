# Collision-sphere model of the Panda: the one sphere file of storm_ros.
#
# Source: STORM's content/configs/robot/franka_real_robot.yml (NVlabs/storm; the
# same spheres ship in cuRobo v0.7.8 spheres/franka_real_robot.yml).
# Chosen because it is the set STORM ran on the real Panda, and of the published
# sets it covers the link meshes best: every arm link to within 2 cm (union over
# links), the fingers fully, and the base to within 4 cm (against franka_ros's collision meshes).
#
# Each sphere is [x, y, z, radius] in the URDF frame of its link (m).
# Used by: self-collision (analytic distance, jointNERF labels), scene collision
# (distance grid queries) and point-cloud body masking.
spheres:
  panda_link0:
    - [-0.08, 0.0, 0.05, 0.06]
    - [0.0, 0.0, 0.05, 0.08]
  panda_link1:
    - [0.0, -0.08, 0.0, 0.1]
    - [0.0, -0.03, 0.0, 0.1]
    - [0.0, 0.0, -0.12, 0.06]
    - [0.0, 0.0, -0.17, 0.06]
  panda_link2:
    - [0.0, 0.0, 0.03, 0.1]
    - [0.0, 0.0, 0.08, 0.1]
    - [0.0, -0.12, 0.0, 0.06]
    - [0.0, -0.17, 0.0, 0.06]
  panda_link3:
    - [0.0, 0.0, -0.06, 0.05]
    - [0.0, 0.0, -0.1, 0.06]
    - [0.08, 0.06, 0.0, 0.055]
    - [0.08, 0.02, 0.0, 0.055]
  panda_link4:
    - [0.0, 0.0, 0.02, 0.055]
    - [0.0, 0.0, 0.06, 0.055]
    - [-0.08, 0.095, 0.0, 0.06]
    - [-0.08, 0.06, 0.0, 0.055]
  panda_link5:
    - [0.0, 0.055, 0.0, 0.05]
    - [0.0, 0.085, 0.0, 0.055]
    - [0.0, 0.0, -0.22, 0.05]
    - [0.0, 0.05, -0.18, 0.045]
    - [0.015, 0.08, -0.14, 0.03]
    - [0.015, 0.085, -0.11, 0.03]
    - [0.015, 0.09, -0.08, 0.03]
    - [0.015, 0.095, -0.05, 0.03]
    - [-0.015, 0.08, -0.14, 0.03]
    - [-0.015, 0.085, -0.11, 0.03]
    - [-0.015, 0.09, -0.08, 0.03]
    - [-0.015, 0.095, -0.05, 0.03]
  panda_link6:
    - [0.0, 0.0, 0.0, 0.05]
    - [0.08, 0.035, 0.0, 0.052]
    - [0.08, -0.01, 0.0, 0.05]
  panda_link7:
    - [0.0, 0.0, 0.07, 0.05]
    - [0.02, 0.04, 0.08, 0.025]
    - [0.04, 0.02, 0.08, 0.025]
    - [0.04, 0.06, 0.085, 0.02]
    - [0.06, 0.04, 0.085, 0.02]
  panda_hand:
    - [0.0, -0.08, 0.01, 0.03]
    - [0.0, -0.045, 0.01, 0.03]
    - [0.0, -0.015, 0.01, 0.03]
    - [0.0, 0.015, 0.01, 0.03]
    - [0.0, 0.045, 0.01, 0.03]
    - [0.0, 0.08, 0.01, 0.03]
    - [0.0, 0.065, -0.02, 0.05]
    - [0.0, -0.08, 0.05, 0.05]
    - [0.0, -0.045, 0.05, 0.05]
    - [0.0, -0.015, 0.05, 0.05]
    - [0.0, 0.015, 0.05, 0.05]
    - [0.0, 0.045, 0.05, 0.05]
    - [0.0, 0.08, 0.05, 0.05]
    - [0.0, 0.08, 0.08, 0.05]
    - [0.0, -0.08, 0.08, 0.05]
    - [0.0, 0.05, 0.08, 0.05]
    - [0.0, -0.05, 0.08, 0.05]
    - [0.0, 0.0, 0.08, 0.05]
  panda_leftfinger:
    - [0.0, 0.01, 0.034, 0.02]
  panda_rightfinger:
    - [0.0, -0.01, 0.034, 0.02]

# Link pairs whose spheres overlap by construction (neighbours through a joint,
# or too close on the chain to ever reach each other): excluded from the
# self-collision distance. cuRobo's self_collision_ignore list for these sphere
# sets (cuRobo v0.7.8 franka.yml), symmetric.
self_collision_ignore:
  panda_link0: [panda_link1, panda_link2]
  panda_link1: [panda_link2, panda_link3, panda_link4]
  panda_link2: [panda_link3, panda_link4]
  panda_link3: [panda_link4, panda_link6]
  panda_link4: [panda_link5, panda_link6, panda_link7, panda_link8]
  panda_link5: [panda_link6, panda_link7, panda_hand, panda_leftfinger, panda_rightfinger]
  panda_link6: [panda_link7, panda_hand, panda_leftfinger, panda_rightfinger]
  panda_link7: [panda_hand, panda_leftfinger, panda_rightfinger]
  panda_hand: [panda_leftfinger, panda_rightfinger]
  panda_leftfinger: [panda_rightfinger]

# Body masking of the point-cloud filter: spheres grow by the filter's
# mask_margin (default 0.03 m) plus, for the links below, this extra (m). A
# link's body (its URDF collision geometry, which MuJoCo renders too) reaches
# out of its own spheres by up to: link0 0.089 (the base block's corners; the
# real base mesh of franka_ros 0.04), link3 0.063, link4 0.060,
# link5 0.063 (capsule ends and the forearm cylinder rim), every other link
# <= 0.026. Extra = that gap - 0.03, rounded up to 5 mm, so every surface point
# of the body is masked in any configuration
# (test/test_robot_body.py::test_mask_covers_collision_geometry).
mask_extra_margin:
  panda_link0: 0.06
  panda_link3: 0.035
  panda_link4: 0.03
  panda_link5: 0.035
