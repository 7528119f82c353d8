"""
Labelled configurations for jointNERF: uniform, Halton and near-boundary samples.

A data set is a mixture (``Mixture``) of three parts, each within the joint
position limits: uniform random configurations, a scrambled Halton sequence
(scipy.stats.qmc), and configurations near the collision boundary — copies of
uniform samples with |d| < ``band`` perturbed by Gaussian noise of
``sigma`` rad per joint (clipped to the limits). Labels are the analytic
penetration d (m). Everything is drawn from one seed.
"""

from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc
from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.robot.model import RobotModel
import torch

LABEL_BATCH = 65536  # configurations labelled per call (bounds memory)


@dataclass(frozen=True)
class Mixture:
    """
    Configuration counts of the three parts of a data set, and the boundary sampling.

    band (m): seeds of the boundary part have |d| < band; sigma (rad): the
    standard deviation of the per-joint perturbation of a seed; the seeds are
    found among pool_factor x boundary uniform configurations (not part of the
    data set).
    """

    uniform: int
    halton: int
    boundary: int
    band: float = 0.03
    sigma: float = 0.05
    pool_factor: int = 5

    @property
    def total(self) -> int:
        """Return the number of configurations."""
        return self.uniform + self.halton + self.boundary

    def scaled(self, total: int) -> 'Mixture':
        """Return the same proportions for ``total`` configurations."""
        uniform = round(total * self.uniform / self.total)
        halton = round(total * self.halton / self.total)
        return Mixture(uniform, halton, total - uniform - halton, self.band, self.sigma,
                       self.pool_factor)


def label(model: AnalyticSelfCollision, q: np.ndarray) -> np.ndarray:
    """Return the analytic penetration (N,) m of configurations q (N, n) rad, float32."""
    out = np.empty(len(q), np.float32)
    with torch.inference_mode():
        for start in range(0, len(q), LABEL_BATCH):
            part = torch.as_tensor(q[start:start + LABEL_BATCH], dtype=model.kinematics.dtype)
            out[start:start + LABEL_BATCH] = model.penetration(part).numpy()
    return out


def make_dataset(robot: RobotModel, mixture: Mixture, seed: int | np.random.SeedSequence,
                 model: AnalyticSelfCollision | None = None) -> tuple[np.ndarray, np.ndarray]:
    """
    Return configurations q (N, n) rad and labels d (N,) m, both float32, N = mixture.total.

    The parts follow each other in the order uniform, Halton, boundary. One
    numpy Generator made from ``seed`` draws everything, the Halton scrambling
    included.
    """
    model = model or AnalyticSelfCollision(robot)
    lower, upper = robot.limits.lower, robot.limits.upper
    rng = np.random.default_rng(seed)
    uniform = rng.uniform(lower, upper, (mixture.uniform, robot.dof))
    halton = qmc.scale(qmc.Halton(robot.dof, scramble=True, seed=rng).random(mixture.halton),
                       lower, upper)
    pool = rng.uniform(lower, upper, (mixture.pool_factor * mixture.boundary, robot.dof))
    seeds = pool[np.abs(label(model, pool)) < mixture.band]
    if mixture.boundary and not len(seeds):
        raise ValueError(f'no uniform sample lies within {mixture.band} m of the boundary')
    picked = seeds[rng.integers(0, max(len(seeds), 1), mixture.boundary)]
    boundary = np.clip(picked + rng.normal(0.0, mixture.sigma, picked.shape), lower, upper)
    q = np.concatenate([uniform, halton, boundary]).astype(np.float32)
    return q, label(model, q)
