"""MuJoCo simulation of the Panda cell: scene, model, simulator, depth camera (no ROS)."""
