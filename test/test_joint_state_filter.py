"""Predictive EMA joint-state filter: core behaviour and its numbers on the simulator fixture."""

import dataclasses

from conftest import DATA
import numpy as np
import pytest
from storm_ros.estimation.filter_accuracy import filter_metrics, lag_steps, minimum_jerk
from storm_ros.estimation.predictive_ema import (
    JointStateFilterSettings, PredictiveEmaFilter, StampError)
from storm_ros.estimation.tick_pause import TickPause, WAKE_MARGIN

FIXTURE = DATA / 'joint_state_reaching.npz'


@pytest.fixture(scope='module')
def settings() -> JointStateFilterSettings:
    """Return the filter settings of config/joint_state_filter.yaml."""
    return JointStateFilterSettings.defaults()


@pytest.fixture(scope='module')
def recording() -> dict:
    """Load the simulator's reaching motion (python -m storm_ros.estimation.filter_accuracy)."""
    with np.load(FIXTURE) as data:
        return dict(data)


def test_first_measurement_initialises(settings):
    flt = PredictiveEmaFilter(settings, 2)
    state = flt.update(1.0, [0.1, 0.2], [0.3, 0.4])
    np.testing.assert_allclose(state.position, [0.1, 0.2])
    np.testing.assert_allclose(state.velocity, [0.3, 0.4])
    assert not state.predicted and not state.reset and flt.stamp == 1.0


def test_plain_ema_before_any_command(settings):
    flt = PredictiveEmaFilter(settings, 1)
    flt.update(0.0, [0.0], [1.0])
    state = flt.update(0.001, [0.01], [2.0])
    a_q, a_qd = settings.position_coefficient, settings.velocity_coefficient
    np.testing.assert_allclose(state.position, [a_q * 0.01])
    np.testing.assert_allclose(state.velocity, [1.0 + a_qd * 1.0])
    assert not state.predicted


def test_prediction_uses_commanded_acceleration(settings):
    flt = PredictiveEmaFilter(settings, 1)
    flt.update(0.0, [0.0], [1.0])
    flt.set_command(0.0, [10.0])
    dt = 0.002
    predicted_q, predicted_qd = 1.0 * dt + 0.5 * 10.0 * dt ** 2, 1.0 + 10.0 * dt
    state = flt.update(dt, [predicted_q], [predicted_qd])
    np.testing.assert_allclose(state.position, [predicted_q])
    np.testing.assert_allclose(state.velocity, [predicted_qd])
    assert state.predicted and state.innovation == pytest.approx(0.0, abs=1e-12)


def test_exact_prediction_tracks_constant_acceleration_without_lag(settings):
    flt = PredictiveEmaFilter(settings, 1)
    t = np.arange(200) * 1e-3
    flt.update(0.0, [0.0], [0.0])
    for step, now in enumerate(t[1:]):
        if step % 10 == 0:  # a command every control period
            flt.set_command(now - 1e-3, [3.0])
        state = flt.update(now, [1.5 * now ** 2], [3.0 * now])
    assert state.velocity[0] == pytest.approx(3.0 * t[-1], rel=1e-9)


def test_stale_command_falls_back_to_plain_ema(settings):
    flt = PredictiveEmaFilter(settings, 1)
    flt.update(0.0, [0.0], [0.0])
    flt.set_command(0.0, [100.0])
    state = flt.update(settings.command_timeout + 0.001, [0.0], [0.0])
    assert not state.predicted
    np.testing.assert_allclose(state.velocity, [0.0])


def test_large_deviation_resets_to_measurement(settings):
    flt = PredictiveEmaFilter(settings, 2)
    flt.update(0.0, [0.0, 0.0], [0.0, 0.0])
    far = [0.0, settings.reset_threshold + 0.01]
    state = flt.update(0.001, far, [0.5, 0.5])
    assert state.reset
    np.testing.assert_allclose(state.position, far)
    np.testing.assert_allclose(state.velocity, [0.5, 0.5])
    assert not flt.update(0.002, far, [0.5, 0.5]).reset


@pytest.mark.parametrize('stamp', [1.0, 0.5])
def test_non_increasing_stamp_is_rejected_and_state_kept(settings, stamp):
    flt = PredictiveEmaFilter(settings, 1)
    flt.update(1.0, [0.3], [0.0])
    with pytest.raises(StampError):
        flt.update(stamp, [9.0], [9.0])
    assert flt.stamp == 1.0
    np.testing.assert_allclose(flt.update(1.001, [0.3], [0.0]).position, [0.3])


@pytest.mark.parametrize('position, velocity', [([np.nan], [0.0]), ([0.0], [np.inf]),
                                                ([0.0, 1.0], [0.0])])
def test_bad_values_are_rejected(settings, position, velocity):
    flt = PredictiveEmaFilter(settings, 1)
    with pytest.raises(ValueError):
        flt.update(0.0, position, velocity)
    with pytest.raises(ValueError):
        flt.set_command(0.0, [np.nan])
    assert flt.stamp is None


def test_live_settings_change_takes_effect(settings):
    flt = PredictiveEmaFilter(settings, 1)
    flt.update(0.0, [0.0], [0.0])
    flt.settings = dataclasses.replace(settings, velocity_coefficient=1.0)
    np.testing.assert_allclose(flt.update(0.001, [0.0], [0.7]).velocity, [0.7])


def test_lag_estimate_finds_a_known_delay():
    t = np.arange(0.0, 1.5, 1e-3)
    velocity = minimum_jerk(np.zeros(2), np.ones(2), 1.0, t)[1]
    delayed = minimum_jerk(np.zeros(2), np.ones(2), 1.0, t - 0.007)[1]
    assert lag_steps(delayed, velocity) == 7
    assert lag_steps(velocity, delayed) == -7


def test_filter_numbers_on_the_simulated_reach(settings, recording):
    """Issue numbers: velocity RMS >= 3x lower than raw, lag < 5 ms, position not worse."""
    metrics = filter_metrics(recording, settings)
    assert metrics['velocity_rms_raw'] >= 3.0 * metrics['velocity_rms_filtered']
    assert abs(metrics['velocity_lag_filtered_ms']) < 5.0
    assert metrics['position_rms_filtered'] <= metrics['position_rms_raw']


def test_prediction_is_what_removes_the_lag(settings, recording):
    """Without commands (plain EMA) the same coefficients lag by about (1 - a) / a steps."""
    silent = dict(recording, command_time=recording['command_time'][:0])
    metrics = filter_metrics(silent, settings)
    a_qd = settings.velocity_coefficient
    assert metrics['velocity_lag_filtered_ms'] == pytest.approx((1 - a_qd) / a_qd, abs=1.0)


def test_after_a_published_state_the_pause_ends_shortly_before_the_next_is_due():
    pause = TickPause()
    assert pause.remaining(5.0) == 0.0  # nothing published yet: listen
    pause.published(10.0, 0.01)
    assert pause.remaining(10.0) == pytest.approx(0.01 - WAKE_MARGIN)
    assert pause.remaining(10.01 - WAKE_MARGIN) == 0.0
    assert pause.remaining(10.02) == 0.0
