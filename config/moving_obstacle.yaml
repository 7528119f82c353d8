# The moving-obstacle scene (issue 19, the paper's "future work"): parameter overrides
# per node, on top of each node's own parameter file. scripts/evaluate moving and
# test/test_moving_cell.py start the cell with them (storm_ros.tooling.evaluation.moving); with
# ros2 run, add --params-file config/moving_obstacle.yaml. The monitor and the
# evaluation measure clearance against the simulator's sim.scene_file.
torque_controller:
  ros__parameters:
    sim:
      scene_file: config/scene_moving.yaml
pointcloud_filter:
  ros__parameters:
    # A new scene cloud from every camera frame (15 Hz), so the planner's grid follows
    # the box; the static capture would keep the box where it rested at start-up.
    mode: streaming
mppi_planner:
  ros__parameters:
    # The grid shows the box where it was, not where it is going: a wider margin makes
    # the arm give way earlier. Measured in lockstep at 0.3 m/s: margin 0.03 m, 1003
    # steps in contact; 0.08 m, none, sphere clearance >= 38 mm (docs/moving.md).
    cost:
      scene_collision:
        margin: 0.08
