"""Choose a self-collision model by name, as the planner configuration does."""

import logging
from pathlib import Path

from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.collision.base import SelfCollisionModel
from storm_ros.collision.jointnerf import LearnedSelfCollision, WeightsError
from storm_ros.robot.model import RobotModel
import torch

KINDS = ('analytic', 'learned')
# The faster of the two on CPUs that meets the accuracy bar (scripts/bench selfcollision).
DEFAULT_KIND = 'learned'


def make_self_collision(kind: str = DEFAULT_KIND, robot: RobotModel | None = None,
                        device: str | torch.device = 'cpu', dtype: torch.dtype = torch.float32,
                        margin: float = 0.0, weights: str | Path | None = None,
                        fallback_to_analytic: bool = True, logger=None) -> SelfCollisionModel:
    """
    Return the self-collision model ``kind`` ('analytic' or 'learned') of robot.

    robot defaults to RobotModel.load(); margin (m) is the cost's margin;
    weights is the jointNERF file (default: the shipped one). When the weights
    cannot be used, fallback_to_analytic returns the analytic model after one
    warning on logger (anything with ``.warning(str)``, e.g. an rclpy logger;
    default: this module's logging logger); otherwise the WeightsError is raised.
    """
    if kind not in KINDS:
        raise ValueError(f'self-collision kind {kind!r} is not one of {KINDS}')
    robot = robot or RobotModel.load()
    if kind == 'learned':
        try:
            return LearnedSelfCollision.load(robot, weights, device, dtype, margin)
        except WeightsError as exc:
            if not fallback_to_analytic:
                raise
            (logger or logging.getLogger(__name__)).warning(
                f'{exc}; using the analytic self-collision model instead')
    return AnalyticSelfCollision(robot, device, dtype, margin)
