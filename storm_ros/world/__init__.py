"""The world description of the cell: table, obstacles, tray, ball (no ROS)."""
