"""
Run the MPPI controller in its own process (paper section 2: multiprocessing).

The planner node's callbacks never wait on the optimiser: ``PlannerWorker``
(in the node's process) sends small messages over a pipe (state, goal, ball estimate,
settings, "new scene") and the child process answers "plan ready". The large
arrays cross through one shared-memory block: the scene distance grid one way,
the planned trajectory and rollouts the other. Nothing large is pickled per step.
"""

from dataclasses import dataclass, fields
import math
import multiprocessing
from multiprocessing import shared_memory
import threading
import time
import traceback

import numpy as np
from storm_ros.gc_freeze import freeze_start_up_objects
from storm_ros.mpc.mppi_controller import Plan


SENT_ARRAYS = ('times', 'position', 'velocity', 'acceleration')
"""The JointCommand fields of a sent trajectory, in Plan.trajectory()'s order."""


@dataclass
class PlanOutput(Plan):
    """
    A Plan read back from the worker (numpy copies), with its bookkeeping.

    seq: the request it answers; state_stamp (s): the stamp of the state it
    was planned from (``time`` is later by the start delay); compute_time (s)
    of the step in the worker; settings_version: the last settings update
    applied before this step; sent: the trajectory the worker sent for it
    (``Plan.trajectory()``, as checked into ``Planner.sent``): times (H + 1,)
    s, position, velocity, acceleration (H + 1, n).
    """

    seq: int
    state_stamp: float
    compute_time: float
    settings_version: int
    sent: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


class SharedArrays:
    """Named numpy arrays laid out in one SharedMemory block (both processes map it)."""

    def __init__(self, layout: dict[str, tuple], name: str | None = None):
        self.layout = layout
        sizes = {key: int(np.prod(shape)) * 8 for key, shape in layout.items()}
        total = sum(sizes.values())
        self.memory = (shared_memory.SharedMemory(create=True, size=total) if name is None
                       else shared_memory.SharedMemory(name=name))
        self.arrays = {}
        offset = 0
        for key, shape in layout.items():
            self.arrays[key] = np.ndarray(shape, np.float64, self.memory.buf, offset)
            offset += sizes[key]

    def __getitem__(self, key: str) -> np.ndarray:
        return self.arrays[key]

    def close(self, unlink: bool = False) -> None:
        self.arrays.clear()
        self.memory.close()
        if unlink:
            self.memory.unlink()


def shared_layout(dof: int, max_horizon: int, max_grid_voxels: int) -> dict:
    """Return the shared-memory layout for a robot with dof joints (Plan's from its fields)."""
    layout = {'state': (2 + 3 * dof,), 'horizon': (1,), 'grid_header': (7,),
              'grid': (max_grid_voxels,), 'sent.times': (max_horizon + 1,),
              **{f'sent.{name}': (max_horizon + 1, dof) for name in SENT_ARRAYS[1:]}}
    sizes = {'n': dof, 'H': max_horizon}
    for item in fields(Plan):
        if 'names' in item.metadata:
            shape = (len(item.metadata['names']),)
        else:
            shape = tuple(sizes.get(axis, axis) for axis in item.metadata.get('shape', (1,)))
        layout[f'plan.{item.name}'] = shape
    return layout


def write_sent(shared, command) -> None:
    """Copy a sent JointCommand's points (its times and arrays) into the shared arrays."""
    for name in SENT_ARRAYS:
        values = getattr(command, name)
        shared[f'sent.{name}'][:len(values)] = values


def write_plan(shared, plan: Plan) -> None:
    """Copy every field of ``plan`` into the shared arrays (unused entries NaN)."""
    shared['horizon'][0] = len(plan.step_times)
    for item in fields(Plan):
        value = getattr(plan, item.name)
        if 'names' in item.metadata:
            value = [value.get(name, np.nan) for name in item.metadata['names']]
        value = np.atleast_1d(np.asarray(value, float))
        target = shared[f'plan.{item.name}']
        target[...] = np.nan
        target[tuple(slice(0, size) for size in value.shape)] = value


