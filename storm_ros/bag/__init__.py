"""rosbag2 recording (the bag_recorder node's core), reading and the paper's metrics."""
