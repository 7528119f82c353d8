"""
The interface of a cost term of the MPPI cost stack (storm_ros.mpc.costs.stack).

A term is one class in its own module: a ``name`` (its key in the plan's costs
and its parameter section ``cost.<name>.*``), a frozen settings dataclass
``Settings`` declared with storm_ros.settings.setting, and
``__call__(rollout) -> (K, H)``, the weighted cost of every step. Registering
it in storm_ros.mpc.costs.registry and giving its values in config/planner.yaml
is all a new term needs.
"""

import torch

TASKS = ('reach', 'balance')
"""The planner's tasks (MPPISettings.task)."""


class CostTerm:
    """
    Base of the cost terms: holds the term's settings, active while its weight > 0.

    ``tasks``: the tasks the term applies to. ``needs_jacobian``: the rollout's
    kinematics must carry the end-effector Jacobian. ``checks_steps``: the term
    is called with the checked steps of a rollout (a
    storm_ros.mpc.costs.collision_steps.CheckedRollout) and returns (K, C);
    the stack spreads that over the horizon. A term with a fused tensor
    kernel overrides ``compile_kernel`` and ``warm_up``.
    """

    name: str
    Settings: type
    tasks = TASKS
    needs_jacobian = False
    checks_steps = False

    def __init__(self, settings, kinematics):
        self.settings = settings
        self.device, self.dtype = kinematics.device, kinematics.dtype

    @property
    def active(self) -> bool:
        """Whether the term adds to the cost now."""
        return self.settings.weight > 0

    def compile_kernel(self, logger=None) -> None:
        """Run the term's tensor kernel through torch.compile (runtime.CompiledKernel), if any."""

    def warm_up(self) -> None:
        """Compile the term's kernel now rather than in the first plans, if it is compiled."""

    def __call__(self, rollout) -> torch.Tensor:
        """Return the weighted cost (K, H) of a Rollout (K, C of a CheckedRollout)."""
        raise NotImplementedError
