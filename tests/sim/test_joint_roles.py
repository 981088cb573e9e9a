"""Roles of actuated joints: from robot.yaml's kinematic order, else the name sans side."""

from pathlib import Path

from runpattern.robot.description import load_robot_description
from runpattern.sim.joint_roles import joint_roles, role_of_each_joint

ROOT = Path(__file__).resolve().parents[2]


def test_hrp1_roles_follow_the_kinematic_order() -> None:
    description = load_robot_description(ROOT / "robots" / "hrp1" / "robot.yaml")
    names = ["l_hip_pitch", "r_knee", "r_ankle_pitch", "l_shoulder_pitch", "r_gripper"]
    roles = joint_roles(description, names)
    assert roles["l_hip_pitch"] == {"role": "hip_pitch", "side": "left"}
    assert roles["r_knee"] == {"role": "knee", "side": "right"}
    assert roles["r_ankle_pitch"] == {"role": "ankle_pitch", "side": "right"}
    assert roles["l_shoulder_pitch"] == {"role": "shoulder_pitch", "side": "left"}
    assert roles["r_gripper"] == {"role": "gripper", "side": "right"}
    assert list(roles) == names
    assert role_of_each_joint(description, names)["r_knee"] == "knee"


def test_third_party_names_get_roles_from_robot_yaml() -> None:
    description = load_robot_description(ROOT / "robots" / "talos" / "robot.yaml")
    roles = joint_roles(description, ["leg_left_4_joint", "arm_right_1_joint"])
    assert roles["leg_left_4_joint"] == {"role": "knee", "side": "left"}
    assert roles["arm_right_1_joint"] == {"role": "arm_1_joint", "side": "right"}
