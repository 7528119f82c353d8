"""
Analytic self-collision over the sphere pairs that decide it (``scripts/prune_self_collision``).

Of the 644 checked sphere pairs of the Panda's sphere model most never hold a
configuration's largest penetration while that penetration matters to the
cost (above -``PRUNE_BAND``): two spheres further along the same links are
always closer. ``select_pairs`` keeps the pairs that hold it for at least one
of a large labelled set (the jointNERF training mixture); the model then
computes the analytic penetration over those pairs only, from the sphere
centres the scene term needs anyway. It is exact where it keeps a pair, so it
never flags a configuration the full model clears.

The cost needs the penetration only where it exceeds the margin's floor
(``penetration_above``), and most configurations of a rollout clear every
kept pair by far (of 540,000 in reaching rollouts, 0.04 % came within 2 cm).
So the model first bounds each configuration's penetration from above with a
few bounding spheres (``bounding_clusters``) and checks the kept pairs only
where the bound reaches the floor.

The pairs file (YAML) holds sphere index pairs and a fingerprint of the sphere
model and kinematics they were chosen for: loading refuses a file made for
another sphere file or URDF (PairsError).
"""

import argparse
import hashlib
from pathlib import Path
import time

import numpy as np
from storm_ros.collision.base import SelfCollisionModel
from storm_ros.data import data_path, DataFileError
from storm_ros.robot.model import RobotModel
from storm_ros.runtime import CompiledKernel, configure_torch, WARM_UP_BATCHES
import torch
from tqdm import tqdm
import yaml

DEFAULT_PAIRS = 'config/self_collision/pruned_pairs.yaml'
PRUNE_BAND = 0.03  # m: a pair is kept if it holds the largest penetration above -PRUNE_BAND
CHUNK = 1024  # configurations per pass: temporaries stay in cache (fastest of 256..4096)
CLUSTER_RADIUS = 0.15  # m: the largest bounding sphere of a cluster (bounding_clusters)
ROUNDING = 1e-4  # m added to every bounding radius: covers float32 rounding of the bound
# Selecting a near configuration's centres and checking it costs about 3x checking it
# in place (6,000 configurations, one thread: 0.44 against 0.14 us), so beyond this
# share of the batch every configuration is checked.
SELECT_AT_MOST = 0.125


class PairsError(RuntimeError):
    """A pruned-pairs file is missing or unusable: ``path`` and ``reason`` say why."""

    def __init__(self, path, reason: str):
        super().__init__(f'pruned sphere pairs {path}: {reason}')
        self.path = path
        self.reason = reason


def ready_sphere_centres(robot: RobotModel) -> np.ndarray:
    """Return the sphere centres (S, 3) m at the ready pose, in float64."""
    return robot.kinematics(dtype=torch.float64)(
        torch.as_tensor(robot.ready[None]), jacobian=False).sphere_centers[0].numpy()


def fingerprint(robot: RobotModel) -> str:
    """Return a digest of the sphere model and of the sphere centres at the ready pose."""
    spheres = robot.spheres
    first, second, _ = spheres.self_collision_sphere_pairs()
    centres = ready_sphere_centres(robot)
    digest = hashlib.sha256()
    for array in (spheres.radius, first, second, np.round(centres, 6)):
        digest.update(np.ascontiguousarray(array, np.float64).tobytes())
    digest.update('|'.join(spheres.link).encode())
    return digest.hexdigest()[:16]


def select_pairs(robot: RobotModel, q: np.ndarray, labels: np.ndarray,
                 batch: int = 50_000, progress: bool = False) -> np.ndarray:
    """
    Return the sphere pairs (P', 2) that hold the largest penetration of some q.

    q (N, n) rad with their analytic labels (N,) m; only configurations with a
    label above -PRUNE_BAND count.
    """
    first, second, _ = robot.spheres.self_collision_sphere_pairs()
    kinematics = robot.kinematics()
    index = torch.as_tensor(np.stack([first, second], axis=1))
    pairs = (index, radius_sums(kinematics.sphere_radius, index))
    used = np.zeros(len(first), bool)
    with torch.inference_mode():
        for start in tqdm(range(0, len(q), batch), desc='pairs', unit='batch',
                          disable=not progress):
            near = labels[start:start + batch] > -PRUNE_BAND
            rows = kinematics(torch.as_tensor(q[start:start + batch][near]),
                              jacobian=False).sphere_centers.permute(1, 2, 0)
            if rows.shape[-1]:
                used[pair_penetrations(rows, *pairs).argmax(0).numpy()] = True
    return np.stack([first[used], second[used]], axis=1)


