"""Process-wide settings that make the batched torch code fast on CPUs."""

import ctypes
import ctypes.util
import logging

import torch

_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3


def keep_freed_memory_in_heap(limit_bytes: int = 1 << 30) -> bool:
    """
    Stop glibc from handing large freed blocks back to the OS.

    Every MPPI iteration allocates tensors of a few MB; by default glibc maps each
    one fresh and unmaps it on free, so every iteration pays page faults on memory
    it just released (measured: FK of 15,000 configurations 5-8 ms instead of 2).
    Returns False where glibc is not available (the setting is then skipped).
    """
    name = ctypes.util.find_library('c')
    if name is None:
        return False
    try:
        libc = ctypes.CDLL(name)
        return bool(libc.mallopt(_M_MMAP_THRESHOLD, limit_bytes)
                    and libc.mallopt(_M_TRIM_THRESHOLD, limit_bytes))
    except (OSError, AttributeError):
        return False


def warm_up_thread_pool() -> None:
    """
    Run one parallel torch operation on every intra-op thread.

    Seen here (torch 2.13 CPU build, Xeon with AVX-512): the very first parallel
    region of a process computes the worker thread's share of a float32
    ``torch.cos`` with errors of 1.5e-4 (about 4 % of processes); every later call
    is exact. One throw-away parallel operation absorbs it.
    """
    chunk = 1 << 15  # ATen's grain size: one chunk per thread at least
    torch.exp(torch.zeros(chunk * 2 * torch.get_num_threads())).sum()


def configure_torch(threads: int | None = None) -> None:
    """Keep freed memory in the heap, set the intra-op thread count, warm the pool."""
    keep_freed_memory_in_heap()
    if threads:
        torch.set_num_threads(threads)
    warm_up_thread_pool()


WARM_UP_BATCHES = (64, 96)
"""Batch sizes a CompiledKernel is first called with: after two sizes inductor has
compiled its dynamic-shape kernel, which then serves every particle count."""


class CompiledKernel:
    """
    A pure tensor function run through ``torch.compile``, or eagerly.

    torch.compile fuses a chain of elementwise operations into one loop, which
    on a CPU removes the memory traffic between them (measured: the pruned
    self-collision pairs of 6,000 configurations 0.8 ms against 4.9 ms). Its
    first call compiles (seconds; the kernels are cached on disk for later
    processes). Where compiling fails (no C++ compiler, an unsupported
    operation) the kernel says so once on ``logger`` and runs eagerly from then on.
    """

    def __init__(self, function, enabled: bool, logger=None):
        self.function = function
        self.compiled = bool(enabled)
        self._logger = logger
        self._call = torch.compile(function, dynamic=True) if self.compiled else function

    def __call__(self, *args):
        if not self.compiled:
            return self.function(*args)
        try:
            return self._call(*args)
        except Exception as exc:  # noqa: B902 - inductor raises many kinds
            self.compiled = False
            (self._logger or logging.getLogger(__name__)).warning(
                f'torch.compile of {self.function.__name__} failed ({type(exc).__name__}: '
                f'{str(exc)[:200]}); running it eagerly')
            return self.function(*args)
