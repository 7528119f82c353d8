"""Shared fixtures of the storm_ros test suite."""

from pathlib import Path

import pytest
from storm_ros.robot.model import RobotModel
import yaml

DATA = Path(__file__).parent / 'data'


def load_test_data(name: str):
    """Read a YAML file under test/data."""
    with open(DATA / name) as stream:
        return yaml.safe_load(stream)


@pytest.fixture(scope='session')
def robot() -> RobotModel:
    """Load the package's Panda model."""
    return RobotModel.load()