def save_pairs(path: str | Path, robot: RobotModel, pairs: np.ndarray, report: dict) -> None:
    """Write the pairs (P, 2) with the robot's fingerprint and a report mapping to path."""
    content = {'fingerprint': fingerprint(robot), 'report': report,
               'pairs': [[int(i), int(j)] for i, j in pairs]}
    Path(path).write_text(yaml.safe_dump(content, sort_keys=False, width=100,
                                         default_flow_style=None))


def load_pairs(robot: RobotModel, path: str | Path | None = None) -> np.ndarray:
    """Read the pairs (P, 2) of a pairs file (default: the shipped one) made for robot."""
    if path is None:
        try:
            path = data_path(DEFAULT_PAIRS)
        except DataFileError as exc:
            raise PairsError(DEFAULT_PAIRS, f'missing: {exc}') from exc
    try:
        content = yaml.safe_load(Path(path).read_text())
        pairs = np.array(content['pairs'], dtype=int).reshape(-1, 2)
        made_for = content['fingerprint']
    except (OSError, yaml.YAMLError, TypeError, KeyError, ValueError) as exc:
        raise PairsError(path, f'unreadable: {type(exc).__name__}: {exc}') from exc
    if made_for != fingerprint(robot):
        raise PairsError(path, 'made for another sphere model or URDF; run '
                               'scripts/prune_self_collision')
    if len(pairs) == 0 or pairs.min() < 0 or pairs.max() >= len(robot.spheres.link):
        raise PairsError(path, 'sphere indices out of range')
    return pairs


def bounding_clusters(robot: RobotModel, largest: float = CLUSTER_RADIUS):
    """
    Group each link's spheres into clusters, each inside one bounding sphere.

    Returns the cluster of each sphere (S,), and per cluster its centre
    sphere (C,) and bounding radius (C,) m: the largest distance from the
    centre sphere's centre to a member's surface, at most ``largest`` m
    where a sphere allows. Spheres of one link keep their distances in every
    configuration, so the bound holds for all q. Greedy: each cluster is
    centred on the sphere that covers most of the link's spheres left.
    """
    spheres = robot.spheres
    centres = ready_sphere_centres(robot)
    reach = np.linalg.norm(centres[:, None] - centres[None], axis=-1) + spheres.radius[None]
    cluster = np.empty(len(centres), int)
    centre_spheres, radii = [], []
    links = np.asarray(spheres.link)
    for link in dict.fromkeys(spheres.link):
        left = np.flatnonzero(links == link)
        while len(left):
            covers = reach[np.ix_(left, left)] <= largest  # [centre, member]
            best = int(np.argmax(covers.sum(axis=1)))
            members = left[covers[best] | (left == left[best])]
            cluster[members] = len(centre_spheres)
            centre_spheres.append(left[best])
            radii.append(reach[left[best], members].max() + ROUNDING)
            left = np.setdiff1d(left, members)
    return cluster, np.array(centre_spheres), np.array(radii)


def radius_sums(radius: torch.Tensor, pairs: torch.Tensor) -> torch.Tensor:
    """Return r_a + r_b (P, 1) m of the sphere index pairs (P, 2) of radii (S,) m."""
    return (radius[pairs[:, 0]] + radius[pairs[:, 1]])[:, None]


def pair_penetrations(rows: torch.Tensor, pairs: torch.Tensor,
                      radius_sum: torch.Tensor) -> torch.Tensor:
    """
    Return r_a + r_b - |c_a - c_b| (P, B) m of each pair.

    rows: sphere centres (S, 3, B) m; pairs: sphere indices (P, 2), contiguous;
    radius_sum (P, 1) m (``radius_sums``).
    """
    # Compiled, the two index columns must stay strided views: from contiguous
    # (P,) indices inductor vectorises over the pairs with emulated gathers
    # instead of over the batch, 10-15x slower (15,000 configurations, one
    # thread: 28-37 against 2.2-2.6 ms).
    delta = (rows.index_select(0, pairs[:, 0]) - rows.index_select(0, pairs[:, 1])).square()
    return radius_sum - (delta[:, 0] + delta[:, 1] + delta[:, 2]).sqrt()


