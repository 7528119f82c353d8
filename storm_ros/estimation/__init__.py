"""Joint-state estimation: the predictive EMA filter of the measured arm state (ROS-free)."""
