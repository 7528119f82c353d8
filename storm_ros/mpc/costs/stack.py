"""
The running cost of paper Eq 7, batched over rollouts x steps.

    c = alpha_p c_pose + alpha_s c_stop + alpha_j c_joint + alpha_m c_manip
        + alpha_c (c_self + c_scene) + alpha_v c_velocity
        [+ alpha_b c_ball + alpha_t c_tilt]            (task balance, paper section 4.1)

(alpha_p is split into the pose cost's position and orientation weights, alpha_c
into one weight per collision term.) Each term is a CostTerm
(storm_ros.mpc.costs.term) registered in storm_ros.mpc.costs.registry, with
its own settings. The collision terms see only the checked steps of the
horizon (storm_ros.mpc.costs.collision_steps), built once for both.
"""

from typing import Callable

from storm_ros.mpc.costs.collision_steps import CollisionSteps
from storm_ros.mpc.costs.registry import TERMS
from storm_ros.mpc.costs.term import CostTerm
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.mpc.rollout import Rollout
from storm_ros.robot.model import RobotKinematics
import torch


class CostStack:
    """
    Weighted sum of the registered cost terms; also reports each weighted term.

    ``configure(settings)`` takes an MPPISettings: each term's section of
    ``settings.cost``, the task, and the collision terms' checked steps.
    ``stack[name]`` is the term ``name``, e.g. to set a goal or a grid.
    """

    def __init__(self, kinematics: RobotKinematics, settings: MPPISettings):
        self.kinematics = kinematics
        self.terms: dict[str, CostTerm] = {
            term.name: term(getattr(settings.cost, term.name), kinematics) for term in TERMS}
        self.collision_steps = CollisionSteps(kinematics)
        self.configure(settings)

    def __getitem__(self, name: str) -> CostTerm:
        return self.terms[name]

    def configure(self, settings: MPPISettings) -> None:
        """Use the cost settings of an MPPISettings from the next call."""
        for name, term in self.terms.items():
            term.settings = getattr(settings.cost, name)
        self.task = settings.task
        self.horizon = settings.horizon
        self.first_steps = settings.collision_first_steps
        self.step_stride = settings.collision_step_stride

    def compile_kernels(self, logger=None) -> None:
        """Run every term's kernel through torch.compile (CollisionSettings.compile_kernels)."""
        for term in self.terms.values():
            term.compile_kernel(logger)

    def warm_up(self) -> None:
        """Compile every compiled kernel now, not in the first plans (no-op when eager)."""
        for term in self.terms.values():
            term.warm_up()

    def active(self) -> list[CostTerm]:
        """Return the terms that add to the cost now, in registry order."""
        return [term for term in self.terms.values() if self.task in term.tasks and term.active]

    def checks_steps(self) -> bool:
        """Whether an active term sees the checked steps (a collision term)."""
        return any(term.checks_steps for term in self.active())

    def needs_spheres(self) -> bool:
        """Whether the rollout's kinematics should hold the sphere centres of every step."""
        checked, _ = self.collision_steps.layout(self.horizon, self.first_steps,
                                                 self.step_stride)
        return len(checked) == self.horizon and self.checks_steps()

    def __call__(self, rollout: Rollout):
        """Return the total cost (K, H) and the weighted terms {name: (K, H)}."""
        terms = {name: term() for name, term in self.deferred(rollout).items()}
        return sum(terms.values()), terms

    def deferred(self, rollout: Rollout) -> dict[str, Callable[[], torch.Tensor]]:
        """
        Return the active weighted terms as calls {name: () -> (K, H)}, in order.

        The names are a subsequence of ``TERM_NAMES``. The checked steps of the
        collision terms are built here, once for both (``scripts/bench mppi``
        times each call and that step apart).
        """
        active = self.active()
        calls = {}
        if self.checks_steps():
            checked, owner = self.collision_steps(rollout, self.first_steps, self.step_stride)
            every_step = len(owner) == checked.shape[1]  # then owner is 0..H-1: no copy

            def spread(cost):
                return cost if every_step else cost[:, owner]
        for term in active:
            if term.checks_steps:
                calls[term.name] = lambda term=term: spread(term(checked))
            else:
                calls[term.name] = lambda term=term: term(rollout)
        return calls
