"""Samplers, the dt schedule, warm-start shifts and settings validation of the MPPI core."""

import dataclasses

import numpy as np
import pytest
from storm_ros.mpc.mppi_controller import MPPIController
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.mpc.rollout import integrate
from storm_ros.mpc.sampling import comb_filtered, halton_bspline, NoiseSampler
from storm_ros.mpc.schedule import shift_in_time, start_times, time_steps
from storm_ros.settings import settings_from_mapping, updated
import torch


def mean_abs_jerk(noise):
    return np.abs(np.diff(noise, 3, axis=1)).mean()


def test_halton_samples_are_deterministic():
    first = halton_bspline(64, 30, 7, 4, seed=3)
    assert np.array_equal(first, halton_bspline(64, 30, 7, 4, seed=3))
    assert not np.allclose(first, halton_bspline(64, 30, 7, 4, seed=4))
    assert first.shape == (64, 30, 7)
    assert first.std() == pytest.approx(1.0)


def test_bspline_and_comb_samples_are_smoother_than_raw_noise():
    raw = np.random.default_rng(0).standard_normal((500, 30, 7))
    spline = halton_bspline(500, 30, 7, 4, seed=0)
    comb = comb_filtered(500, 30, 7, (0.3, 0.4, 0.3), seed=0)
    assert mean_abs_jerk(spline) < 0.1 * mean_abs_jerk(raw)
    assert mean_abs_jerk(comb) < mean_abs_jerk(raw)


def test_comb_filter_formula():
    raw = np.random.default_rng(7).standard_normal((2, 12, 3))
    noise = comb_filtered(2, 10, 3, (0.5, 0.3, 0.2), seed=7)
    expected = 0.5 * raw[:, 2:] + 0.3 * raw[:, 1:-1] + 0.2 * raw[:, :-2]
    np.testing.assert_allclose(noise, expected / expected.std())


def noise_sampler(dtype=torch.float64, **changes) -> NoiseSampler:
    """Return a sampler of the planner's defaults for 7 joints, with ``changes`` to them."""
    settings = dataclasses.replace(MPPISettings.defaults(), knot_scale=4,
                                   comb_coefficients=[0.3, 0.4, 0.3], seed=0, **changes)
    return NoiseSampler(settings, 7, 'cpu', dtype)


def test_mixed_sampler_takes_the_ratio():
    sampler = noise_sampler(sampler='mixed', bspline_fraction=0.6, fixed_samples=True,
                            flip_signs=False)
    noise = sampler.sample(100, 30).numpy()
    splines, combs = noise[:60], noise[60:]
    assert mean_abs_jerk(splines) < 0.2 * mean_abs_jerk(combs)


def test_fixed_samples_are_reused_and_fresh_samples_change():
    fixed = noise_sampler(torch.float32, sampler='halton_bspline', fixed_samples=True,
                          flip_signs=False)
    assert fixed.sample(50, 30) is fixed.sample(50, 30)
    fresh = noise_sampler(torch.float32, sampler='random_comb', fixed_samples=False,
                          flip_signs=False)
    assert not torch.allclose(fresh.sample(50, 30), fresh.sample(50, 30))


def test_flipped_signs_keep_the_fixed_samples_per_joint():
    def sampler(flip_signs):
        return noise_sampler(sampler='mixed', bspline_fraction=0.6, fixed_samples=True,
                             flip_signs=flip_signs)
    fixed = sampler(False).sample(200, 30)
    flipping = sampler(True)
    first, second = flipping.sample(200, 30), flipping.sample(200, 30)
    assert not torch.equal(first, second)
    for flipped in (first, second):
        # Each (sequence, joint) is the fixed sample times one sign for the whole horizon.
        signs = flipped / fixed
        torch.testing.assert_close(signs, signs[:, :1].expand_as(signs))
        assert set(signs[:, 0].flatten().tolist()) == {-1.0, 1.0}
    flipping.restart()
    assert torch.equal(flipping.sample(200, 30), first), 'a restart draws the first signs again'


def test_default_schedule_matches_released_storm():
    dt = time_steps(30, 0.02, 15, 0.2)
    assert torch.allclose(dt[:15], torch.full((15,), 0.02, dtype=torch.float64))
    assert dt[-1].item() == pytest.approx(0.2)
    assert torch.all(torch.diff(dt[15:]) > 0)
    assert dt.sum().item() == pytest.approx(0.3 + sum(0.02 + 0.18 * k / 15
                                                      for k in range(1, 16)))
    uniform = time_steps(20, 0.05, 20, 0.05)
    assert torch.allclose(uniform, torch.full((20,), 0.05, dtype=torch.float64))


