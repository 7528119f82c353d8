"""Analytic self-collision against a brute-force numpy reference, and its cost term."""

from itertools import combinations

import numpy as np
import pytest
from storm_ros.collision.analytic import AnalyticSelfCollision, sphere_pair_blocks
from storm_ros.data import data_path
import torch
import yaml

pytestmark = pytest.mark.usefixtures('one_thread')


def sphere_file():
    """Read spheres {link: (centres (k, 3), radii (k,))} and the ignored pairs from the file."""
    with open(data_path('config/spheres.yaml')) as stream:
        content = yaml.safe_load(stream)
    spheres = {link: (np.array(s, float)[:, :3], np.array(s, float)[:, 3])
               for link, s in content['spheres'].items()}
    ignored = {frozenset((a, b)) for a, partners in content['self_collision_ignore'].items()
               for b in partners}
    return spheres, ignored


def reference_penetration(robot, q):
    """Brute force over every sphere pair of every non-ignored link pair, float64 numpy."""
    spheres, ignored = sphere_file()
    links = list(spheres)
    rotation, position = robot.kinematics(dtype=torch.float64).link_poses(
        torch.as_tensor(q, dtype=torch.float64), links)
    rotation, position = rotation.numpy(), position.numpy()
    centres = {link: np.einsum('bij,kj->bki', rotation[:, n], spheres[link][0])
               + position[:, n, None] for n, link in enumerate(links)}
    best = np.full(len(q), -np.inf)
    for a, b in combinations(links, 2):
        if frozenset((a, b)) in ignored:
            continue
        for i, radius_a in enumerate(spheres[a][1]):
            for j, radius_b in enumerate(spheres[b][1]):
                gap = np.linalg.norm(centres[a][:, i] - centres[b][:, j], axis=-1)
                best = np.maximum(best, radius_a + radius_b - gap)
    return best


def uniform(robot, count, seed):
    return np.random.default_rng(seed).uniform(robot.limits.lower, robot.limits.upper,
                                               (count, robot.dof))


@pytest.fixture(scope='module')
def analytic(robot):
    return AnalyticSelfCollision(robot)


@pytest.fixture(scope='module')
def analytic64(robot):
    return AnalyticSelfCollision(robot, dtype=torch.float64)


def test_blocks_cover_every_checked_pair_once(robot):
    first, second, _ = robot.spheres.self_collision_sphere_pairs()
    expected = set(zip(first.tolist(), second.tolist()))
    covered = [(i, j) for r0, r1, c0, c1 in sphere_pair_blocks(robot.spheres)
               for i in range(r0, r1) for j in range(c0, c1)]
    assert len(covered) == len(set(covered)) == len(expected)
    assert set(covered) == expected


def test_matches_brute_force_reference(robot, analytic, analytic64):
    q = uniform(robot, 1500, seed=1)
    expected = reference_penetration(robot, q)
    assert (expected > 0).any() and (expected < 0).any()
    small_chunks = AnalyticSelfCollision(robot, chunk=256)  # chunk seams inside the batch
    for model, tolerance in ((analytic, 2e-6), (small_chunks, 2e-6), (analytic64, 1e-12)):
        got = model.penetration(torch.as_tensor(q, dtype=model.kinematics.dtype)).numpy()
        np.testing.assert_allclose(got, expected, atol=tolerance)


def test_precomputed_centres_give_the_same_value(robot, analytic):
    q = torch.as_tensor(uniform(robot, 300, seed=2), dtype=torch.float32)
    centres = analytic.kinematics(q, jacobian=False).sphere_centers
    from_q = analytic.penetration(q)
    assert torch.equal(analytic.penetration(q, centres), from_q)
    assert torch.equal(analytic.penetration(q, centres.contiguous()), from_q)
    rollouts = analytic.penetration(q.view(30, 10, 7), centres)
    assert rollouts.shape == (30, 10)
    assert torch.equal(rollouts.reshape(-1), from_q)
    with pytest.raises(ValueError, match='sphere_centers'):
        analytic.penetration(q, centres[:, :-1])


def test_zero_crossing_in_joint_space(robot, analytic64):
    """Bisect the reference to d = 0 between a free and a colliding configuration."""
    q = uniform(robot, 400, seed=3)
    d = reference_penetration(robot, q)
    free, hit = q[np.argmin(np.abs(d + 0.03))], q[np.argmin(np.abs(d - 0.03))]
    low, high = 0.0, 1.0
    for _ in range(50):
        middle = (low + high) / 2
        if reference_penetration(robot, (free + middle * (hit - free))[None])[0] > 0:
            high = middle
        else:
            low = middle
    t = np.array([low - 1e-4, low, high, high + 1e-4])
    path = free + t[:, None] * (hit - free)
    expected = reference_penetration(robot, path)
    assert abs(expected[1]) < 1e-12 and abs(expected[2]) < 1e-12
    assert expected[0] < 0 < expected[3]
    got = analytic64.penetration(torch.as_tensor(path)).numpy()
    np.testing.assert_allclose(got, expected, atol=1e-12)
    assert got[0] < 0 < got[3]


def test_touching_spheres_and_ignored_pairs(robot, analytic64):
    """Place spheres 100 m apart, then bring one sphere of each link pair into contact."""
    links = np.array(robot.spheres.link)
    radius = robot.spheres.radius
    far = np.zeros((len(links), 3))
    far[:, 0] = 100.0 * np.arange(len(links))
    q = torch.zeros(1, robot.dof, dtype=torch.float64)

    def penetration(centres):
        return analytic64.penetration(q, torch.as_tensor(centres)[None]).item()

    assert penetration(far) < -99.0
    _, ignored = sphere_file()
    checked = 0
    for a, b in combinations(robot.spheres.links, 2):
        i, j = np.flatnonzero(links == a)[-1], np.flatnonzero(links == b)[0]
        for overlap in (0.0, 0.01, -0.01):
            centres = far.copy()
            centres[j] = centres[i] + [0.0, radius[i] + radius[j] - overlap, 0.0]
            got = penetration(centres)
            if frozenset((a, b)) in ignored:
                assert got < -99.0, (a, b)  # only the far pairs count
            else:
                assert got == pytest.approx(overlap, abs=1e-12), (a, b, overlap)
        checked += frozenset((a, b)) not in ignored
    assert checked == len(robot.spheres.self_collision_link_pairs())


def test_ready_pose_is_clear(robot, analytic):
    d = analytic.penetration(torch.tensor(robot.ready[None], dtype=torch.float32)).item()
    assert d < -0.05
    assert d == pytest.approx(reference_penetration(robot, robot.ready[None])[0], abs=2e-6)


def test_folded_elbow_pushing_the_hand_into_the_shoulder_is_flagged(robot, analytic):
    folded = np.array([[0.0, 0.5, 0.0, -3.0, 0.0, 0.5, 0.0]])
    d = analytic.penetration(torch.tensor(folded, dtype=torch.float32)).item()
    assert d > 0.1
    assert d == pytest.approx(reference_penetration(robot, folded)[0], abs=2e-6)


def test_cost_is_hinge_of_penetration_plus_margin(robot):
    model = AnalyticSelfCollision(robot, margin=0.02)
    q = torch.as_tensor(uniform(robot, 2000, seed=4), dtype=torch.float32)
    d = model.penetration(q)
    cost = model.cost(q)
    assert torch.equal(cost, torch.clamp(d + 0.02, min=0.0))
    assert (cost[d < -0.02] == 0).all() and (cost[d > -0.02] > 0).all()
