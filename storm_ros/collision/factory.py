"""Choose a self-collision model by name, as the planner configuration does."""

import logging
from pathlib import Path

from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.collision.base import SelfCollisionModel
from storm_ros.collision.jointnerf import LearnedSelfCollision, WeightsError
from storm_ros.collision.pruned import PairsError, PrunedSelfCollision
from storm_ros.robot.model import RobotModel
import torch

KINDS = ('analytic', 'learned', 'pruned')
# The fastest on CPUs that meets the accuracy bar (scripts/bench selfcollision): exact where
# it keeps a pair, and fed with the sphere centres the scene term computes anyway.
DEFAULT_KIND = 'pruned'


def make_self_collision(kind: str = DEFAULT_KIND, robot: RobotModel | None = None,
                        device: str | torch.device = 'cpu', dtype: torch.dtype = torch.float32,
                        margin: float = 0.0, weights: str | Path | None = None,
                        fallback_to_analytic: bool = True, logger=None,
                        compile_kernel: bool = False) -> SelfCollisionModel:
    """
    Return the self-collision model ``kind`` (one of KINDS) of robot.

    robot defaults to RobotModel.load(); margin (m) is the cost's margin;
    weights is the jointNERF file or the pruned-pairs file (default: the
    shipped one). When that file cannot be used, fallback_to_analytic returns
    the analytic model after one warning on logger (anything with
    ``.warning(str)``, e.g. an rclpy logger; default: this module's logging
    logger); otherwise the WeightsError or PairsError is raised. compile_kernel:
    run the pruned model's pairs through torch.compile (runtime.CompiledKernel).
    """
    if kind not in KINDS:
        raise ValueError(f'self-collision kind {kind!r} is not one of {KINDS}')
    robot = robot or RobotModel.load()
    loaders = {'learned': lambda: LearnedSelfCollision.load(robot, weights, device, dtype,
                                                            margin),
               'pruned': lambda: PrunedSelfCollision.load(robot, weights, device, dtype, margin,
                                                          compile_kernel, logger)}
    if kind in loaders:
        try:
            return loaders[kind]()
        except (WeightsError, PairsError) as exc:
            if not fallback_to_analytic:
                raise
            (logger or logging.getLogger(__name__)).warning(
                f'{exc}; using the analytic self-collision model instead')
    return AnalyticSelfCollision(robot, device, dtype, margin)