def test_shift_follows_time_on_the_non_uniform_schedule():
    dt = time_steps(30, 0.02, 15, 0.2)
    times = start_times(dt)
    # A sequence linear in time shifts exactly, whatever the step lengths.
    sequence = torch.stack([1.0 + 2.0 * times, -times], dim=1)
    for elapsed in (0.01, 0.03, 0.25):
        shifted = shift_in_time(sequence, dt, elapsed)
        inside = times + elapsed <= times[-1]
        expected = torch.stack([1.0 + 2.0 * (times + elapsed), -(times + elapsed)], dim=1)
        torch.testing.assert_close(shifted[inside], expected[inside])
        torch.testing.assert_close(shifted[~inside], sequence[-1].expand_as(shifted[~inside]))
    # Not rounded to an index: half a first step lands half way between values 0 and 1.
    half = shift_in_time(sequence, dt, 0.01)
    assert half[0, 0].item() == pytest.approx(0.5 * (sequence[0, 0] + sequence[1, 0]).item())


@pytest.mark.parametrize('change', [{'cost.pose.position_weight': -1.0}, {'num_particles': 0},
                                    {'horizon': 1}, {'cost.stop.weight': -5.0},
                                    {'temperature': 0.0}, {'sampler': 'sobol'},
                                    {'cost.pose.position_axis_weights': [1.0, 1.0]},
                                    {'num_particles': 5000}, {'braking_delays': []},
                                    {'braking_delays': [-0.1]},
                                    {'braking_acceleration_fraction': 0.0}])
def test_settings_reject_bad_values(change):
    with pytest.raises(ValueError):
        updated(MPPISettings.defaults(), change)


def test_settings_need_every_field():
    values = dataclasses.asdict(MPPISettings.defaults())
    del values['horizon']
    with pytest.raises(ValueError, match='horizon'):
        settings_from_mapping(MPPISettings, values)


def test_braking_sequences_follow_the_mean_then_stop(robot):
    settings = updated(MPPISettings.defaults(), {'braking_delays': [0.0, 0.1, 0.5]})
    controller = MPPIController(robot, settings, dtype=torch.float64)
    acceleration = torch.linspace(-0.5, 0.5, robot.dof, dtype=torch.float64)
    controller.mean[:] = acceleration
    qd0 = torch.linspace(0.4, -0.4, robot.dof, dtype=torch.float64)
    sequences = controller._braking(qd0)
    rollout = integrate(torch.zeros(robot.dof, dtype=torch.float64), qd0, sequences,
                        controller.dt)
    starts = start_times(controller.dt)
    deceleration = (settings.braking_acceleration_fraction
                    * torch.as_tensor(robot.limits.acceleration))
    for sequence, qd, delay in zip(sequences, rollout.qd, settings.braking_delays):
        coasting = starts < delay - 1e-6
        torch.testing.assert_close(sequence[coasting], acceleration.expand_as(sequence[coasting]))
        braking = sequence[~coasting]
        assert (braking.abs() <= deceleration + 1e-12).all()
        torch.testing.assert_close(qd[-1], torch.zeros(robot.dof, dtype=torch.float64))
        # Once at rest, a joint stays at rest.
        stopped = qd.abs() < 1e-9
        assert torch.equal(stopped, stopped.cummax(dim=0).values)


def test_new_settings_rebuild_only_the_groups_they_change(robot):
    settings = MPPISettings.defaults()
    controller = MPPIController(robot, settings, dtype=torch.float64)
    sampler, dt = controller.sampler, controller.dt
    controller.update_settings(dataclasses.replace(settings, temperature=0.5))
    assert controller.sampler is sampler and controller.dt is dt, 'no group changed'
    controller.update_settings(dataclasses.replace(settings, seed=settings.seed + 1))
    assert controller.sampler is not sampler, 'a sampling field rebuilds the sampler'
    controller.update_settings(dataclasses.replace(settings, seed=settings.seed + 1,
                                                   max_dt=2 * settings.max_dt))
    assert controller.dt[-1].item() == pytest.approx(2 * settings.max_dt), 'a schedule field'
    with pytest.raises(ValueError, match='read-only: max_particles, device'):
        controller.update_settings(dataclasses.replace(
            settings, max_particles=settings.max_particles + 1, device='cuda'))
