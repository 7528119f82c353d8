"""Shared fixtures of the storm_ros test suite."""

from pathlib import Path

import pytest
from storm_ros.collision.factory import make_self_collision
from storm_ros.gc_freeze import freeze_start_up_objects
from storm_ros.mpc.mppi_controller import MPPIController
from storm_ros.mpc.mppi_settings import MPPISettings
from storm_ros.robot.model import RobotModel
from storm_ros.settings import updated
import torch
import yaml

DATA = Path(__file__).parent / 'data'


def load_test_data(name: str):
    """Read a YAML file under test/data."""
    with open(DATA / name) as stream:
        return yaml.safe_load(stream)


@pytest.fixture(autouse=True)
def short_garbage_collections():
    """
    Freeze what earlier tests left alive before each test.

    The test process holds the suite's imports and fixtures; one full
    collection over them took 0.25-0.3 s (measured), a stall in which a
    test's stand-in node missed 0.3 s of a 1 kHz best-effort stream.
    """
    freeze_start_up_objects()


@pytest.fixture(scope='session')
def robot() -> RobotModel:
    """Load the package's Panda model."""
    return RobotModel.load()


@pytest.fixture
def one_thread():
    """
    Run torch on one intra-op thread during a test, then restore the count.

    For tests made of many small operations: on two cores shared with other
    processes, two threads spin in every operation (measured: a small
    training run 7 s with two threads, 0.1 s with one).
    """
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def controller_with_self_collision(robot: RobotModel, overrides: dict) -> MPPIController:
    """Return an MPPIController at the defaults + ``overrides`` with its self-collision model."""
    settings = updated(MPPISettings.defaults(), overrides)
    term = settings.cost.self_collision
    controller = MPPIController(robot, settings)
    controller.costs['self_collision'].model = make_self_collision(term.model, robot,
                                                                   margin=term.margin)
    return controller


class HandClock:
    """A wall clock the test moves by hand: ``now`` (s) is what it reads."""

    def __init__(self):
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def wall_clock() -> HandClock:
    """Give a test a wall clock that stands until it moves ``now``."""
    return HandClock()