class PlanReader:
    """
    Read back what ``write_plan`` and ``write_sent`` wrote (numpy copies).

    Returns (the Plan fields as a dict, the sent trajectory as PlanOutput.sent).
    The view of every array is laid out once per horizon: a plan is read at
    every control tick, and laying the views out each time cost five times
    the copies (20 against 4 us a plan).
    """

    def __init__(self, shared):
        self.shared = shared
        self._horizon, self._views = None, None

    def _layout(self, h: int) -> tuple[list, list, list, list]:
        sent = [self.shared[f'sent.{name}'][:h + 1] for name in SENT_ARRAYS]
        arrays, scalars, named = [], [], []
        for item in fields(Plan):
            array = self.shared[f'plan.{item.name}']
            if 'names' in item.metadata:
                named.append((item.name, item.metadata['names'], array))
            elif 'shape' in item.metadata:
                arrays.append((item.name, array[tuple(slice(0, h) if axis == 'H' else slice(None)
                                                      for axis in item.metadata['shape'])]))
            else:
                scalars.append((item.name, item.type, array))
        return arrays, scalars, named, sent

    def __call__(self) -> tuple[dict, tuple]:
        h = int(self.shared['horizon'][0])
        if h != self._horizon:
            self._horizon, self._views = h, self._layout(h)
        arrays, scalars, named, sent = self._views
        values = {name: view.copy() for name, view in arrays}
        values.update((name, kind(array[0])) for name, kind, array in scalars)
        values.update((name, {key: v for key, v in zip(keys, array.tolist()) if not math.isnan(v)})
                      for name, keys, array in named)
        return values, tuple(view.copy() for view in sent)


class PlannerWorker:
    """
    Handle to the planner process, used from the node's process.

    settings: MPPISettings; collision: CollisionSettings (read at start-up);
    threads: torch threads (0: torch's default); cpu: the CPU the process runs
    on (-1: any; one that does not exist fails the start-up). Call ``start()``,
    then ``set_goal``/``request``; ``receive(timeout)`` returns a PlanOutput, an
    error string, or None. ``request`` and ``receive`` may run on different
    threads (the node's executor and its plan receiver).
    """

    def __init__(self, settings, collision, max_horizon: int = 200,
                 max_grid_voxels: int = 2_000_000, threads: int = 0, cpu: int = -1):
        from storm_ros.robot.model import RobotModel
        self.dof = RobotModel.load().dof
        self.layout = shared_layout(self.dof, max_horizon, max_grid_voxels)
        self.shared = SharedArrays(self.layout)
        self._read_shared_plan = PlanReader(self.shared)
        context = multiprocessing.get_context('spawn')
        self._pipe, child = context.Pipe()
        self.process = context.Process(
            target=_worker_main, name='mppi_worker', daemon=True,
            args=(child, self.shared.memory.name, self.layout, settings, collision, threads,
                  cpu))
        self._seq = 0
        self.settings_version = 0
        self.busy_with = None
        self._pending = None
        self._lock = threading.Lock()
        self._send_lock = threading.Lock()  # the node's executor and plan receiver both send

    def start(self, timeout: float = 120.0) -> None:
        """Start the process and wait until its controller is built."""
        self.process.start()
        if not self._pipe.poll(timeout):
            raise RuntimeError('planner worker did not start in time')
        try:
            reply = self._pipe.recv()
        except EOFError:
            reply = ('failed', f'exit code {self.process.exitcode}')
        if reply[0] != 'ready':
            raise RuntimeError(f'planner worker failed to start: {reply[1]}')

    def _send(self, message: tuple) -> None:
        with self._send_lock:
            self._pipe.send(message)

    def alive(self) -> bool:
        return self.process.is_alive()

    @property
    def last_request(self) -> int:
        """Return the seq of the newest plan asked for (0 before the first)."""
        with self._lock:
            return self._seq

    def restart(self) -> None:
        """Start a new episode before the next step (``Planner.restart``)."""
        self._send(('restart',))

    def set_goal(self, position, quaternion_xyzw) -> None:
        self._send(('goal', [float(v) for v in position], [float(v) for v in quaternion_xyzw]))

    def set_ball(self, stamp: float, position, velocity) -> None:
        """Send the ball estimate at ``stamp`` (s): position (3,) m, velocity (3,) m/s, base."""
        self._send(('ball', float(stamp), [float(v) for v in position],
                    [float(v) for v in velocity]))

    def update_settings(self, settings) -> int:
        """Send new MPPISettings, applied before the worker's next step; return their version."""
        with self._lock:
            self.settings_version += 1
            version = self.settings_version
        self._send(('settings', version, settings))
        return version

    def set_scene(self, grid) -> None:
        """Copy a DistanceGrid into shared memory and tell the worker."""
        size = grid.distances.size
        if size > self.layout['grid'][0]:
            raise ValueError(f'scene grid of {size} voxels exceeds the shared buffer')
        with self._lock:
            if self.busy_with is not None:
                self._pending = grid  # the worker may be reading the grid: copy after its reply
                return
            self._pending = None
        self.shared['grid'][:size] = grid.distances.ravel()
        self.shared['grid_header'][:] = [*grid.distances.shape, *grid.lower, grid.resolution]
        self._send(('scene', grid.occupied))

    def request(self, stamp: float, q, qd, qdd, delay: float | None = 0.0) -> int | None:
        """Ask for a plan from this state for ``delay`` s later (None: off); return its seq."""
        with self._lock:
            if self.busy_with is not None:
                return None
            self._seq += 1
            self.busy_with = self._seq
        self.shared['state'][:] = np.concatenate([[stamp, np.nan if delay is None else delay],
                                                  q, qd, qdd])
        self._send(('step', self._seq))
        return self._seq

    def receive(self, timeout: float):
        """Wait up to timeout s for the worker; return a PlanOutput, an error text, or None."""
        if not self._pipe.poll(timeout):
            return None
        try:
            reply = self._pipe.recv()
        except EOFError:
            reply = ('error', f'planner worker exited (code {self.process.exitcode})')
        plan = None if reply[0] == 'error' else self._read_plan(*reply[1:])
        with self._lock:
            self.busy_with = None
            grid, self._pending = self._pending, None
        if grid is not None:
            self.set_scene(grid)
        return reply[1] if plan is None else plan

    def _read_plan(self, seq: int, compute_time: float, version: int) -> PlanOutput:
        plan_fields, sent = self._read_shared_plan()
        return PlanOutput(seq=seq, state_stamp=float(self.shared['state'][0]),
                          compute_time=compute_time, settings_version=version, sent=sent,
                          **plan_fields)

    def close(self, timeout: float = 5.0) -> None:
        """Stop the process and release the shared memory."""
        if self.process.is_alive():
            try:
                self._pipe.send(('stop',))
            except (BrokenPipeError, OSError):
                pass
            self.process.join(timeout)
            if self.process.is_alive():
                self.process.terminate()
                self.process.join(timeout)
        self._pipe.close()
        self.shared.close(unlink=True)