def largest_pair_penetration(rows: torch.Tensor, pairs: torch.Tensor,
                             radius_sum: torch.Tensor) -> torch.Tensor:
    """
    Return the largest of ``pair_penetrations`` (B,) m.

    Written without in-place operations: torch.compile fuses these into one
    loop (6,000 configurations: 0.8 ms, against 3.8 ms for the in-place
    form), while eagerly in-place would be only 15 % faster.
    """
    return pair_penetrations(rows, pairs, radius_sum).amax(0)


class PrunedSelfCollision(SelfCollisionModel):
    """The analytic penetration over a subset of sphere pairs, from sphere centres."""

    kind = 'pruned'
    uses_sphere_centers = True

    def __init__(self, robot: RobotModel, pairs: np.ndarray, device: str | torch.device = 'cpu',
                 dtype: torch.dtype = torch.float32, margin: float = 0.0,
                 compile_kernel: bool = False, logger=None):
        super().__init__(margin)
        self.kinematics = robot.kinematics(device, dtype)
        self.sphere_count = len(robot.spheres.link)
        device = self.kinematics.device
        self._pairs = torch.as_tensor(np.ascontiguousarray(pairs), device=device)
        self._radius_sum = radius_sums(self.kinematics.sphere_radius, self._pairs)
        # The cluster pairs that hold a kept pair, as pairs of their centre spheres:
        # r_a + r_b - |c_a - c_b| <= R_A + R_B - |c_A - c_B| bounds every pair within.
        cluster, centre_spheres, radii = bounding_clusters(robot)
        held = np.unique(cluster[np.asarray(pairs)], axis=0)
        self._bounding_pairs = torch.as_tensor(centre_spheres[held], device=device)
        self._bounding_radius_sum = self.kinematics.chain.tensor(radii[held].sum(axis=1)[:, None])
        self._kernel = CompiledKernel(largest_pair_penetration, compile_kernel, logger)

    @classmethod
    def load(cls, robot: RobotModel, path: str | Path | None = None,
             device: str | torch.device = 'cpu', dtype: torch.dtype = torch.float32,
             margin: float = 0.0, compile_kernel: bool = False,
             logger=None) -> 'PrunedSelfCollision':
        """Load the pairs file (default: shipped) made for robot; PairsError if unusable."""
        return cls(robot, load_pairs(robot, path), device, dtype, margin, compile_kernel, logger)

    @torch.inference_mode()  # as the MPPI step runs: another grad mode would recompile
    def warm_up(self) -> None:
        """Compile the kernel now (two batch sizes: the dynamic-shape kernel), if compiling."""
        if self._kernel.compiled:
            for batch in WARM_UP_BATCHES:
                q = torch.zeros(batch, self.kinematics.model.dof, dtype=self._radius_sum.dtype,
                                device=self._radius_sum.device)
                # Every configuration near this floor: the bounding pairs, then all pairs.
                self.penetration_above(q, torch.tensor(-1.0))

    @property
    def pair_count(self) -> int:
        """Return the number of sphere pairs checked."""
        return len(self._pairs)

    def penetration(self, q: torch.Tensor,
                    sphere_centers: torch.Tensor | None = None) -> torch.Tensor:
        """
        Return the largest penetration d (...) m over the kept pairs of q (..., n) rad.

        sphere_centers (B, S, 3) m as KinematicsResult holds them (a view of
        (S, 3, B) storage, read without a copy); computed from q when None.
        """
        rows = self._rows(q, sphere_centers)
        return self._largest(rows, self._pairs, self._radius_sum).view(q.shape[:-1])

    def penetration_above(self, q: torch.Tensor, floor: torch.Tensor,
                          sphere_centers: torch.Tensor | None = None) -> torch.Tensor:
        """
        Return max(d, floor) (...) m, checking the kept pairs only where the bound reaches floor.

        The bounding clusters' penetration bounds d from above; where it is
        at most floor, so is d.
        """
        rows = self._rows(q, sphere_centers)
        floor = floor.expand(q.shape[:-1]).reshape(-1)
        bound = self._largest(rows, self._bounding_pairs, self._bounding_radius_sum)
        near = torch.nonzero(bound > floor).view(-1)
        if len(near) > len(bound) * SELECT_AT_MOST:
            largest = self._largest(rows, self._pairs, self._radius_sum)
            return torch.maximum(largest, floor).view(q.shape[:-1])
        result = torch.maximum(bound, floor)
        if len(near):
            # A batch of one would make the compiled kernel specialise and compile
            # again (seconds) in the middle of a plan: check it twice instead.
            checked = near.repeat(2) if len(near) == 1 else near
            largest = self._largest(rows.index_select(2, checked), self._pairs, self._radius_sum)
            result[checked] = torch.maximum(largest, floor[checked])
        return result.view(q.shape[:-1])

    def _rows(self, q: torch.Tensor, sphere_centers: torch.Tensor | None) -> torch.Tensor:
        """Return the sphere centres (S, 3, B) m of q (..., n), computed when None is given."""
        batch = q[..., 0].numel()
        if sphere_centers is None:
            sphere_centers = self.kinematics(q.reshape(-1, q.shape[-1]),
                                             jacobian=False).sphere_centers
        if sphere_centers.shape != (batch, self.sphere_count, 3):
            raise ValueError(f'sphere_centers must be ({batch}, {self.sphere_count}, 3), '
                             f'got {tuple(sphere_centers.shape)}')
        return sphere_centers.permute(1, 2, 0)

    def _largest(self, rows: torch.Tensor, pairs: torch.Tensor,
                 radius_sum: torch.Tensor) -> torch.Tensor:
        """
        Return ``largest_pair_penetration`` (B,) m of centres rows (S, 3, B).

        Eagerly the batch goes in chunks, so that the pair temporaries stay in
        cache; compiled, in one fused pass.
        """
        if self._kernel.compiled:
            return self._kernel(rows, pairs, radius_sum)
        parts = [largest_pair_penetration(rows[..., start:start + CHUNK], pairs, radius_sum)
                 for start in range(0, rows.shape[-1], CHUNK)]
        return torch.cat(parts)


