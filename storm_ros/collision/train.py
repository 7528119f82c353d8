"""
Train jointNERF on analytic labels (``scripts/train_self_collision``).

Writes the weights (default: the shipped config/self_collision/jointnerf.pt)
and beside them a JSON report: git revision (+ dirty flag), seed, data sizes,
hyper-parameters, training time, and the accuracy on a validation set (its own
seed stream, derived from the training seed) and on the held-out set of the
shipped-weights test (metrics.HELD_OUT_SEED).

Determinism: given the seed, the data (numpy Generator, Halton scrambling), the
initialisation (torch.manual_seed) and the batch order (a seeded
torch.Generator) are fixed, and the CPU operations used are deterministic
(test_jointnerf checks two runs). The weights are then bit-identical for the
same seed, thread count (``--threads``), torch build and CPU instruction set;
float reductions inside matrix products are split per thread, so another
thread count gives slightly different weights. The default ``--threads 1`` is
the portable choice, and on a two-core machine shared with other work also the
fastest (measured here: 62 ms per batch of 2048 with one thread, 277 ms with
two, while other processes kept both cores busy).
"""

import argparse
from dataclasses import asdict, dataclass, field, replace
import json
import math
from pathlib import Path
import subprocess
import time

import numpy as np
from storm_ros.collision.accuracy import accuracy, HELD_OUT_SEED, HELD_OUT_SIZE
from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.collision.dataset import label, make_dataset, Mixture
from storm_ros.collision.jointnerf import DEFAULT_WEIGHTS, HIDDEN, JointNERF, save_jointnerf
from storm_ros.robot.model import RobotModel
from storm_ros.runtime import configure_torch
import torch
from tqdm import tqdm

PROBES = 64  # validation configurations stored with the weights (see jointnerf)


@dataclass(frozen=True)
class TrainConfig:
    """
    Data and optimisation settings of one training run.

    The loss is the weighted mean squared error; a label's weight is 1, plus
    boundary_weight where |d| < mixture.band (m), plus penetrating_weight where
    d > 0. Hard-example mining: mining_rounds times during training, a fresh
    mixture of mining_pool configurations is labelled, those the network gets
    wrong by more than mining_error (m) are kept, each with mining_copies
    perturbed copies (mining_sigma rad per joint), and all join the training set.
    """

    seed: int = 0
    mixture: Mixture = field(default_factory=lambda: Mixture(400_000, 400_000, 400_000))
    validation: int = 50_000
    held_out: int = HELD_OUT_SIZE
    epochs: int = 50
    batch_size: int = 2048
    learning_rate: float = 2e-3
    final_learning_rate: float = 1e-5
    boundary_weight: float = 2.0
    penetrating_weight: float = 10.0
    mining_rounds: int = 3
    mining_pool: int = 1_000_000
    mining_error: float = 0.005
    mining_copies: int = 4
    mining_sigma: float = 0.03
    hidden: tuple[int, ...] = HIDDEN


def git_revision() -> dict:
    """Return {'revision': HEAD or None, 'dirty': bool or None} of the checkout of this file."""
    root = Path(__file__).resolve().parent

    def git(*args):
        return subprocess.run(['git', *args], cwd=root, capture_output=True, text=True,
                              check=True).stdout.strip()
    try:
        return {'revision': git('rev-parse', 'HEAD'), 'dirty': bool(git('status', '--porcelain'))}
    except (OSError, subprocess.CalledProcessError):
        return {'revision': None, 'dirty': None}


def predict(network: JointNERF, q: torch.Tensor, batch: int = 65536) -> torch.Tensor:
    """Return network predictions (N,) m for q (N, n) rad, in batches, without autograd."""
    with torch.no_grad():
        return torch.cat([network(q[start:start + batch]) for start in range(0, len(q), batch)])


def mine_hard_examples(robot: RobotModel, network: JointNERF, labeller: AnalyticSelfCollision,
                       config: TrainConfig, seed: np.random.SeedSequence):
    """Return configurations (M, n) and labels (M,) where network errs (see TrainConfig)."""
    pool_seed, copy_seed = seed.spawn(2)
    q, labels = make_dataset(robot, config.mixture.scaled(config.mining_pool), pool_seed,
                             labeller)
    error = predict(network, torch.from_numpy(q)).numpy() - labels
    hard = np.abs(error) > config.mining_error
    copies = np.repeat(q[hard], config.mining_copies, axis=0)
    copies += np.random.default_rng(copy_seed).normal(0.0, config.mining_sigma, copies.shape)
    copies = np.clip(copies, robot.limits.lower, robot.limits.upper).astype(np.float32)
    return (torch.from_numpy(np.concatenate([q[hard], copies])),
            torch.from_numpy(np.concatenate([labels[hard], label(labeller, copies)])))


def loss_weight(labels: torch.Tensor, config: TrainConfig) -> torch.Tensor:
    """Return the loss weight of each label (N,) m (see TrainConfig)."""
    return (1.0 + config.boundary_weight * (labels.abs() < config.mixture.band).float()
            + config.penetrating_weight * (labels > 0).float())


