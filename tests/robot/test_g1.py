"""robots/g1: what `robot init` writes for Unitree G1, and its drives' reflected inertia."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from runpattern.robot.description import load_robot_description, package_share_dir
from runpattern.robot.init import init_robot_yaml
from runpattern.robot.model import RobotModel

REPO = Path(__file__).resolve().parents[2]
G1 = REPO / "robots" / "g1" / "robot.yaml"
#: The joint armature [kg·m²] of mjlab's G1 model for each motor (the values its MJCF
#: compiles to), which robots/g1/actuators.yaml's gear_ratio² × rotor inertia must give.
ARMATURE_KGM2 = {
    "7520-14": 0.01017752004,
    "7520-22": 0.025101925,
    "5020": 0.003609725,
    "5020 x2": 0.00721945,
    "4010": 0.00425,
}


def test_the_committed_robot_yaml_is_what_init_writes_plus_the_drives():
    urdf = package_share_dir("example-robot-data") / (
        "robots/g1_description/urdf/g1_29dof_rev_1_0.urdf"
    )
    written = yaml.safe_load(init_robot_yaml(urdf.resolve(), 0.56, G1))
    committed = yaml.safe_load(G1.read_text())
    assert committed.pop("actuators") == "actuators.yaml"
    assert committed.pop("name") == "g1"
    written.pop("name")
    assert committed == written


def test_the_drives_reflect_mjlabs_armature():
    text = (G1.parent / "actuators.yaml").read_text()
    robot = RobotModel(load_robot_description(G1))
    assert robot.actuators is not None
    motors = {
        line.split(":")[0]: line.split("# ")[1]
        for line in text.splitlines()
        if line.endswith(tuple(f"# {m}" for m in ARMATURE_KGM2))
    }
    assert sorted(motors) == sorted(robot.joint_names)  # every joint has a drive
    for joint, armature in zip(robot.joint_names, robot.armature_kgm2, strict=True):
        assert armature == pytest.approx(ARMATURE_KGM2[motors[joint]], rel=1e-5)
