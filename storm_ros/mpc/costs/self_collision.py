"""
Self-collision term (paper Eq 5) in units of its margin.

    c_self = max(0, d + margin) / margin

with d the model's signed largest penetration (m, storm_ros.collision). Eq 7
weighs c_self and the scene term c_scene with one alpha_c, and c_scene is
binary (1 in collision), so c_self is made dimensionless the same way: 1 at
contact, 0 at ``margin`` clearance. d grows by the checked steps' swept margin
(storm_ros.mpc.costs.collision_steps). In metres instead, alpha_c = 50 (the paper's
Table 3) would lose against the pose cost's 150 per metre and the arm would
push into itself (measured: 255 of 400 steps in collision on a Table-3 target).
"""

from dataclasses import dataclass

from storm_ros.collision.base import SelfCollisionModel
from storm_ros.mpc.costs.term import CostTerm
from storm_ros.settings import setting
import torch


@dataclass(frozen=True)
class SelfCollisionSettings:
    """The self-collision model and its term's weight (parameters cost.self_collision.*)."""

    weight: float = setting('alpha_c weight of the self-collision cost', 0.0, 1e7)
    margin: float = setting('the cost starts this far before contact (m); it is 1 at '
                            'contact', 0.001, 0.2)
    model: str = setting('self-collision model', read_only=True,
                         choices=('analytic', 'learned', 'pruned', 'none'))
    fallback: bool = setting('use the analytic model if the learned weights or the pruned '
                             'pairs cannot be loaded', read_only=True)


class SelfCollisionCost(CostTerm):
    """
    A SelfCollisionModel as an MPPI cost term; inactive until ``model`` is set.

    The planner builds the model from the settings (storm_ros.collision.factory).
    """

    name = 'self_collision'
    Settings = SelfCollisionSettings
    checks_steps = True

    def __init__(self, settings: SelfCollisionSettings, kinematics):
        super().__init__(settings, kinematics)
        self.model: SelfCollisionModel | None = None

    @property
    def active(self) -> bool:
        """Whether a model is set and the weight is > 0."""
        return self.model is not None and self.settings.weight > 0

    def warm_up(self) -> None:
        """Compile the model's kernel now (the factory built it compiled or eager)."""
        if self.model is not None:
            self.model.warm_up()

    def __call__(self, checked) -> torch.Tensor:
        """Return the weighted cost (K, C) of the checked steps of a rollout (a CheckedRollout)."""
        s = self.settings
        centers = checked.kinematics.sphere_centers if self.model.uses_sphere_centers else None
        # Below -(margin + inflation) the cost is 0 whatever the depth.
        floor = -(s.margin + checked.self_inflation)
        depth = self.model.penetration_above(checked.q, floor, centers) + checked.self_inflation
        return s.weight * (depth.add_(s.margin).clamp_(min=0.0) / s.margin)
