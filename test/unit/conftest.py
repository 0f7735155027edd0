"""Shared fixtures: the OP3 model and its kinematics, loaded once per test session."""
import pytest

from op3_manager.robot.kinematics import Kinematics
from op3_manager.robot.model import RobotModel


@pytest.fixture(scope='session')
def model():
    return RobotModel.load()


@pytest.fixture(scope='session')
def kin(model):
    return Kinematics(model)
