# Parameters of the pointcloud_filter node; also the defaults of the ROS-free
# scene perception (storm_ros.perception.cloud_filter.PointCloudFilterSettings).
# The camera-to-base extrinsic is the camera.* group of config/camera.yaml.
pointcloud_filter:
  ros__parameters:
    mode: static
    static_frames: 3
    # Workspace box in panda_link0 (m): the table top and what stands on it.
    workspace_min: [-0.6, -1.0, -0.02]
    workspace_max: [1.2, 1.0, 1.2]
    voxel_size: 0.02
    outlier_filter: statistical
    outlier_neighbors: 8
    outlier_std_ratio: 3.0
    outlier_radius: 0.05
    mask_margin: 0.03
    robot_point_spacing: 0.01
    joint_state_tolerance: 0.05
