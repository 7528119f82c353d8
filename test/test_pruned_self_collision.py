"""The pruned analytic self-collision model: exact where it matters, refused when stale."""

import numpy as np
import pytest
from storm_ros.collision.accuracy import (
    accuracy, HELD_OUT_SEED, HELD_OUT_SIZE, MIN_RECALL)
from storm_ros.collision.analytic import AnalyticSelfCollision
from storm_ros.collision.dataset import make_dataset
from storm_ros.collision.factory import make_self_collision
from storm_ros.collision.pruned import (
    bounding_clusters, CLUSTER_RADIUS, load_pairs, PairsError, PRUNE_BAND, PrunedSelfCollision,
    save_pairs, select_pairs)
from storm_ros.collision.train import TrainConfig
from storm_ros.robot.model import RobotModel, SphereModel
from storm_ros.runtime import CompiledKernel
import torch
from torch._dynamo.utils import counters

pytestmark = pytest.mark.usefixtures('one_thread')
MAX_FALSE_ALARMS = 0.001  # issue 18: <= 0.1 % flagged of those clear by > 2 cm


def test_shipped_pairs_meet_the_bar_and_are_exact_near_contact(robot):
    pruned = PrunedSelfCollision.load(robot)
    assert pruned.pair_count < AnalyticSelfCollision(robot).distance.pair_count / 2
    q, labels = make_dataset(robot, TrainConfig().mixture.scaled(HELD_OUT_SIZE), HELD_OUT_SEED)
    with torch.inference_mode():
        predicted = pruned.penetration(torch.as_tensor(q)).numpy()
    metrics = accuracy(predicted, labels)
    assert metrics['penetrating_count'] > 5000 and metrics['clear_count'] > 20000
    assert metrics['recall_penetrating'] >= MIN_RECALL, metrics
    assert metrics['false_positive_clear'] <= MAX_FALSE_ALARMS, metrics
    near = labels > -PRUNE_BAND
    assert np.abs(predicted - labels)[near].max() < 1e-4
    assert np.all(predicted <= labels + 1e-6), 'a subset of the pairs never penetrates more'


def test_selection_keeps_the_deciding_pairs_of_its_data(robot, tmp_path):
    q, labels = make_dataset(robot, TrainConfig().mixture.scaled(20_000), 7)
    pairs = select_pairs(robot, q, labels)
    model = PrunedSelfCollision(robot, pairs)
    with torch.inference_mode():
        predicted = model.penetration(torch.as_tensor(q).view(100, 200, -1)).numpy()
    assert predicted.shape == (100, 200)
    near = labels > -PRUNE_BAND
    np.testing.assert_allclose(predicted.ravel()[near], labels[near], atol=1e-5)
    path = tmp_path / 'pairs.yaml'
    save_pairs(path, robot, pairs, {'seed': 7})
    np.testing.assert_array_equal(load_pairs(robot, path), pairs)


def test_pairs_made_for_other_spheres_are_refused_and_the_factory_falls_back(robot, tmp_path):
    spheres = robot.spheres
    grown = SphereModel(spheres.link, spheres.center, spheres.radius * 1.1,
                        spheres.ignored_link_pairs, spheres.mask_extra_margin)
    other = RobotModel(robot.tree, robot.limits, grown, robot.base_link, robot.ee_link,
                       robot.named_configurations)
    with pytest.raises(PairsError, match='another sphere model'):
        PrunedSelfCollision.load(other)
    broken = tmp_path / 'broken.yaml'
    broken.write_text('pairs: [1, 2')
    with pytest.raises(PairsError, match='unreadable'):
        load_pairs(robot, broken)
    messages = []

    class Logger:
        def warning(self, message):
            messages.append(message)

    model = make_self_collision('pruned', other, logger=Logger(), margin=0.02)
    assert isinstance(model, AnalyticSelfCollision) and model.margin == 0.02
    assert len(messages) == 1 and 'scripts/prune_self_collision' in messages[0]


