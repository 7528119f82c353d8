"""
Topic and service names of the cell, in one place (the README's topic table explains them).

Absolute names: every node and tool of the cell uses them as they are.
"""

JOINT_STATES = '/joint_states'
"""sensor_msgs/JointState: the measured arm, 1 kHz (torque_controller)."""
FILTERED_JOINT_STATES = '/storm/joint_states_filtered'
"""sensor_msgs/JointState: the predictive EMA filter's states, 100 Hz (joint_state_filter)."""
COMMAND = '/storm/command'
"""trajectory_msgs/JointTrajectory: the planned trajectory (mppi_planner)."""
GOAL = '/goal_pose'
"""geometry_msgs/PoseStamped: the end-effector goal (the user)."""
CAMERA_POINTS = '/camera/depth/points'
"""sensor_msgs/PointCloud2: the depth camera, optical frame (torque_controller's camera)."""
SCENE_POINTS = '/storm/scene_points'
"""sensor_msgs/PointCloud2: the scene with the robot masked out, base frame (pointcloud_filter)."""
ROBOT_POINTS = '/storm/robot_points'
"""sensor_msgs/PointCloud2: points on the robot's surface, base frame (pointcloud_filter)."""
FRAME_SETTLED = '/storm/frame_settled'
"""std_msgs/Header: a camera frame's stamp, once its scene is settled (filter or planner)."""
EE_POSE = '/storm/ee_pose'
"""geometry_msgs/PoseStamped: the planned end-effector pose (mppi_planner)."""
ROLLOUTS = '/storm/rollouts'
"""visualization_msgs/MarkerArray: the best rollouts and the goal (mppi_planner)."""
CLOCK = '/clock'
"""rosgraph_msgs/Clock: sim time at every control tick (torque_controller)."""
DIAGNOSTICS = '/diagnostics'
"""diagnostic_msgs/DiagnosticArray: every node's status."""
BALL_POSITION = '/ball/position'
"""geometry_msgs/PointStamped: the measured ball, base frame (balance scenes)."""
BALL_GROUND_TRUTH = '/ball/ground_truth'
"""geometry_msgs/PointStamped: the true ball centre, tray frame (balance scenes)."""
RESET_SERVICE = '/torque_controller/reset'
"""std_srvs/Trigger: put the simulated arm back at its initial configuration."""
RESETS = '/storm/resets'
"""std_msgs/Header: stamped with the sim time of each reset, latched (torque_controller)."""
