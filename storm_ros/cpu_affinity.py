"""Which CPUs a process runs on (Linux): the planner's worker apart from the nodes."""

import os


def pin_to_cpus(pid, cpus) -> None:
    """
    Let every thread of process ``pid`` ('self' for this one) run only on ``cpus``.

    Threads started later inherit it from the thread that starts them; the
    threads that exist already (e.g. torch's pool, made on import) are set one
    by one; one that ends meanwhile is skipped. OSError for a CPU the machine
    does not have, FileNotFoundError for a process that has ended.
    """
    for thread in os.listdir(f'/proc/{pid}/task'):
        try:
            os.sched_setaffinity(int(thread), cpus)
        except ProcessLookupError:
            continue
