"""
The /diagnostics names that readers depend on: status names and value keys.

The nodes write them; the bag reader, cell_monitor, demo, evaluation and bench
read them. A status is found by the end of its name
(``CellMonitor.status_values``). A key with %s takes 'median' or 'p95'
(storm_ros.nodes.diagnostics.median_and_p95 writes them, ``reported_median_and_p95``
reads them).
"""

from storm_ros.mpc.mppi_settings import PLANNER_NODE

SIMULATOR = 'simulator'
"""torque_controller's status of the simulated cell ('<node>: simulator')."""
SIM_TIME = 'sim_time'
PHYSICS_RATE = 'physics_rate_hz'
REAL_TIME_FACTOR = 'real_time_factor'
WATCHDOG_STATE = 'watchdog_state'
WATCHDOG_BRAKES = 'watchdog_brakes'
COMMAND_LATENCY = 'command_latency_%s_ms'
START_ERROR = 'start_error_%s_mm'
COMMANDS = 'commands_%s'
"""Commands received, by outcome (storm_ros.control.torque_law: ACCEPTED, STALE, REJECTED)."""
STEPS = '%s_steps'
"""Physics steps, by counter (storm_ros.sim.simulated_cell.STEP_COUNTERS)."""

CONTROLLER = 'controller'
"""mppi_planner's status of its optimiser ('<node>/controller')."""
PLANNER = f'{PLANNER_NODE}/{CONTROLLER}'
WORKER_STEP = 'latency_%s_ms'
WORKER_STEPS = 'latencies_ms'
"""The worker step times (ms) since the previous status, space-separated."""
START_DELAY = 'start_delay_ms'
PARTICLES_IN_USE = 'particles_in_use'
GOAL_APPLIED_AT = 'goal_applied_at'
SCENE_AGE = 'scene_age_%s_ms'

PLANNER_REPORTER = f'/{PLANNER_NODE}'
"""mppi_planner's fault reporter (storm_ros.nodes.diagnostics): its counters below."""
SCENE_CLOUDS = 'scene clouds'
GOALS_ACCEPTED = 'goals accepted'
PUBLISHED = 'published'
"""The joint_state_filter's count of filtered states published."""


def reported_median_and_p95(values: dict, key: str) -> tuple[str, str]:
    """Return the median and p95 a status reports under ``key`` (with %s); 'n/a' if absent."""
    return values.get(key % 'median', 'n/a'), values.get(key % 'p95', 'n/a')
