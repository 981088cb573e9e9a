"""Link masses as pinocchio and pybullet load them, checked against both libraries."""

from __future__ import annotations

from pathlib import Path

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
