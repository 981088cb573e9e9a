"""Foot contact parameters reach every link of each foot and no other link."""

from __future__ import annotations

from pathlib import Path

import pytest

from runpattern.robot.actuators import load_actuator_table
from runpattern.robot.description import load_robot_description
from runpattern.sim.backend import SimSettings, robot_load_spec
from runpattern.sim.contact import FootContact
from runpattern.sim.pybullet_backend import PybulletBackend
from runpattern.spec import SpecError, load_spec

ROOT = Path(__file__).resolve().parents[2]
ROBOT_YAML = ROOT / "robots" / "hrp1" / "robot.yaml"
SPINNING_FRICTION_INDEX = 7  # field of pybullet's getDynamicsInfo


def _spinning_friction_by_link(contact: FootContact) -> tuple[dict[str, float], set[str]]:
    """Spinning friction of every robot link after loading, and the foot links' names."""
    description = load_robot_description(ROBOT_YAML)
    table = load_actuator_table(description.actuators_path, description.urdf_names.movable_joints)
    backend = PybulletBackend(SimSettings(foot_contact=contact))
    try:
        backend.load_robot(robot_load_spec(description, table))
        names = {index: name for name, index in backend._link_index_by_name.items()}
        feet = {names[i] for group in backend._foot_groups for i in group}
        values = {
            names[i]: float(
                backend._call("getDynamicsInfo", backend._robot, i)[SPINNING_FRICTION_INDEX]
            )
            for i in names
        }
    finally:
        backend.close()
    return values, feet


def test_spinning_friction_is_set_on_the_feet_only() -> None:
    values, feet = _spinning_friction_by_link(FootContact(spinning_friction_m=0.074))
    # The foot link carries the collision box, the sole frame is welded to it: both.
    assert len(feet) >= 4
    for name, value in values.items():
        expected = 0.074 if name in feet else 0.0
        assert value == pytest.approx(expected, abs=1e-12), name


def test_the_default_leaves_pybullets_contact_alone() -> None:
    values, _ = _spinning_friction_by_link(FootContact())
    assert all(value == 0.0 for value in values.values())


def test_the_spec_key_maps_onto_the_settings_and_is_bounded() -> None:
    path = ROOT / "configs" / "hrp1_run.yaml"
    spec = load_spec(path, ["sim.foot_contact.spinning_friction=0.074"])
    world = spec.sim.to_settings().run.world(9.81)
    assert world.foot_contact == FootContact(spinning_friction_m=0.074)
    assert load_spec(path).sim.to_settings().run.world(9.81).foot_contact == FootContact()
    with pytest.raises(SpecError, match=r"sim\.foot_contact\.spinning_friction"):
        load_spec(path, ["sim.foot_contact.spinning_friction=-0.1"])
