"""The cell launcher ends its nodes when it is itself ended, keeps every log, splits the cores."""

import os
import signal
import subprocess
import sys
import time

import pytest
from ros_harness import fresh_domain_id
from storm_ros.tooling.cell_launcher import Cell, NodeProcess, split_cpus

LAUNCHER = """
import sys, time
from storm_ros.tooling.cell_launcher import Cell
cell = Cell(int(sys.argv[1]), lockstep=True, nodes=('joint_state_filter',))
try:
    print(cell.processes['joint_state_filter'].process.pid, flush=True)
    time.sleep(600)
finally:
    cell.stop()
"""


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f'/proc/{pid}/stat') as stream:
        return stream.read().split()[2] != 'Z'


def test_a_terminated_launcher_stops_its_nodes():
    launcher = subprocess.Popen([sys.executable, '-c', LAUNCHER, str(fresh_domain_id())],
                                stdout=subprocess.PIPE, text=True)
    node = int(launcher.stdout.readline())
    try:
        assert alive(node)
        launcher.send_signal(signal.SIGTERM)
        assert launcher.wait(30) == 128 + signal.SIGTERM
        deadline = time.monotonic() + 10.0
        while alive(node) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not alive(node), 'the node outlived its launcher'
    finally:
        for pid in (node, launcher.pid):
            if alive(pid):
                os.kill(pid, signal.SIGKILL)


def test_a_restarted_node_keeps_the_log_of_the_one_before(tmp_path):
    domain = fresh_domain_id()
    first = NodeProcess('joint_state_filter', domain, log_dir=tmp_path)
    first.process.kill()
    first.stop()
    second = NodeProcess('joint_state_filter', domain, log_dir=tmp_path)
    try:
        assert second.log_path != first.log_path
        assert second.log_path.name == 'joint_state_filter.restart1.log'
        assert first.log_path.exists()
    finally:
        second.stop()


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason='needs two CPUs')
def test_split_cores_keeps_the_nodes_off_the_workers_cpu(tmp_path):
    node_cpus, worker_cpu = split_cpus()
    assert worker_cpu not in node_cpus
    cell = Cell(fresh_domain_id(), lockstep=True, nodes=('joint_state_filter',),
                log_dir=tmp_path, split_cores=True)
    try:
        time.sleep(3.0)  # the node has started its executor and DDS threads by now
        pid = cell.processes['joint_state_filter'].process.pid
        threads = os.listdir(f'/proc/{pid}/task')
        assert len(threads) > 1
        assert all(os.sched_getaffinity(int(tid)) == set(node_cpus) for tid in threads)
    finally:
        cell.stop()
