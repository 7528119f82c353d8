"""
Start the simulated cell: the four nodes as separate processes, in one ROS domain.

There is no ros2 launch in a pip-only install, so this is the cell's launcher
(scripts/demo, the closed-loop tests and ``scripts/bench loop`` use it). Every
process gets ``ROS_DOMAIN_ID`` and its log file; ``stop()`` ends them all with
SIGINT, then SIGTERM, then SIGKILL. A SIGTERM to the launching process (e.g.
``kill`` of a long evaluation) raises SystemExit in its main thread, so its
``finally: cell.stop()`` runs instead of leaving the nodes running.
"""

import os
from pathlib import Path
import signal
import subprocess
import sys
import tempfile
import threading

from storm_ros.cpu_affinity import pin_to_cpus
import yaml

CELL_NODES = ('torque_controller', 'joint_state_filter', 'pointcloud_filter', 'mppi_planner')
UDP_ONLY = {'FASTDDS_BUILTIN_TRANSPORTS': 'UDPv4'}
"""Environment of a cell whose nodes may be killed and restarted: Fast DDS 2.14's
shared-memory transport can leave a node restarted after ``kill -9`` deaf to the
others (docs/reliability.md, "A restart after kill -9"); UDP alone does not."""
LOCKSTEP_FILTER_WAIT = 0.5
"""The joint_state_filter's ``lockstep_wait`` in a lockstep cell (s of wall time). Its
wait only starts once the simulator has stepped on, i.e. holds the command, so the
filter's copy is in flight; half a second covers a reliable repair on a loaded machine."""


def ros_value(value) -> str:
    """Format a Python value as a ``-p name:=value`` command-line parameter."""
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, (list, tuple)):
        return '[' + ','.join(ros_value(v) for v in value) + ']'
    if isinstance(value, str) and yaml.safe_load(value) != value:
        return f"'{value}'"  # ROS reads the value as YAML: off would be false
    return str(value)


class NodeProcess:
    """One storm_ros node run as ``python -m storm_ros.nodes.<node> --ros-args ...``."""

    def __init__(self, node: str, domain_id: int, parameters: dict | None = None,
                 log_dir: str | Path | None = None, remaps: dict | None = None,
                 name: str | None = None, env: dict | None = None, cpus=None):
        """
        Start the node now; ``env``: environment variables beyond this process's.

        ``cpus``: the CPUs the process may run on (None: any), as ``taskset -c``.

        Its output goes to ``<name>.log`` in ``log_dir``; a restart into the same
        folder writes ``<name>.restart<k>.log`` and keeps the earlier logs.
        """
        self.node = node
        args = [sys.executable, '-m', f'storm_ros.nodes.{node}', '--ros-args']
        for key, value in (parameters or {}).items():
            args += ['-p', f'{key}:={ros_value(value)}']
        for old, new in (remaps or {}).items():
            args += ['-r', f'{old}:={new}']
        if name:
            args += ['-r', f'__node:={name}']
        env = dict(os.environ, **(env or {}), ROS_DOMAIN_ID=str(domain_id),
                   PYTHONUNBUFFERED='1')
        log_dir = Path(log_dir or tempfile.mkdtemp(prefix='storm_ros-'))
        log_dir.mkdir(parents=True, exist_ok=True)
        self.log_path = log_dir / f'{name or node}.log'
        restarts = 0
        while self.log_path.exists():
            restarts += 1
            self.log_path = log_dir / f'{name or node}.restart{restarts}.log'
        self._log = open(self.log_path, 'w')
        self.process = subprocess.Popen(args, env=env, stdout=self._log,
                                        stderr=subprocess.STDOUT)
        if cpus is not None:  # at once: the threads and processes it starts inherit it
            pin_to_cpus(self.process.pid, cpus)

    def output(self) -> str:
        return self.log_path.read_text()

    def alive(self) -> bool:
        return self.process.poll() is None

    def stop(self, timeout: float = 10.0) -> int:
        """End the process (SIGINT, then SIGTERM, then SIGKILL); return its exit code."""
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            if self.process.poll() is not None:
                break
            self.process.send_signal(sig)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                continue
        self._log.close()
        return self.process.wait()


