# The fixed depth camera of the cell, shared by the simulated camera
# (torque_controller) and the point-cloud filter's camera-to-base extrinsic.
# A ROS parameter file for every node (/**); values under "camera.".
/**:
  ros__parameters:
    camera:
      frame_id: camera_depth_optical_frame
      # Optical frame (z forward, x right, y down) in panda_link0: position (m) and
      # quaternion (x, y, z, w). Looks at the table-top workspace from the front right.
      position: [1.35, -0.45, 0.85]
      orientation: [-0.747075, -0.461718, 0.251416, 0.406799]
      # Pinhole intrinsics of the 848x480 depth stream (Intel RealSense D455-like, px).
      width: 848
      height: 480
      fx: 430.0
      fy: 430.0
      cx: 424.0
      cy: 240.0
      # Render every n-th pixel in both directions (4: 212 x 120 rays).
      downsample: 4
      min_range: 0.3
      max_range: 3.0
