"""The stance slip damping's scale: each joint's free-floating inertia, links and rotors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runpattern.robot.model import BASE_NV, IDENTITY_QUATERNION_XYZW, RobotModel, import_pinocchio
from runpattern.sim.controllers.running.options import StabilisedOptions
from runpattern.sim.controllers.running.stance import free_floating_joint_inertias_kgm2

ROBOTS = Path(__file__).resolve().parents[4] / "robots"


@pytest.fixture(scope="module")
def hrp1() -> RobotModel:
    return RobotModel.load(ROBOTS / "hrp1" / "robot.yaml")


@pytest.mark.parametrize("rotor_share", [0.0, 1.0])
def test_inertia_is_the_response_to_a_torque_on_that_joint_alone(hrp1, rotor_share) -> None:
    """1/(M⁻¹)_ii against the articulated-body algorithm: a unit torque on joint i alone,
    body at rest and free in space, no gravity, accelerates it by 1/I_i."""
    pin = import_pinocchio()
    robot = hrp1
    posture = robot.neutral_joint_angles_rad()
    inertia = free_floating_joint_inertias_kgm2(robot, posture, rotor_share)
    model = pin.Model(robot.model)
    model.armature[:] = 0.0
    model.armature[BASE_NV:] = rotor_share * robot.armature_kgm2
    model.gravity.linear[:] = 0.0
    data = model.createData()
    q = robot.q_from(np.zeros(3), IDENTITY_QUATERNION_XYZW, posture)
    for i in range(0, len(robot.joint_names), 5):
        tau = np.zeros(model.nv)
        tau[BASE_NV + i] = 1.0
        ddq = pin.aba(model, data, q, np.zeros(model.nv), tau)
        # Two algorithms on one model: agreement to round-off (1e-9 relative).
        assert 1.0 / ddq[BASE_NV + i] == pytest.approx(inertia[i], rel=1e-9)


def test_inertia_lies_between_the_rotor_and_the_joint_space_diagonal(hrp1) -> None:
    """A Schur complement: rotor share ≤ 1/(M⁻¹)_ii ≤ M_ii (links and rotor)."""
    pin = import_pinocchio()
    robot = hrp1
    posture = robot.neutral_joint_angles_rad()
    inertia = free_floating_joint_inertias_kgm2(robot, posture, 1.0)
    q = robot.q_from(np.zeros(3), IDENTITY_QUATERNION_XYZW, posture)
    model = pin.Model(robot.model)
    model.armature[:] = 0.0
    diagonal = np.diag(pin.crba(model, model.createData(), q))[BASE_NV:] + robot.armature_kgm2
    assert np.all(inertia > robot.armature_kgm2)
    assert np.all(inertia <= diagonal * (1.0 + 1e-12))


def test_slip_damping_scales_on_the_links_of_a_robot_without_rotors() -> None:
    """JVRC-1 has no actuator table: the damping scales on its links' inertia (before, on
    the zero armature, it had none), and the default rate keeps D·dt/I = rate·dt under
    the explicit-damping bound 2 at 1 ms (docs/robots.md)."""
    robot = RobotModel.load(ROBOTS / "jvrc1" / "robot.yaml")
    assert not np.any(robot.armature_kgm2)
    posture = robot.neutral_joint_angles_rad()
    with_rotors = free_floating_joint_inertias_kgm2(robot, posture, 1.0)
    links_only = free_floating_joint_inertias_kgm2(robot, posture, 0.0)
    np.testing.assert_array_equal(with_rotors, links_only)
    assert np.all(with_rotors > 0.0)
    assert StabilisedOptions().stance_slip_damping_rate_1_s * 1e-3 < 2.0
