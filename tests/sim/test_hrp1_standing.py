"""HRP1 stands under the paper's PD (eq. 23) with the default gains and its rotors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runpattern.robot.actuators import load_actuator_table
from runpattern.robot.description import load_robot_description
from runpattern.robot.gains import derive_gains
from runpattern.robot.model import RobotModel
from runpattern.robot.roles import find_joint_roles
from runpattern.sim.backend import robot_load_spec
from runpattern.sim.controllers.base import JointReferences
from runpattern.sim.controllers.gains import gains_of_table
from runpattern.sim.controllers.paper import PaperPDController
from runpattern.sim.loop import simulate
from runpattern.sim.pybullet_backend import PybulletBackend

ROBOT_YAML = Path(__file__).resolve().parents[2] / "robots" / "hrp1" / "robot.yaml"
KNEE_BEND_RAD = 0.6  # a moderate crouch, feet flat: hip and ankle pitch −0.3 rad each
ELBOW_RAD = -0.3


@pytest.fixture
def hrp1():
    if not ROBOT_YAML.is_file():
        pytest.skip("robots/hrp1 not present")
    description = load_robot_description(ROBOT_YAML)
    table = load_actuator_table(description.actuators_path, description.urdf_names.movable_joints)
    backend = PybulletBackend()
    spec = robot_load_spec(description, table)
    assert len(spec.rotors) == 28  # every HRP1 joint has a geared motor
    backend.load_robot(spec)
    yield backend
    backend.close()


def _crouch(joints: tuple[str, ...]) -> np.ndarray:
    q = np.zeros(len(joints))
    for side in "lr":
        q[joints.index(f"{side}_hip_pitch")] = -KNEE_BEND_RAD / 2
        q[joints.index(f"{side}_knee")] = KNEE_BEND_RAD
        q[joints.index(f"{side}_ankle_pitch")] = -KNEE_BEND_RAD / 2
        q[joints.index(f"{side}_elbow")] = ELBOW_RAD
    return q


def test_hrp1_stands_two_seconds_under_paper_pd(hrp1):
    joints = hrp1.joint_names
    q = _crouch(joints)
    # Put the soles 1 mm above the ground.
    hrp1.reset((0.0, 0.0, 1.0), (0, 0, 0, 1), q)
    height = 1.0 - float(hrp1.link_position_in_world("l_sole")[2]) + 1e-3
    refs = JointReferences.constant(joints, q, (0.0, 0.0, height), 2.0, hrp1.dt_s)
    robot = RobotModel.load(ROBOT_YAML)
    gains = gains_of_table(derive_gains(robot, find_joint_roles(robot), hrp1.dt_s))
    result = simulate(hrp1, PaperPDController(gains), refs)
    log = result.log
    assert result.fall is None
    assert hrp1.robot_mass_kg == pytest.approx(117.0)  # kg, the paper's HRP1
    assert log["contact_left"].all() and log["contact_right"].all()
    # Settled: the feet carry the weight within 1 % over the last 0.2 s.
    weight = hrp1.robot_mass_kg * hrp1.gravity_m_s2
    assert (log["fz_left"] + log["fz_right"]).iloc[-200:].mean() == pytest.approx(weight, rel=0.01)
    assert log["base_pitch"].abs().max() < 0.05  # rad
    assert log["base_roll"].abs().max() < 0.01  # rad
