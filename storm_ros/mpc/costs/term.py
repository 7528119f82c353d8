"""
The interface of a cost term of the MPPI cost stack (storm_ros.mpc.costs.stack).

A term is one class in its own module: a ``name`` (its key in the plan's costs
and its parameter section ``cost.<name>.*``), a frozen settings dataclass
``Settings`` declared with storm_ros.settings.setting, and
``__call__(rollout) -> (K, H)``, the weighted cost of every step. Registering
it in storm_ros.mpc.costs.registry and giving its values in config/planner.yaml
is all a new term needs.
"""

from storm_ros.runtime import CompiledKernel, WARM_UP_BATCHES
import torch

TASKS = ('reach', 'balance')
"""The planner's tasks (MPPISettings.task)."""


class CostTerm:
    """
    Base of the cost terms: holds the term's settings, active while its weight > 0.

    ``tasks``: the tasks the term applies to. ``checks_steps``: the term is
    called with the checked steps of a rollout (a
    storm_ros.mpc.costs.collision_steps.CheckedRollout) and returns (K, C);
    the stack spreads that over the horizon. ``kernel_function``: a pure
    tensor function the term runs as ``self.kernel`` (a runtime.CompiledKernel,
    eager until ``compile_kernel``); such a term gives ``warm_up_inputs``.
    """

    name: str
    Settings: type
    tasks = TASKS
    checks_steps = False
    kernel_function = None

    def __init__(self, settings, kinematics):
        self.settings = settings
        self.device, self.dtype = kinematics.device, kinematics.dtype
        if self.kernel_function is not None:
            self.kernel = CompiledKernel(self.kernel_function, False)

    @property
    def active(self) -> bool:
        """Whether the term adds to the cost now."""
        return self.settings.weight > 0

    def compile_kernel(self, logger=None) -> None:
        """Run the term's tensor kernel through torch.compile (runtime.CompiledKernel), if any."""
        if self.kernel_function is not None:
            self.kernel = CompiledKernel(self.kernel_function, True, logger)

    @torch.inference_mode()  # as the MPPI step runs: another grad mode would recompile
    def warm_up(self) -> None:
        """Compile the term's kernel now rather than in the first plans, if it is compiled."""
        if self.kernel_function is not None and self.kernel.compiled:
            for batch in WARM_UP_BATCHES:
                self.kernel(*self.warm_up_inputs(batch))

    def warm_up_inputs(self, batch: int) -> tuple:
        """
        Return arguments of ``kernel`` for ``batch`` configurations, laid out as a step's.

        Called under inference mode, as a step runs: the tensors made here are
        inference tensors like a rollout's, and the term's own tensors (limits,
        grid) are not. Compiled code guards on that difference.
        """
        raise NotImplementedError

    def __call__(self, rollout) -> torch.Tensor:
        """Return the weighted cost (K, H) of a Rollout (K, C of a CheckedRollout)."""
        raise NotImplementedError
