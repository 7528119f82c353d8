"""rclpy nodes: thin wrappers around one core object each, plus shared message helpers."""
