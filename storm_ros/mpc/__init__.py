"""STORM's MPPI controller (ROS-free): sampling, rollout, cost terms, update."""
