"""
The interface shared by the self-collision models.

A model maps joint positions q (..., n) rad to the signed largest penetration
d (...) m between the collision spheres of non-ignored link pairs (positive =
penetrating, negative = clearance) and to the MPPI cost term max(0, d + margin)
(paper Eq 5). Leading dimensions are free: (B, n), or (K, H, n) for K rollouts
of H steps.
"""

from abc import ABC, abstractmethod

import torch


class SelfCollisionModel(ABC):
    """
    Self-collision penetration and cost of a batch of configurations.

    margin (m): the cost starts ``margin`` before contact. uses_sphere_centers:
    whether ``penetration`` uses sphere centres handed to it instead of
    computing its own kinematics; a caller of a model that ignores them need
    not compute them.
    """

    kind: str
    uses_sphere_centers: bool

    def __init__(self, margin: float = 0.0):
        self.margin = float(margin)

    @abstractmethod
    def penetration(self, q: torch.Tensor,
                    sphere_centers: torch.Tensor | None = None) -> torch.Tensor:
        """
        Return the signed largest penetration d (...) m of q (..., n) rad.

        sphere_centers: optional (B, S, 3) base-frame centres (m) of the same
        configurations, B = the product of q's leading dimensions, as
        KinematicsResult.sphere_centers gives them.
        """

    def penetration_above(self, q: torch.Tensor, floor: torch.Tensor,
                          sphere_centers: torch.Tensor | None = None) -> torch.Tensor:
        """
        Return max(d, floor) (...) m of q (..., n) rad: all the cost needs of d.

        floor: m, a 0-dim tensor or one of q's leading shape. A model may skip
        the configurations it can show to clear floor (the pruned model does).
        """
        return torch.maximum(self.penetration(q, sphere_centers), floor)

    def warm_up(self) -> None:
        """Do now what the first call would do once (compile a kernel); nothing by default."""

    def cost(self, q: torch.Tensor, sphere_centers: torch.Tensor | None = None) -> torch.Tensor:
        """Return the cost max(0, d + margin) (...) m of q (..., n) rad (sphere_centers: above)."""
        return self.penetration(q, sphere_centers).add_(self.margin).clamp_(min=0.0)