def test_the_compiled_pairs_agree_with_the_eager_ones(robot):
    eager = PrunedSelfCollision.load(robot)
    compiled = PrunedSelfCollision.load(robot, compile_kernel=True)
    compiled.warm_up()
    q = torch.as_tensor(np.random.default_rng(5).uniform(
        robot.limits.lower, robot.limits.upper, (3000, robot.dof)), dtype=torch.float32)
    with torch.inference_mode():
        np.testing.assert_allclose(compiled.penetration(q), eager.penetration(q), atol=1e-6)


def test_bounding_clusters_hold_their_links_spheres(robot):
    cluster, centre_spheres, radii = bounding_clusters(robot)
    links = np.asarray(robot.spheres.link)
    assert np.all(links[centre_spheres[cluster]] == links), 'a cluster stays on one link'
    assert len(centre_spheres) < len(links) / 2
    q = np.random.default_rng(8).uniform(robot.limits.lower, robot.limits.upper, (200, robot.dof))
    centres = robot.kinematics(dtype=torch.float64)(torch.as_tensor(q),
                                                    jacobian=False).sphere_centers.numpy()
    surface = (np.linalg.norm(centres - centres[:, centre_spheres[cluster]], axis=-1)
               + robot.spheres.radius)
    assert np.all(surface <= radii[cluster]), 'every member inside its bound, in every q'
    single = np.bincount(cluster) == 1
    assert np.all(radii[~single] <= CLUSTER_RADIUS + 1e-3)


@pytest.mark.parametrize('compile_kernel', [False, True])
def test_the_penetration_above_a_floor_is_exact_and_skips_the_clear(robot, compile_kernel):
    """max(d, floor) exactly; the kept pairs checked only for the few near contact, if few."""
    model = PrunedSelfCollision.load(robot, compile_kernel=compile_kernel)
    model.warm_up()
    graphs = counters['stats']['unique_graphs']
    uniform = torch.as_tensor(np.random.default_rng(6).uniform(
        robot.limits.lower, robot.limits.upper, (20_000, robot.dof)), dtype=torch.float32)
    checked = []
    with torch.inference_mode():
        depth = model.penetration(uniform)
        # As in a rollout: most configurations far from contact, a few near it.
        near, far = uniform[depth > -0.02], uniform[depth < -0.15]
        q = torch.cat([near[:60], far[:2940]]).view(50, 60, robot.dof)
        depth = model.penetration(q)
        model._largest = lambda rows, pairs, radius_sum, largest=model._largest: (
            checked.append(rows.shape[-1]) or largest(rows, pairs, radius_sum))
        per_step = -0.02 - torch.linspace(0.0, 0.05, 60)  # as a swept margin gives
        for floor, selected in ((torch.tensor(-0.02), True), (per_step, True),
                                (torch.tensor(-1.0), False)):
            checked.clear()
            torch.testing.assert_close(model.penetration_above(q, floor), torch.maximum(
                depth, floor), atol=0.0, rtol=0.0)
            assert int((depth > floor).sum()) <= checked[1], checked
            assert (checked[1] < depth.numel() / 8) == selected, checked
        one_near = torch.cat([near[:1], far[:15]])
        expected = model.penetration(one_near).clamp(min=-0.02)
        checked.clear()
        torch.testing.assert_close(model.penetration_above(one_near, torch.tensor(-0.02)),
                                   expected, atol=0.0, rtol=0.0)
    assert checked == [16, 2], 'the one near configuration is checked twice'
    assert counters['stats']['unique_graphs'] == graphs, 'no compile after warm_up'


def test_a_kernel_that_cannot_compile_warns_once_and_runs_eagerly():
    from torch._inductor import config

    messages = []

    class Logger:
        def warning(self, message):
            messages.append(message)

    def doubled_cosine(x):
        return 2.0 * torch.cos(x) + 0.5

    # config.patch, not monkeypatch: undoing a monkeypatch of the config module leaves
    # fx_graph_cache missing, and every later compile in the process fails.
    with config.patch({'cpp.cxx': ('/nonexistent/c++',), 'fx_graph_cache': False}):
        kernel = CompiledKernel(doubled_cosine, True, Logger())
        x = torch.linspace(0.0, 1.0, 1000)
        for _ in range(3):
            assert torch.equal(kernel(x), doubled_cosine(x))
    assert not kernel.compiled
    assert len(messages) == 1 and 'doubled_cosine' in messages[0] and 'eagerly' in messages[0]
