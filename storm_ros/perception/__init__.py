"""Point-cloud perception: scene cloud filtering and robot-body masking (ROS-free)."""
