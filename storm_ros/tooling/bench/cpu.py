"""CPU share of processes over a measuring window, from /proc (Linux; no ROS)."""

import os
from pathlib import Path
import time

TICKS = os.sysconf('SC_CLK_TCK')


def _stat_fields(pid: int) -> list[str] | None:
    """Return the fields of /proc/<pid>/stat after the command name (state first), or None."""
    try:
        return Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    except (OSError, IndexError):
        return None


def cpu_seconds(pid: int) -> float | None:
    """Return the user + system CPU time (s) of a process so far, None once it is gone."""
    fields = _stat_fields(pid)
    return None if fields is None else (int(fields[11]) + int(fields[12])) / TICKS


def children(pid: int) -> list[int]:
    """Return the pids of the direct children of a process."""
    found = []
    for entry in Path('/proc').iterdir():
        if entry.name.isdigit():
            fields = _stat_fields(int(entry.name))
            if fields is not None and int(fields[1]) == pid:
                found.append(int(entry.name))
    return found


class CpuWindow:
    """
    CPU share (1.0 = one core) of named processes between ``start()`` and ``shares()``.

    processes: name -> pid; the children of those named in ``with_children``
    are measured too, as '<name> child' (e.g. the planner's worker process).
    """

    def __init__(self, processes: dict[str, int], with_children=()):
        self.pids = dict(processes)
        for name in with_children:
            for child in children(processes[name]):
                self.pids[f'{name} child'] = child
        self.start()

    def start(self) -> None:
        self._wall = time.monotonic()
        self._cpu = {name: cpu_seconds(pid) for name, pid in self.pids.items()}

    def shares(self) -> dict[str, float]:
        """Return each process's CPU share since ``start()``; restart the window."""
        wall = max(time.monotonic() - self._wall, 1e-9)
        before = self._cpu
        self.start()
        return {name: (self._cpu[name] - before[name]) / wall for name in self.pids
                if self._cpu[name] is not None and before[name] is not None}
