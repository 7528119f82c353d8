# The ball-balancing task (STORM paper section 4.1): parameter overrides per node, on
# top of each node's own parameter file. scripts/evaluate balance and
# test/test_balance.py start the cell with them (storm_ros.tooling.evaluation.balance); with
# ros2 run, add --params-file config/balance.yaml. The planner models the tray of the
# simulator's scene file (the evaluation sets its balance_scene_file from sim.scene_file).
torque_controller:
  ros__parameters:
    # No obstacles, so no point cloud (and no pointcloud_filter).
    camera_mode: disabled
    sim:
      scene_file: config/scene_balance.yaml
mppi_planner:
  ros__parameters:
    task: balance
    # The arm hardly moves: fewer particles and no self-collision term keep the loop
    # fast; no scene, so no scene-collision term.
    num_particles: 200
    cost:
      self_collision:
        model: none
      scene_collision:
        mode: 'off'
      # The tray stays where it starts (the held pose) but may tilt: that is the task.
      pose:
        orientation_weight: 5.0