def main(argv=None) -> None:
    """Select the pairs from the jointNERF training mixture, check them, write the file."""
    from storm_ros.collision.dataset import make_dataset
    from storm_ros.collision.accuracy import accuracy, HELD_OUT_SEED
    from storm_ros.collision.train import TrainConfig

    parser = argparse.ArgumentParser(prog='scripts/prune_self_collision', description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--seed', type=int, default=TrainConfig.seed)
    parser.add_argument('--output', type=Path, default=Path(DEFAULT_PAIRS))
    args = parser.parse_args(argv)
    configure_torch()
    robot = RobotModel.load()
    config = TrainConfig()
    started = time.perf_counter()
    q, labels = make_dataset(robot, config.mixture, args.seed)
    pairs = select_pairs(robot, q, labels, progress=True)
    seconds = time.perf_counter() - started
    held_q, held_labels = make_dataset(robot, config.mixture.scaled(config.held_out),
                                       HELD_OUT_SEED)
    model = PrunedSelfCollision(robot, pairs)
    with torch.inference_mode():
        predicted = model.penetration(torch.as_tensor(held_q)).numpy()
    band = held_labels > -PRUNE_BAND
    report = {'seed': args.seed, 'configurations': len(q), 'seconds': round(seconds, 1),
              'pairs_kept': len(pairs),
              'pairs_checked': len(robot.spheres.self_collision_sphere_pairs()[0]),
              'held_out': accuracy(predicted, held_labels),
              'held_out_max_error_in_band_m': float(
                  np.abs(predicted - held_labels)[band].max())}
    save_pairs(args.output, robot, pairs, report)
    print(yaml.safe_dump(report, sort_keys=False))


if __name__ == '__main__':
    main()
