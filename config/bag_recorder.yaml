# bag_recorder: raw subscriptions -> rosbag2 bag (storm_ros.nodes.bag_recorder).
bag_recorder:
  ros__parameters:
    topics:
      - /joint_states
      - /storm/joint_states_filtered
      - /storm/command
      - /goal_pose
      - /storm/ee_pose
      - /diagnostics
      - /storm/scene_points
      - /storm/resets
    # Bag folder; empty: bags/storm_<local date and time> under the working directory.
    output: ''
    storage: mcap
    # How often topics not yet recorded are looked for in the graph (s, steady time).
    discovery_period: 0.5
    # Subscription queue depth: messages kept while the callback falls behind.
    queue_depth: 1000
    # Longest time a received message waits in memory before it goes to the file
    # (s, steady time): MCAP chunk closed, file buffer emptied / sqlite3 committed.
    # A kill -9 loses at most this much; SIGINT / SIGTERM lose nothing.
    flush_period: 1.0
