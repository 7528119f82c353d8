"""Keep Python's full garbage collections short in long-running processes."""

import gc


def freeze_start_up_objects() -> None:
    """
    Collect once, then exclude every object alive now from later collections.

    A full collection traverses every tracked object of the process. After
    start-up a node holds 200,000-290,000 of them (torch, MuJoCo, open3d,
    rclpy), and one full collection takes 120-420 ms on the project's 2-core
    machine, measured in each node: a stall of the 1 kHz loop, or of a test's
    stand-in node, far beyond the control period. Frozen (``gc.freeze``),
    they are never traversed again; a later collection costs only what was
    created since. Frozen objects are still freed by reference counting.
    """
    gc.collect()
    gc.freeze()
