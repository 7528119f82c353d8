"""The 1 kHz joint torque controller (paper Eq 8) and its command watchdog (no ROS)."""
