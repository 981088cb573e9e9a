"""Roles of simulated joints: from the kinematics (robot layer), in the simulated order."""

from pathlib import Path

import pytest

from runpattern.errors import SimulationError
from runpattern.robot.model import RobotModel
from runpattern.robot.roles import find_joint_roles
from runpattern.sim.joint_roles import joint_roles, leg_joint_of_role, role_of_each_joint

ROOT = Path(__file__).resolve().parents[2]


def _table(name: str):
    return find_joint_roles(RobotModel.load(ROOT / "robots" / name / "robot.yaml"))


def test_hrp1_roles_follow_the_kinematics_in_the_given_order() -> None:
    table = _table("hrp1")
    names = ["l_hip_pitch", "r_knee", "r_ankle_pitch", "l_shoulder_pitch", "r_gripper"]
    roles = joint_roles(table, names)
    assert roles["l_hip_pitch"] == {"role": "hip_pitch", "side": "left"}
    assert roles["r_knee"] == {"role": "knee", "side": "right"}
    assert roles["r_ankle_pitch"] == {"role": "ankle_pitch", "side": "right"}
    assert roles["l_shoulder_pitch"] == {"role": "shoulder_pitch", "side": "left"}
    assert roles["r_gripper"] == {"role": "gripper", "side": "right"}
    assert list(roles) == names
    assert role_of_each_joint(table, names)["r_knee"] == "knee"


def test_a_pitch_roll_yaw_hip_gets_its_roles_from_the_axes_not_the_order() -> None:
    # JVRC-1 lists its hips pitch, roll, yaw and its ankles roll, pitch: by position
    # the first hip joint would have been the hip yaw.
    table = _table("jvrc1")
    assert role_of_each_joint(table, ["L_HIP_P", "L_HIP_Y", "R_ANKLE_R", "R_ANKLE_P"]) == {
        "L_HIP_P": "hip_pitch",
        "L_HIP_Y": "hip_yaw",
        "R_ANKLE_R": "ankle_roll",
        "R_ANKLE_P": "ankle_pitch",
    }
    assert leg_joint_of_role(table, "left", "hip_roll") == "L_HIP_R"


def test_third_party_arm_joints_get_kinematic_roles() -> None:
    roles = joint_roles(_table("talos"), ["leg_left_4_joint", "arm_right_4_joint"])
    assert roles["leg_left_4_joint"] == {"role": "knee", "side": "left"}
    assert roles["arm_right_4_joint"] == {"role": "elbow", "side": "right"}


def test_a_joint_the_robot_does_not_actuate_is_refused() -> None:
    with pytest.raises(SimulationError, match="tail"):
        joint_roles(_table("hrp1"), ["l_knee", "tail"])
