"""The shipped jointNERF weights: accuracy on held-out data, loading errors, fallback."""

from dataclasses import replace
import json

import numpy as np
import pytest
from storm_ros.collision.accuracy import (
    accuracy, CLEAR, HELD_OUT_SEED, HELD_OUT_SIZE, MAX_FALSE_POSITIVE, MAX_MEAN_ABS_ERROR,
    MIN_RECALL, PENETRATING)
from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.collision.dataset import make_dataset, Mixture
from storm_ros.collision.factory import make_self_collision
from storm_ros.collision.jointnerf import (
    DEFAULT_WEIGHTS, JointNERF, LearnedSelfCollision, load_jointnerf, save_jointnerf,
    WeightsError)
from storm_ros.collision.train import predict, train, TrainConfig
from storm_ros.data import data_path
import torch

MAX_WEIGHTS_BYTES = 2 * 1024 * 1024
pytestmark = pytest.mark.usefixtures('one_thread')


@pytest.fixture(scope='module')
def shipped(robot):
    return LearnedSelfCollision.load(robot)


def report():
    return json.loads(data_path(DEFAULT_WEIGHTS).with_suffix('.json').read_text())


def test_shipped_weights_meet_the_bar_on_held_out_configurations(robot, shipped):
    """100,000 configurations, the training mixture (uniform/Halton/boundary) of another seed."""
    assert report()['seed'] != HELD_OUT_SEED
    mixture = TrainConfig().mixture.scaled(HELD_OUT_SIZE)
    q, labels = make_dataset(robot, mixture, HELD_OUT_SEED)
    assert len(q) == HELD_OUT_SIZE
    metrics = accuracy(predict(shipped.network, torch.from_numpy(q)).numpy(), labels)
    assert metrics['penetrating_count'] > 5000 and metrics['clear_count'] > 20000
    assert metrics['mean_abs_error_m'] < MAX_MEAN_ABS_ERROR, metrics
    assert metrics['recall_penetrating'] >= MIN_RECALL, (
        f'flags {metrics["recall_penetrating"]:.4%} of the configurations penetrating '
        f'> {PENETRATING} m', metrics)
    assert metrics['false_positive_clear'] < MAX_FALSE_POSITIVE, (
        f'flags {metrics["false_positive_clear"]:.4%} of those clear by > {CLEAR} m', metrics)


def test_shipped_weights_are_small_and_reported():
    path = data_path(DEFAULT_WEIGHTS)
    assert path.stat().st_size < MAX_WEIGHTS_BYTES
    content = report()
    assert content['data']['train'] >= 1_000_000
    assert set(content['git']) == {'revision', 'dirty'}


def test_takes_raw_joint_positions_in_any_batch_shape(robot, shipped):
    q = torch.as_tensor(np.random.default_rng(0).uniform(
        robot.limits.lower, robot.limits.upper, (20, 30, robot.dof)), dtype=torch.float32)
    d = shipped.penetration(q)
    assert d.shape == (20, 30)
    assert torch.allclose(d.reshape(-1), shipped.penetration(q.reshape(-1, robot.dof)))
    shipped_margin = LearnedSelfCollision(shipped.network, margin=0.01)
    assert torch.equal(shipped_margin.cost(q), torch.clamp(d + 0.01, min=0.0))
    ready = torch.tensor(robot.ready[None], dtype=torch.float32)
    assert shipped.penetration(ready).item() < -CLEAR


def test_missing_weights_give_one_clear_error(robot, tmp_path):
    path = tmp_path / 'absent.pt'
    with pytest.raises(WeightsError, match='missing') as caught:
        load_jointnerf(path, robot)
    assert caught.value.path == path
    assert str(path) in str(caught.value)


def corrupt_files(tmp_path, robot):
    """Yield (path, expected reason fragment) of damaged or unfitting weights files."""
    shipped = data_path(DEFAULT_WEIGHTS).read_bytes()
    cases = {'garbage.pt': (b'not a torch file', 'corrupt'),
             'truncated.pt': (shipped[:len(shipped) // 2], 'corrupt'),
             'empty.pt': (b'', 'corrupt')}
    for name, (content, reason) in cases.items():
        (tmp_path / name).write_bytes(content)
        yield tmp_path / name, reason
    torch.save({'weights': [1, 2, 3]}, tmp_path / 'other.pt')
    yield tmp_path / 'other.pt', 'corrupt'
    content = torch.load(data_path(DEFAULT_WEIGHTS), weights_only=True)
    content['state_dict']['layers.0.weight'] = torch.zeros(3, 3)
    torch.save(content, tmp_path / 'shape.pt')
    yield tmp_path / 'shape.pt', 'corrupt'
    network = load_jointnerf()
    with torch.no_grad():
        network.layers[0].weight[0, 0] = float('nan')
    save_jointnerf(tmp_path / 'nan.pt', network, content['probe_q'], content['probe_labels'])
    yield tmp_path / 'nan.pt', 'non-finite'
    save_jointnerf(tmp_path / 'stale.pt', load_jointnerf(), content['probe_q'],
                   content['probe_labels'] + 0.01)
    yield tmp_path / 'stale.pt', 'other kinematics or spheres'


def test_corrupt_weights_give_one_clear_error(robot, tmp_path):
    for path, reason in corrupt_files(tmp_path, robot):
        with pytest.raises(WeightsError, match=reason) as caught:
            load_jointnerf(path, robot)
        assert caught.value.path == path, path


class Recorder:
    def __init__(self):
        self.messages = []

    def warning(self, message):
        self.messages.append(message)


def test_factory_falls_back_to_analytic_with_one_warning(robot, tmp_path):
    path = tmp_path / 'absent.pt'
    logger = Recorder()
    model = make_self_collision('learned', robot, weights=path, fallback_to_analytic=True,
                                logger=logger, margin=0.03)
    assert isinstance(model, AnalyticSelfCollision) and model.margin == 0.03
    assert len(logger.messages) == 1 and str(path) in logger.messages[0]
    with pytest.raises(WeightsError):
        make_self_collision('learned', robot, weights=path, fallback_to_analytic=False)
    assert make_self_collision('learned', robot, fallback_to_analytic=False).kind == 'learned'
    with pytest.raises(ValueError, match='kind'):
        make_self_collision('neural', robot)


def test_training_is_deterministic_given_the_seed(robot):
    config = TrainConfig(mixture=Mixture(600, 600, 600), validation=200, held_out=200,
                         epochs=2, batch_size=512, mining_rounds=1, mining_pool=1000)

    def run(seed):
        network, _, _, report = train(robot, replace(config, seed=seed), progress=False)
        weights = torch.cat([value.reshape(-1) for value in network.state_dict().values()])
        return weights, report
    first, report = run(3)
    assert report['data']['mined'][0] > 0
    assert report['data']['train'] == config.mixture.total + report['data']['mined'][0]
    assert torch.equal(first, run(3)[0])
    assert not torch.equal(first, run(4)[0])
    with pytest.raises(ValueError, match='reserved'):
        train(robot, replace(config, seed=HELD_OUT_SEED))


def test_untrained_network_normalises_inside(robot):
    network = JointNERF(robot.dof)
    q = torch.rand(64, robot.dof)
    labels = 0.05 * torch.randn(64) - 0.03
    network.fit_normalisation(q, labels)
    assert torch.allclose(network.label_mean, labels.mean())
    assert set(network.state_dict()) >= {'feature_mean', 'feature_scale', 'label_mean',
                                         'label_scale'}