def _worker_main(pipe, memory_name, layout, settings, collision, threads, cpu) -> None:
    """Child process: pin itself to ``cpu`` (>= 0), build the controller, serve until 'stop'."""
    shared = SharedArrays(layout, memory_name)
    try:
        from storm_ros.mpc.planner import Planner
        from storm_ros.cpu_affinity import pin_to_cpus
        from storm_ros.runtime import configure_torch

        if cpu >= 0:  # unpickling the arguments imported torch, which started threads
            pin_to_cpus('self', {cpu})
        configure_torch(threads or None)
        planner = Planner(settings, collision)
    except Exception:  # report any start-up failure to the node instead of dying silently
        pipe.send(('failed', traceback.format_exc()))
        shared.close()
        return
    freeze_start_up_objects()
    pipe.send(('ready',))
    version = [0]
    try:
        while True:
            message = pipe.recv()
            kind = message[0]
            if kind == 'stop':
                break
            try:
                reply = _handle(planner, shared, message, version)
            except Exception as exc:  # keep serving: the node logs it and keeps its last plan
                reply = ('error', f'{type(exc).__name__}: {exc}')
            if reply is not None:
                pipe.send(reply)
    except (EOFError, KeyboardInterrupt):
        pass
    finally:
        shared.close()


def _handle(planner, shared, message, version):
    kind = message[0]
    if kind == 'goal':
        planner.set_goal(message[1], message[2])
        return None
    if kind == 'ball':
        planner.set_ball(*message[1:])
        return None
    if kind == 'restart':
        planner.restart()
        return None
    if kind == 'settings':
        _, version[0], settings = message
        planner.update(settings)
        return None
    if kind == 'scene':
        header = shared['grid_header']
        shape = tuple(int(v) for v in header[:3])
        distances = shared['grid'][:int(np.prod(shape))].reshape(shape).astype(np.float32)
        planner.set_scene(distances, header[3:6].copy(), float(header[6]), int(message[1]))
        return None
    if kind == 'step':
        state = shared['state']
        n = (len(state) - 2) // 3
        start = time.perf_counter()
        delay = None if np.isnan(state[1]) else float(state[1])
        plan = planner.step(float(state[0]), state[2:2 + n], state[2 + n:2 + 2 * n],
                            state[2 + 2 * n:], delay)
        write_plan(shared, plan)
        write_sent(shared, planner.sent[-1])
        return ('plan', message[1], time.perf_counter() - start, version[0])
    raise ValueError(f'unknown message {kind!r}')
