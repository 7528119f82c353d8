"""Timing helpers shared by the benchmarks."""

from dataclasses import dataclass
import os
import platform
import time

import numpy as np
import torch


@dataclass(frozen=True)
class Timing:
    """Latency statistics of repeated calls, in milliseconds."""

    median_ms: float
    p95_ms: float
    samples: int

    def __str__(self) -> str:
        return f'median {self.median_ms:8.3f} ms  p95 {self.p95_ms:8.3f} ms'


def measure(function, repeats: int = 50, warmup: int = 5) -> Timing:
    """Call ``function()`` warmup + repeats times; statistics of the timed repeats."""
    for _ in range(warmup):
        function()
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        samples.append(time.perf_counter() - start)
    ms = np.array(samples) * 1e3
    return Timing(float(np.median(ms)), float(np.percentile(ms, 95)), repeats)


def machine() -> str:
    """One line describing this machine and the torch build."""
    cpu = platform.processor() or platform.machine()
    try:
        with open('/proc/cpuinfo') as stream:
            names = [line.split(':', 1)[1].strip() for line in stream
                     if line.startswith('model name')]
        cpu = names[0] if names else cpu
    except OSError:
        pass
    return (f'{cpu}, {os.cpu_count()} CPUs, torch {torch.__version__} '
            f'({torch.get_num_threads()} threads), Python {platform.python_version()}')


def host_speed() -> str:
    """
    Return one line: this host's speed now, to compare figures taken at different times.

    A 1024 x 1024 float32 product on one torch thread (GFLOP/s) and a Python
    loop of additions (ns per step). Shared hosts change speed: the project's
    2-core AMD EPYC measured 95 and 29 GFLOP/s on different days
    (docs/benchmarks.md).
    """
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    a = torch.randn(1024, 1024)
    product = measure(lambda: a @ a, repeats=9, warmup=2)
    torch.set_num_threads(threads)
    steps, start = 1_000_000, time.perf_counter()
    total = 0
    for i in range(steps):
        total += i
    loop_ns = (time.perf_counter() - start) / steps * 1e9
    gflops = 2 * 1024 ** 3 / product.median_ms / 1e6
    return (f'host speed: matmul 1024^2 on one thread {gflops:.0f} GFLOP/s, '
            f'Python loop {loop_ns:.0f} ns per step')


def header() -> str:
    """
    Return the lines every benchmark prints first: the machine and its speed now.

    Call it before the benchmark starts any process: a cell starting up beside
    the probe took it from 64-69 to 20-31 GFLOP/s here.
    """
    return f'machine: {machine()}\n{host_speed()}'


def ratio(slow: Timing, fast: Timing) -> float:
    """How many times faster ``fast`` is than ``slow`` (by median)."""
    return slow.median_ms / fast.median_ms
