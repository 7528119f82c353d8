"""MuJoCo simulation of the Panda cell: model, simulator, depth camera, lockstep gates (no ROS)."""