def _exit_on_sigterm(signum, _frame) -> None:
    raise SystemExit(128 + signum)


def exit_on_sigterm() -> None:
    """Turn SIGTERM into SystemExit (main thread, only where no handler is set yet)."""
    if (threading.current_thread() is threading.main_thread()
            and signal.getsignal(signal.SIGTERM) is signal.SIG_DFL):
        signal.signal(signal.SIGTERM, _exit_on_sigterm)


def split_cpus() -> tuple[list[int], int]:
    """
    Return (the nodes' CPUs, the worker's CPU): the last usable CPU for the worker.

    On two cores the four nodes then share one core and the optimiser has the
    other to itself (docs/realtime.md, "Splitting the cores").
    """
    cpus = sorted(os.sched_getaffinity(0))
    if len(cpus) < 2:
        raise ValueError(f'split_cores needs two CPUs, this process may use {cpus}')
    return cpus[:-1], cpus[-1]


class Cell:
    """
    The four cell nodes; ``parameters`` maps a node name to its ``-p`` overrides.

    With ``bag`` (a folder that must not exist yet) a bag_recorder starts first and
    records there until ``stop()`` (config/bag_recorder.yaml's topics unless
    ``parameters['bag_recorder']`` says otherwise). ``env``: environment
    variables of every node started, restarts included. ``split_cores``: the
    planner's worker gets the last CPU of this process's affinity to itself,
    every node the others (``split_cpus``).
    """

    def __init__(self, domain_id: int, lockstep: bool, parameters: dict | None = None,
                 log_dir: str | Path | None = None, nodes=CELL_NODES,
                 bag: str | Path | None = None, env: dict | None = None,
                 split_cores: bool = False):
        exit_on_sigterm()
        self.domain_id = domain_id
        self.env = env
        self.log_dir = Path(log_dir or tempfile.mkdtemp(prefix='storm_ros-cell-'))
        self.processes: dict[str, NodeProcess] = {}
        parameters = parameters or {}
        self.node_cpus = None
        if split_cores:
            self.node_cpus, worker_cpu = split_cpus()
            parameters = {**parameters, 'mppi_planner': {
                'worker_cpu': worker_cpu, **parameters.get('mppi_planner', {})}}
        if bag is not None:
            nodes = ('bag_recorder', *nodes)
            parameters = {**parameters, 'bag_recorder': {
                'output': str(bag), **parameters.get('bag_recorder', {})}}
        for node in nodes:
            self.start(node, {**self.time_parameters(node, lockstep), **parameters.get(node, {})})

    @staticmethod
    def time_parameters(node: str, lockstep: bool) -> dict:
        """Return the time-mode parameters of a node: the simulator is the clock."""
        if node == 'torque_controller':
            return {'mode': 'lockstep' if lockstep else 'realtime'}
        if node == 'bag_recorder':
            return {}  # receive times on the system clock, as ros2 bag record
        if node == 'joint_state_filter' and lockstep:
            return {'use_sim_time': True, 'lockstep_wait': LOCKSTEP_FILTER_WAIT}
        return {'use_sim_time': True}

    def start(self, node: str, parameters: dict) -> NodeProcess:
        """(Re)start one node of the cell."""
        process = NodeProcess(node, self.domain_id, parameters, self.log_dir, env=self.env,
                              cpus=self.node_cpus)
        self.processes[node] = process
        return process

    def kill(self, node: str) -> None:
        """Kill one node at once (SIGKILL), as a crash would."""
        self.processes[node].process.kill()
        self.processes[node].stop()

    def dead(self) -> list[str]:
        """Return the nodes whose process has exited."""
        return [name for name, process in self.processes.items() if not process.alive()]

    def stop(self) -> None:
        """End every process of the cell."""
        for process in reversed(list(self.processes.values())):
            process.stop()
