"""
Collision checking of the robot.

Self-collision comes in three interchangeable models, the analytic sphere
model, the same over the sphere pairs that decide it (pruned) and the learned
jointNERF (see base.SelfCollisionModel). All give the signed
largest penetration d (m, positive = penetrating) between the spheres of
non-ignored link pairs, and the MPPI cost term max(0, d + margin) (paper Eq 5).
``make_self_collision`` picks one by name. The scene's distance grid
(scene_grid) is what the scene-collision term (storm_ros.mpc.costs.scene_collision,
paper Eq 6) reads.
"""

from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.collision.base import SelfCollisionModel
from storm_ros.collision.factory import DEFAULT_KIND, KINDS, make_self_collision
from storm_ros.collision.jointnerf import JointNERF, LearnedSelfCollision, WeightsError
from storm_ros.collision.pruned import PairsError, PrunedSelfCollision

__all__ = ['AnalyticSelfCollision', 'DEFAULT_KIND', 'JointNERF', 'KINDS',
           'LearnedSelfCollision', 'PairsError', 'PrunedSelfCollision', 'SelfCollisionModel',
           'WeightsError', 'make_self_collision']
