"""
The joint-state filter against the simulator: a recorded reaching motion and its numbers.

``record_reaching()`` drives the simulated arm (storm_ros.sim, torque law of
storm_ros.control) along a minimum-jerk joint-space motion, commanded at the
control rate as a planner would (point 0: desired q, qd, qdd at the tick), and
records the true and the noisy measured state at every 1 ms step plus every
command. ``filter_recording()`` replays it through the filter in the order the
nodes see it in lockstep (the state of a tick, then the command planned from
it); ``filter_metrics()`` compares raw and filtered against the truth.

``python -m storm_ros.estimation.filter_accuracy [--write FILE]`` records the motion,
prints the numbers and optionally saves the recording (the test fixture
test/data/joint_state_reaching.npz).
"""

import argparse

import numpy as np
from storm_ros.estimation.predictive_ema import JointStateFilterSettings, PredictiveEmaFilter

SIM_FILE, SIM_NODE = 'config/torque_controller.yaml', 'torque_controller'
REACH_OFFSET = (0.6, 0.5, -0.4, 0.6, 0.5, -0.5, 0.8)
"""Goal of the reaching motion relative to the ready pose (rad per joint)."""
MAX_LAG_STEPS = 50


def minimum_jerk(start, goal, duration: float, t: np.ndarray):
    """Return q, qd, qdd (T, n) of the minimum-jerk motion start -> goal (n,) rad at t (T,) s."""
    s = np.clip(np.asarray(t, float) / duration, 0.0, 1.0)[:, None]
    delta = np.asarray(goal, float) - np.asarray(start, float)
    position = start + delta * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)
    velocity = delta * (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / duration
    acceleration = delta * (60 * s - 180 * s ** 2 + 120 * s ** 3) / duration ** 2
    return position, velocity, acceleration


def record_reaching(rest_before: float = 0.2, duration: float = 1.5,
                    rest_after: float = 0.3) -> dict[str, np.ndarray]:
    """
    Record the simulated reach from the ready pose to ready + REACH_OFFSET.

    Returns arrays: time (K,) s; true_position, true_velocity, measured_position,
    measured_velocity (K, n) rad, rad/s; command_time (C,) s; command_position,
    command_velocity, command_acceleration (C, n). float32 except times.
    """
    # The simulator is imported here only: the metrics need no MuJoCo.
    from storm_ros.camera_settings import load_camera_settings
    from storm_ros.control.torque_law import ControllerSettings
    from storm_ros.control.reference import JointCommand
    from storm_ros.robot.model import RobotModel
    from storm_ros.settings import load_settings, parameter_file_values
    from storm_ros.sim.depth_camera import DepthNoiseSettings
    from storm_ros.sim.simulated_cell import SimulatedCell
    from storm_ros.world.scene import Scene
    from storm_ros.sim.simulator import SimulatorSettings

    robot = RobotModel.load()
    values = parameter_file_values(SIM_FILE, SIM_NODE)
    cell = SimulatedCell(
        robot, Scene.load(values['sim.scene_file']),
        load_settings(SimulatorSettings, SIM_FILE, SIM_NODE, 'sim.'),
        load_settings(ControllerSettings, SIM_FILE, SIM_NODE, 'controller.'),
        load_camera_settings(), load_settings(DepthNoiseSettings, SIM_FILE, SIM_NODE, 'depth.'),
        values['control_period'])
    start = cell.simulator.position
    goal = start + np.array(REACH_OFFSET)
    steps = int(round((rest_before + duration + rest_after) / cell.simulator.timestep))
    record = {key: [] for key in ('time', 'true_position', 'true_velocity',
                                  'measured_position', 'measured_velocity', 'command_time',
                                  'command_position', 'command_velocity',
                                  'command_acceleration')}
    for _ in range(steps + 1):
        now = cell.time
        measured = cell.simulator.measure()
        for key, value in zip(('time', 'true_position', 'true_velocity', 'measured_position',
                               'measured_velocity'),
                              (now, cell.simulator.position, cell.simulator.velocity,
                               *measured)):
            record[key].append(value)
        if cell.at_tick():
            reference = minimum_jerk(start, goal, duration, np.array([now - rest_before]))
            q, qd, qdd = (row[0] for row in reference)
            cell.submit(JointCommand(now, q, qd, qdd))
            for key, value in zip(('command_time', 'command_position', 'command_velocity',
                                   'command_acceleration'), (now, q, qd, qdd)):
                record[key].append(value)
        cell.step()
    if cell.counters['obstacle_contact'] or cell.counters['self_contact']:
        raise RuntimeError('the reaching motion touched something')
    return {key: np.array(value, np.float64 if key.endswith('time') else np.float32)
            for key, value in record.items()}


def filter_recording(recording: dict, settings: JointStateFilterSettings):
    """
    Replay a recording through a PredictiveEmaFilter.

    Each measurement is filtered first; a command stamped at its time is
    handed over after it (lockstep: the planner plans from that state).
    Returns filtered position and velocity (K, n).
    """
    measured_q = recording['measured_position'].astype(float)
    measured_qd = recording['measured_velocity'].astype(float)
    commands = {round(t, 9): i for i, t in enumerate(recording['command_time'])}
    flt = PredictiveEmaFilter(settings, measured_q.shape[1])
    position, velocity = np.empty_like(measured_q), np.empty_like(measured_qd)
    for k, t in enumerate(recording['time']):
        state = flt.update(t, measured_q[k], measured_qd[k])
        position[k], velocity[k] = state.position, state.velocity
        index = commands.get(round(t, 9))
        if index is not None:
            flt.set_command(t, recording['command_acceleration'][index])
    return position, velocity


def rms(error: np.ndarray) -> float:
    """Return the root-mean-square of an error array (any shape)."""
    return float(np.sqrt(np.mean(np.square(error))))


def lag_steps(signal: np.ndarray, reference: np.ndarray, max_lag: int = MAX_LAG_STEPS) -> int:
    """
    Return the delay of ``signal`` behind ``reference`` (T, n), in samples.

    The lag that maximises the normalised cross-correlation over the overlap
    (summed over the joints), searched in [-max_lag, max_lag]; positive means
    the signal is late. Velocities of a motion from rest to rest need no mean
    removal (which would favour the longest overlap).
    """
    count = len(signal)
    lags = np.arange(-max_lag, max_lag + 1)
    scores = []
    for lag in lags:
        late = np.asarray(signal[max(lag, 0):count + min(lag, 0)], float)
        early = np.asarray(reference[max(-lag, 0):count - max(lag, 0)], float)
        scores.append(np.sum(late * early) / np.sqrt(np.sum(late ** 2) * np.sum(early ** 2)))
    return int(lags[int(np.argmax(scores))])


def filter_metrics(recording: dict, settings: JointStateFilterSettings) -> dict[str, float]:
    """Return RMS errors (rad, rad/s) and velocity lags (ms) of the raw and filtered states."""
    position, velocity = filter_recording(recording, settings)
    true_q, true_qd = recording['true_position'], recording['true_velocity']
    step_ms = round(float(np.median(np.diff(recording['time']))) * 1e3, 6)
    raw_q, raw_qd = recording['measured_position'], recording['measured_velocity']
    return {
        'position_rms_raw': rms(raw_q - true_q),
        'position_rms_filtered': rms(position - true_q),
        'velocity_rms_raw': rms(raw_qd - true_qd),
        'velocity_rms_filtered': rms(velocity - true_qd),
        'velocity_lag_raw_ms': lag_steps(raw_qd, true_qd) * step_ms,
        'velocity_lag_filtered_ms': lag_steps(velocity, true_qd) * step_ms,
    }


def main(argv=None) -> None:
    """Record the reaching motion, print the filter numbers, optionally save the recording."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--write', metavar='FILE', help='save the recording (npz)')
    args = parser.parse_args(argv)
    recording = record_reaching()
    if args.write:
        np.savez_compressed(args.write, **recording)
        print(f'wrote {args.write}: {len(recording["time"])} states, '
              f'{len(recording["command_time"])} commands')
    settings = JointStateFilterSettings.defaults()
    print(settings)
    for key, value in filter_metrics(recording, settings).items():
        print(f'{key:26s} {value:.6g}')


if __name__ == '__main__':
    main()
