# Real time on a CPU-only machine: parameter overrides per node, on top of each node's own
# parameter file. scripts/demo (without --lockstep) starts the cell with them; with
# ros2 run, add --params-file config/realtime.yaml to the planner. On two cores 500
# particles take about 46 ms a plan (13 plans/s), 200 about 29 ms (26 plans/s); both
# reached the 4 demo goals on a quiet machine, but beside a busy core 500 missed one and
# 200 did not (docs/realtime.md).
mppi_planner:
  ros__parameters:
    num_particles: 200
