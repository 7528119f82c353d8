"""ROS-side tooling: the cell launcher and monitor, demo, evaluations, benchmarks."""
