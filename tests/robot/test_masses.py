"""Link masses as pinocchio and pybullet load them, checked against both libraries."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from runpattern.errors import RobotDescriptionError
from runpattern.robot.masses import PYBULLET_DEFAULT_MASS_KG, check_link_masses
from runpattern.robot.model import RobotModel

#: The biped (tests/robot/conftest.py): pelvis 10 kg + 2 legs × 6 links × 1 kg; imu has none.
BIPED_MASS_KG = 22.0


def test_a_link_without_inertial_is_found_and_listed_for_the_simulator(biped: Path):
    check = check_link_masses(biped.parent / "biped.urdf")
    assert check.massless_links == ("imu",)
    assert not check.massless_root
    assert check.pinocchio_mass_kg == pytest.approx(BIPED_MASS_KG, abs=1e-12)
    assert check.pybullet_default_mass_kg == pytest.approx(BIPED_MASS_KG + 1.0, abs=1e-12)
    assert len(check.findings) == 1 and "imu" in check.findings[0]


def test_the_rules_match_pinocchio_and_pybullet(biped: Path):
    urdf = biped.parent / "biped.urdf"
    check = check_link_masses(urdf)
    assert RobotModel.load(biped).total_mass_kg == pytest.approx(check.pinocchio_mass_kg, abs=1e-12)
    pybullet = pytest.importorskip("pybullet")
    client = pybullet.connect(pybullet.DIRECT)
    try:
        body = pybullet.loadURDF(
            str(urdf), flags=pybullet.URDF_USE_INERTIA_FROM_FILE, physicsClientId=client
        )
        masses = {"pelvis": pybullet.getDynamicsInfo(body, -1, physicsClientId=client)[0]}
        for i in range(pybullet.getNumJoints(body, physicsClientId=client)):
            link = pybullet.getJointInfo(body, i, physicsClientId=client)[12].decode()
            masses[link] = pybullet.getDynamicsInfo(body, i, physicsClientId=client)[0]
        assert masses["imu"] == PYBULLET_DEFAULT_MASS_KG
        for link in check.links:
            assert masses[link.link_name] == pytest.approx(link.pybullet_mass_kg, abs=1e-12)
        # What the backend is asked to do: mass 0 for the listed links, then both agree.
        index = [
            pybullet.getJointInfo(body, i, physicsClientId=client)[12].decode()
            for i in range(pybullet.getNumJoints(body, physicsClientId=client))
        ]
        for name in check.massless_links:
            pybullet.changeDynamics(body, index.index(name), mass=0.0, physicsClientId=client)
        total = sum(
            pybullet.getDynamicsInfo(body, i, physicsClientId=client)[0]
            for i in range(-1, pybullet.getNumJoints(body, physicsClientId=client))
        )
        assert total == pytest.approx(check.pinocchio_mass_kg, abs=1e-9)
    finally:
        pybullet.disconnect(client)


def test_an_all_massless_urdf_is_refused_naming_the_key_and_file(tmp_path: Path):
    urdf = tmp_path / "ghost.urdf"
    urdf.write_text(
        '<robot name="ghost"><link name="a"/><link name="b"/>'
        '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>'
    )
    with pytest.raises(
        RobotDescriptionError, match=r"urdf = '.*ghost\.urdf': every link has zero mass"
    ):
        check_link_masses(urdf, tmp_path / "robot.yaml")


def test_hrp1_has_no_finding():
    repo = Path(__file__).resolve().parents[2]
    check = check_link_masses(repo / "robots" / "hrp1" / "hrp1.urdf")
    assert check.findings == () and check.massless_links == ()
    assert check.pinocchio_mass_kg == pytest.approx(117.0, abs=0.5)


def test_yaml_loads_unchanged_without_the_new_sections(biped: Path):
    data = yaml.safe_load(biped.read_text())
    assert "roles" not in data and "gains" not in data and "sole" not in data
    description = RobotModel.load(biped).description
    assert description.role_overrides == {} and description.sole_override is None


def test_the_backend_loads_a_link_without_inertial_nearly_massless(biped: Path):
    from runpattern.sim.backend import MASSLESS_LINK_MASS_KG, robot_load_spec
    from runpattern.sim.pybullet_backend import PybulletBackend

    robot = RobotModel.load(biped)
    spec = robot_load_spec(robot.description, None)
    assert spec.massless_links == ("imu",)
    backend = PybulletBackend()
    try:
        backend.load_robot(spec)
        # pybullet alone would load 23 kg (imu at 1 kg); the backend gives imu 1 g.
        assert backend.robot_mass_kg == pytest.approx(
            robot.total_mass_kg + MASSLESS_LINK_MASS_KG, abs=1e-9
        )
    finally:
        backend.close()


def _zero_mass_variant(biped: Path) -> Path:
    """The biped under a root link of ``<inertial>`` mass 0, with a mass-0 finger on a hinge.

    As Romeo's URDF: ``base_link`` (mass 0) carries the pelvis on a fixed joint, and
    finger links of mass 0 hang on revolute joints.
    """
    text = (biped.parent / "biped.urdf").read_text()
    zero = (
        '<inertial><origin xyz="0 0 0"/><mass value="0"/>'
        '<inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial>'
    )
    extra = (
        f'<link name="base_link">{zero}</link>'
        '<joint name="waist" type="fixed"><parent link="base_link"/><child link="pelvis"/></joint>'
        f'<link name="finger1">{zero}</link><link name="finger2">{zero}</link>'
        '<joint name="finger_a" type="revolute"><parent link="pelvis"/><child link="finger1"/>'
        '<origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>'
        '<limit lower="0" upper="1" effort="0" velocity="0"/></joint>'
        '<joint name="finger_b" type="revolute"><parent link="finger1"/><child link="finger2"/>'
        '<origin xyz="0.02 0 0"/><axis xyz="0 1 0"/>'
        '<limit lower="0" upper="1" effort="0" velocity="0"/></joint>'
    )
    (biped.parent / "biped.urdf").write_text(text.replace("</robot>", extra + "</robot>"))
    data = yaml.safe_load(biped.read_text())
    data["body_frame"] = "base_link"
    biped.write_text(yaml.safe_dump(data))
    return biped


def test_links_of_inertial_mass_zero_that_cannot_be_held_are_listed(biped: Path):
    check = check_link_masses(_zero_mass_variant(biped).parent / "biped.urdf")
    assert check.massless_root  # a root of mass 0 would be fixed in pybullet
    assert check.massless_links == ("imu", "finger1", "finger2")
    assert check.zero_mass_links == ("base_link", "finger1", "finger2")
    assert check.unheld_joints == ("finger_a", "finger_b")
    assert any("base_link" in finding and "1 g" in finding for finding in check.findings)


def test_zero_mass_links_on_fixed_joints_are_left_alone():
    # HRP1's sole and wrist frames have <inertial> mass 0 on fixed joints: merged, fine.
    repo = Path(__file__).resolve().parents[2]
    check = check_link_masses(repo / "robots" / "hrp1" / "hrp1.urdf")
    assert check.zero_mass_links == () and check.unheld_joints == ()


def test_a_joint_moving_only_mass_zero_links_gets_the_stand_in_inertia(biped: Path):
    from runpattern.robot.masses import MASSLESS_LINK_INERTIA_KGM2, MASSLESS_LINK_MASS_KG

    robot = RobotModel.load(_zero_mass_variant(biped))
    # finger_b: its own 1e-6 kg·m²; finger_a also carries finger2's 1 g at 0.02 m.
    expected = {
        "finger_b": MASSLESS_LINK_INERTIA_KGM2,
        "finger_a": 2 * MASSLESS_LINK_INERTIA_KGM2 + MASSLESS_LINK_MASS_KG * 0.02**2,
    }
    pin = pytest.importorskip("pinocchio")
    q = robot.zero_configuration()
    inertia = pin.crba(robot.model, robot.data, q)
    for name, value in expected.items():
        column = 6 + robot.joint_index(name)
        assert inertia[column, column] == pytest.approx(value, rel=1e-9)
    two_fingers_kg = 2 * MASSLESS_LINK_MASS_KG
    assert robot.total_mass_kg == pytest.approx(BIPED_MASS_KG + two_fingers_kg, abs=1e-12)


def test_the_backend_does_not_fix_a_root_of_mass_zero(biped: Path):
    from runpattern.sim.backend import MASSLESS_LINK_MASS_KG, robot_load_spec
    from runpattern.sim.pybullet_backend import PybulletBackend

    robot = RobotModel.load(_zero_mass_variant(biped))
    backend = PybulletBackend()
    try:
        backend.load_robot(robot_load_spec(robot.description, None))
        # imu, base_link, finger1, finger2 at 1 g each, over the biped's 22 kg.
        assert backend.robot_mass_kg == pytest.approx(
            BIPED_MASS_KG + 4 * MASSLESS_LINK_MASS_KG, abs=1e-9
        )
        # Held 2 m above the ground: a fixed base stays, a free one falls 0.5·g·t².
        start_m = 2.0
        backend.reset((0.0, 0.0, start_m), (0.0, 0.0, 0.0, 1.0), np.zeros(len(robot.joint_names)))
        steps = 100
        for _ in range(steps):
            backend.step()
        drop_m = start_m - backend.base_state().position_in_world[2]
        # Semi-implicit Euler at dt = 1 ms: g·dt²·n(n+1)/2; within 1 mm.
        assert drop_m == pytest.approx(9.81 * 1e-6 * steps * (steps + 1) / 2, abs=1e-3)
    finally:
        backend.close()
