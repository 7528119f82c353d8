# Real time on a CPU-only machine: parameter overrides per node, on top of each node's own
# parameter file. scripts/demo (without --lockstep) starts the cell with them; with
# ros2 run, add --params-file config/realtime.yaml to the planner. 200 particles made 97
# plans/s on two cores in the machine's fast state and about 40 in its slow one (the
# loop benchmark in docs/benchmarks.md); the demo reached its 4 goals in both (docs/realtime.md).
mppi_planner:
  ros__parameters:
    num_particles: 200
