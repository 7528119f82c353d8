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

from storm_ros.collision.base import SelfCollisionModel
import torch


class SelfCollisionTerm:
    """Wrap a SelfCollisionModel (margin > 0) as an MPPI cost term (K, H)."""

    def __init__(self, model: SelfCollisionModel):
        if model.margin <= 0:
            raise ValueError('the self-collision margin must be positive')
        self.model = model

    def __call__(self, checked) -> torch.Tensor:
        """Return the cost (K, C) of the checked steps of a rollout (a CheckedRollout)."""
        model = self.model
        centers = checked.kinematics.sphere_centers if model.uses_sphere_centers else None
        depth = model.penetration(checked.q, centers) + checked.self_inflation
        return depth.add_(model.margin).clamp_(min=0.0) / model.margin
