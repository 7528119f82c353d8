"""The registered cost terms and their nested settings (parameters cost.<term>.<field>)."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from storm_ros.mpc.costs.registry import CostSettings, TERM_NAMES, TERMS
from storm_ros.mpc.mppi_controller import MPPIController, RobotState
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.mpc.rollout import Rollout
from storm_ros.settings import leaf_fields, leaf_values, nested, settings_from_mapping, updated
import torch

README = Path(__file__).resolve().parents[1] / 'README.md'


def test_every_registered_term_has_its_section_and_its_parameters():
    assert [field.name for field in dataclasses.fields(CostSettings)] == list(TERM_NAMES)
    defaults = MPPISettings.defaults()
    readme = README.read_text()
    for term in TERMS:
        assert isinstance(getattr(defaults.cost, term.name), term.Settings)
        for name, _, _ in leaf_fields(term.Settings, f'cost.{term.name}.'):
            assert f'| `{name}` |' in readme, f'{name} is missing from the README tables'


def test_nested_settings_change_by_dotted_name():
    defaults = MPPISettings.defaults()
    changed = updated(defaults, {'cost.stop.weight': 0.0})
    before, after = leaf_values(defaults), leaf_values(changed)
    assert {name for name in before if before[name] != after[name]} == {'cost.stop.weight'}
    with pytest.raises(ValueError, match='cost.self_collision.model is read-only'):
        updated(defaults, {'cost.self_collision.model': 'analytic'})
    with pytest.raises(ValueError, match='cost.pose.norm must be one of'):
        updated(defaults, {'cost.pose.norm': 'cubic'})
    with pytest.raises(ValueError, match='unknown settings'):
        updated(defaults, {'cost.stop.gain': 1.0})
    values = leaf_values(defaults)
    del values['cost.pose.norm']
    with pytest.raises(ValueError, match=r"missing \['cost.pose.norm'\]"):
        settings_from_mapping(MPPISettings, nested(values))


def test_a_weight_change_reaches_its_term_at_the_next_step(robot):
    settings = dataclasses.replace(MPPISettings.defaults(), num_particles=64)
    controller = MPPIController(robot, settings)
    controller.set_goal([0.4, 0.3, 0.4], [1.0, 0.0, 0.0, 0.0])
    state = RobotState(robot.ready, np.full(robot.dof, 0.5), np.zeros(robot.dof))
    assert 'velocity' in controller.step(state, 0.0).costs
    controller.update_settings(updated(settings, {'cost.velocity.weight': 0.0}))
    plan = controller.step(state, 0.01)
    assert 'velocity' not in plan.costs, 'weight 0 leaves the term out'
    assert set(plan.costs) < set(TERM_NAMES)


def test_the_compiled_terms_agree_with_the_eager_ones(robot):
    from storm_ros.collision.scene_grid import DistanceGrid

    settings = dataclasses.replace(MPPISettings.defaults(), num_particles=50)
    eager, compiled = MPPIController(robot, settings), MPPIController(robot, settings)
    compiled.costs.compile_kernels()
    compiled.costs.warm_up()
    kernels = [term for term in TERMS if term.kernel_function is not None]
    assert {'manipulability', 'joint_limits', 'scene_collision'} <= {t.name for t in kernels}
    points = np.random.default_rng(3).uniform([0.3, -0.3, 0.0], [0.7, 0.3, 0.6], (400, 3))
    grid = DistanceGrid.from_points(points, [-0.5, -0.8, -0.2], [1.0, 0.8, 1.2], 0.02)
    rng = np.random.default_rng(4)
    shape = (50, settings.horizon, robot.dof)
    with torch.inference_mode():
        q = torch.as_tensor(rng.uniform(robot.limits.lower, robot.limits.upper, shape),
                            dtype=torch.float32)
        qd = torch.as_tensor(rng.normal(0.0, 1.5, shape), dtype=torch.float32)
        rollout = Rollout(q, qd, torch.zeros_like(q), eager.dt, torch.ones(settings.horizon))
        rollout.kinematics = eager.kinematics(q.reshape(-1, robot.dof), jacobian=False)
        for controller in (eager, compiled):
            controller.costs['scene_collision'].set_grid(grid)
        for term in kernels:
            ours, theirs = (c.costs.deferred(rollout)[term.name]() for c in (compiled, eager))
            assert compiled.costs[term.name].kernel.compiled
            torch.testing.assert_close(ours, theirs, atol=1e-5, rtol=1e-4,
                                       msg=lambda detail: f'{term.name}: {detail}')
            assert theirs.abs().sum() > 0, f'{term.name} is zero on every step: a weak check'
