"""Empty frame links left out of pybullet's copy of a URDF at pybullet's link limit."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest

from runpattern.errors import SimulationError
from runpattern.sim.urdf_prune import PYBULLET_MAX_LINKS, urdf_within_link_limit

_INERTIAL = (
    '<inertial><mass value="1"/>'
    '<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>'
)


def _urdf(empty_frames: int, massive_links: int = 1) -> str:
    """A root with `massive_links` revolute bodies, a sole frame and empty fixed frames.

    Half the empty frames hang from another empty frame (a chain of two), so that
    pruning must remove leaves first.
    """
    parts = ['<robot name="synthetic">', f'<link name="root">{_INERTIAL}</link>']
    for i in range(massive_links):
        parts += [
            f'<link name="body{i}">{_INERTIAL}</link>',
            f'<joint name="hinge{i}" type="revolute"><parent link="root"/>'
            f'<child link="body{i}"/><axis xyz="0 1 0"/>'
            '<limit lower="-1" upper="1" effort="10" velocity="1"/></joint>',
        ]
    parts += [
        '<link name="sole"/>',
        '<joint name="sole_joint" type="fixed"><parent link="body0"/><child link="sole"/></joint>',
    ]
    for i in range(empty_frames):
        parent = f"frame{i - 1}" if i % 2 else "root"
        parts += [
            f'<link name="frame{i}"/>',
            f'<joint name="frame{i}_joint" type="fixed"><parent link="{parent}"/>'
            f'<child link="frame{i}"/></joint>',
        ]
    parts.append("</robot>")
    return "\n".join(parts)


def test_a_urdf_under_the_limit_is_loaded_as_written() -> None:
    text = _urdf(empty_frames=10)
    pruned = urdf_within_link_limit(text, ("sole",))
    assert pruned.text == text
    assert pruned.removed_links == ()


def test_at_the_limit_every_empty_frame_goes_but_the_named_sole_and_bodies_stay() -> None:
    frames = PYBULLET_MAX_LINKS
    pruned = urdf_within_link_limit(_urdf(empty_frames=frames), ("sole",))
    root = ET.fromstring(pruned.text)
    links = {link.get("name") for link in root.findall("link")}
    assert pruned.removed_links == tuple(sorted(f"frame{i}" for i in range(frames)))
    assert links == {"root", "body0", "sole"}
    assert {joint.get("name") for joint in root.findall("joint")} == {"hinge0", "sole_joint"}


def test_pybullet_reads_the_joint_states_of_the_pruned_copy(tmp_path) -> None:
    p = pytest.importorskip("pybullet")
    client = p.connect(p.DIRECT)
    try:
        whole = tmp_path / "whole.urdf"
        whole.write_text(_urdf(empty_frames=PYBULLET_MAX_LINKS), encoding="utf-8")
        body = p.loadURDF(str(whole), physicsClientId=client)
        # The limit this module exists for: pybullet fails on the whole model...
        with pytest.raises(p.error):
            p.getJointState(body, 0, physicsClientId=client)
        pruned = tmp_path / "pruned.urdf"
        pruned.write_text(
            urdf_within_link_limit(whole.read_text(encoding="utf-8"), ("sole",)).text,
            encoding="utf-8",
        )
        body = p.loadURDF(str(pruned), physicsClientId=client)
        # ...and reads the copy, whose one hinge is at its initial 0 rad.
        assert p.getNumJoints(body, physicsClientId=client) == 2
        assert p.getJointState(body, 0, physicsClientId=client)[0] == 0.0
    finally:
        p.disconnect(client)


def test_too_many_links_that_carry_mass_is_an_error_naming_the_counts() -> None:
    text = _urdf(empty_frames=0, massive_links=PYBULLET_MAX_LINKS)
    with pytest.raises(SimulationError, match=rf"{PYBULLET_MAX_LINKS + 1} joints"):
        urdf_within_link_limit(text, ("sole",))