def train(robot: RobotModel, config: TrainConfig, progress: bool = True):
    """
    Generate the data, train jointNERF and evaluate it.

    Return (network, probe_q (P, n), probe_labels (P,), report dict).
    """
    if config.seed == HELD_OUT_SEED:
        raise ValueError(f'seed {HELD_OUT_SEED} is reserved for the held-out set')
    torch.manual_seed(config.seed)
    labeller = AnalyticSelfCollision(robot)
    started = time.perf_counter()
    train_seed, valid_seed, *mining_seeds = np.random.SeedSequence(config.seed).spawn(
        2 + config.mining_rounds)
    q, labels = map(torch.from_numpy, make_dataset(robot, config.mixture, train_seed, labeller))
    valid_q, valid_labels = map(torch.from_numpy, make_dataset(
        robot, config.mixture.scaled(config.validation), valid_seed, labeller))
    data_seconds = time.perf_counter() - started
    sizes = {'mixture': len(q), 'mined': [], 'validation': len(valid_q)}
    mine_at = [config.epochs * (r + 1) // (config.mining_rounds + 1)
               for r in range(config.mining_rounds)]

    network = JointNERF(robot.dof, config.hidden)
    network.fit_normalisation(q, labels)
    optimiser = torch.optim.Adam(network.parameters(), lr=config.learning_rate)
    shuffle = torch.Generator().manual_seed(config.seed + 1)
    started = time.perf_counter()
    for epoch in tqdm(range(config.epochs), desc='jointNERF', unit='epoch', disable=not progress):
        if epoch in mine_at:
            mined_q, mined_labels = mine_hard_examples(robot, network.eval(), labeller, config,
                                                       mining_seeds[mine_at.index(epoch)])
            q, labels = torch.cat([q, mined_q]), torch.cat([labels, mined_labels])
            sizes['mined'].append(len(mined_q))
        weight = loss_weight(labels, config)
        batches = torch.randperm(len(q), generator=shuffle).split(config.batch_size)
        network.train()
        for step, batch in enumerate(batches):
            progress_fraction = (epoch + step / len(batches)) / config.epochs
            optimiser.param_groups[0]['lr'] = config.final_learning_rate + 0.5 * (
                config.learning_rate - config.final_learning_rate) * (
                1.0 + math.cos(math.pi * progress_fraction))
            error = (network(q[batch]) - labels[batch]) / network.label_scale
            loss = (error.square() * weight[batch]).mean()
            optimiser.zero_grad(set_to_none=True)
            loss.backward()
            optimiser.step()
        network.eval()
        metrics = accuracy(predict(network, valid_q).numpy(), valid_labels.numpy())
        tqdm.write(f'epoch {epoch + 1}/{config.epochs}: {len(q)} configurations, validation '
                   f'mae {1e3 * metrics["mean_abs_error_m"]:.3f} mm, recall '
                   f'{metrics["recall_penetrating"]:.4f}, false positives '
                   f'{metrics["false_positive_clear"]:.4f}')
    train_seconds = time.perf_counter() - started

    held_q, held_labels = make_dataset(robot, config.mixture.scaled(config.held_out),
                                       HELD_OUT_SEED, labeller)
    held_q = torch.from_numpy(held_q)
    report = {
        'git': git_revision(),
        'seed': config.seed,
        'threads': torch.get_num_threads(),
        'torch': torch.__version__,
        'config': asdict(config),
        'data': {'train': len(q), **sizes, 'held_out': len(held_q),
                 'held_out_seed': HELD_OUT_SEED},
        'seconds': {'data': round(data_seconds, 1), 'training': round(train_seconds, 1)},
        'validation': accuracy(predict(network, valid_q).numpy(), valid_labels.numpy()),
        'held_out': accuracy(predict(network, held_q).numpy(), held_labels),
    }
    return network, valid_q[:PROBES], valid_labels[:PROBES], report


def main(argv=None) -> None:
    """Parse the command line, train, write the weights and the JSON report."""
    defaults = TrainConfig()
    parser = argparse.ArgumentParser(prog='scripts/train_self_collision', description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--seed', type=int, default=defaults.seed)
    for part in ('uniform', 'halton', 'boundary'):
        parser.add_argument(f'--{part}', type=int, default=getattr(defaults.mixture, part),
                            help=f'{part} training configurations')
    parser.add_argument('--validation', type=int, default=defaults.validation)
    parser.add_argument('--epochs', type=int, default=defaults.epochs)
    parser.add_argument('--batch-size', type=int, default=defaults.batch_size)
    parser.add_argument('--learning-rate', type=float, default=defaults.learning_rate)
    parser.add_argument('--boundary-weight', type=float, default=defaults.boundary_weight)
    parser.add_argument('--penetrating-weight', type=float, default=defaults.penetrating_weight)
    parser.add_argument('--mining-rounds', type=int, default=defaults.mining_rounds)
    parser.add_argument('--hidden', type=int, nargs='+', default=list(defaults.hidden),
                        help='widths of the hidden layers')
    parser.add_argument('--threads', type=int, default=1,
                        help='torch intra-op threads (see Determinism above)')
    parser.add_argument('--output', type=Path, default=Path(DEFAULT_WEIGHTS),
                        help='weights file; the report goes beside it as .json')
    parser.add_argument('--quiet', action='store_true', help='no progress bar')
    args = parser.parse_args(argv)
    configure_torch(args.threads)
    mixture = Mixture(args.uniform, args.halton, args.boundary)
    config = replace(defaults, seed=args.seed, mixture=mixture, validation=args.validation,
                     epochs=args.epochs, batch_size=args.batch_size,
                     learning_rate=args.learning_rate, boundary_weight=args.boundary_weight,
                     penetrating_weight=args.penetrating_weight, mining_rounds=args.mining_rounds,
                     hidden=tuple(args.hidden))
    network, probe_q, probe_labels, report = train(RobotModel.load(), config, not args.quiet)
    save_jointnerf(args.output, network, probe_q, probe_labels)
    report['weights'] = args.output.name
    report['weights_bytes'] = args.output.stat().st_size
    args.output.with_suffix('.json').write_text(json.dumps(report, indent=2) + '\n')
    print(json.dumps({key: report[key] for key in ('seconds', 'validation', 'held_out')},
                     indent=2))


if __name__ == '__main__':
    main()
