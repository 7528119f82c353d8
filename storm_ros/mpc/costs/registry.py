"""
The cost terms of paper Eq 7, in the order the planner reports them.

``CostSettings`` has one section per registered term, named as the term, so
each term's settings are the planner parameters ``cost.<term>.<field>``. A new
term (storm_ros.mpc.costs.term.CostTerm) is one module, one entry in
``TERMS`` and its values under ``cost:`` in config/planner.yaml.
"""

import dataclasses

from storm_ros.mpc.costs.ball import BallCost, TrayTiltCost
from storm_ros.mpc.costs.joint_limits import JointLimitCost
from storm_ros.mpc.costs.manipulability import ManipulabilityCost
from storm_ros.mpc.costs.pose import PoseCost
from storm_ros.mpc.costs.scene_collision import SceneCollisionCost
from storm_ros.mpc.costs.self_collision import SelfCollisionCost
from storm_ros.mpc.costs.stop import StopCost
from storm_ros.mpc.costs.velocity import VelocityCost

TERMS = (PoseCost, StopCost, VelocityCost, JointLimitCost, ManipulabilityCost,
         SelfCollisionCost, SceneCollisionCost, TrayTiltCost, BallCost)
"""Every cost term, in the order a CostStack sums and reports them."""

TERM_NAMES = tuple(term.name for term in TERMS)
"""The terms' names: keys of a plan's costs and sections of CostSettings."""

CostSettings = dataclasses.make_dataclass(
    'CostSettings', [(term.name, term.Settings) for term in TERMS], frozen=True,
    namespace={'__doc__': 'The settings of every cost term, one section per term name.',
               '__module__': __name__})
