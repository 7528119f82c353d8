# Real time on a CPU-only machine: parameter overrides per node, on top of each node's own
# parameter file. scripts/demo (without --lockstep) starts the cell with them; with
# ros2 run, add --params-file config/realtime.yaml to the planner. 500 particles take
# about 66 ms a plan on two shared cores (about 6 plans/s; measured: 3 of the 4 demo goals
# in 15 s); 200 particles about 40 ms (16 plans/s; 4 of 4). docs/realtime.md has the runs.
mppi_planner:
  ros__parameters:
    num_particles: 200
