"""storm_ros: STORM sampling-based joint-space MPC for the Franka Panda, as ROS 2 nodes."""
