"""Empty frame links dropped from pybullet's copy of a URDF that has too many links.

pybullet cannot read the joint states of a body with
:data:`PYBULLET_MAX_LINKS` links or more: ``getJointState`` and
``getJointStates`` fail for every joint (measured with pybullet 3.2.7 on a
root with 127 and 128 fixed children: 127 reads, 128 fails). Humanoid
descriptions made for other simulators pass that limit with frames that carry
nothing: iCub's model has 213 joints, 175 of them fixed leaves for skin patches,
force/torque and gyro frames, without inertia, collision or visual.

Such a link adds no mass, no contact and no picture, so removing it changes no
physics (pinocchio, which plans the motion, keeps them all; pybullet would have
loaded them near-massless, see ``MASSLESS_LINK_MASS_KG``). Links are removed only
when the limit would be reached, leaves first, never a link the simulator is
asked to find by name (the soles), so that a robot under the limit loads exactly
as written.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Collection
from dataclasses import dataclass

from runpattern.errors import SimulationError

__all__ = ["PYBULLET_MAX_LINKS", "PrunedUrdf", "urdf_within_link_limit"]

PYBULLET_MAX_LINKS = 128
"""Links (non-root) at which pybullet stops reading a body's joint states."""

_PHYSICAL_TAGS = ("inertial", "collision", "visual")
"""A link with any of these carries mass, contact or a picture: it is kept."""


@dataclass(frozen=True)
class PrunedUrdf:
    """A URDF text for pybullet and the links left out of it.

    Attributes:
        text: The URDF to load.
        removed_links: Names of the links (and their fixed parent joints) removed,
            sorted; empty when the URDF was under the limit.
    """

    text: str
    removed_links: tuple[str, ...]


def urdf_within_link_limit(urdf_text: str, keep_links: Collection[str]) -> PrunedUrdf:
    """The URDF with empty fixed leaf links removed, if pybullet could not use it whole.

    Args:
        urdf_text: The URDF, as it would be loaded.
        keep_links: Links that must stay (those looked up by name: the soles).

    Returns:
        The text unchanged when it has fewer than :data:`PYBULLET_MAX_LINKS`
        non-root links; otherwise a copy without empty leaves (repeatedly: a frame
        whose children were all removed becomes a leaf).

    Raises:
        SimulationError: The URDF does not parse, or it still has too many links
            after every empty leaf is gone (names the counts).
    """
    try:
        root = ET.fromstring(urdf_text)
    except ET.ParseError as exc:
        raise SimulationError(f"the URDF does not parse: {exc}") from exc
    joints = root.findall("joint")
    if len(joints) < PYBULLET_MAX_LINKS:
        return PrunedUrdf(urdf_text, ())
    removed = _empty_leaves(root, joints, frozenset(keep_links))
    remaining = len(joints) - len(removed)
    if remaining >= PYBULLET_MAX_LINKS:
        raise SimulationError(
            f"the URDF has {len(joints)} joints and only {len(removed)} empty frame links "
            f"could be left out; pybullet reads joint states of bodies with fewer than "
            f"{PYBULLET_MAX_LINKS} links"
        )
    for element in list(root):
        if _removed_element(element, removed):
            root.remove(element)
    return PrunedUrdf(ET.tostring(root, encoding="unicode"), tuple(sorted(removed)))


def _empty_leaves(
    root: ET.Element, joints: list[ET.Element], keep: frozenset[str]
) -> frozenset[str]:
    """Links reachable only through fixed joints that carry nothing, removed leaf first."""
    links = {link.get("name", ""): link for link in root.findall("link")}
    children: dict[str, list[str]] = {}
    fixed_children: set[str] = set()
    for joint in joints:
        parent, child = _end(joint, "parent"), _end(joint, "child")
        children.setdefault(parent, []).append(child)
        if joint.get("type") == "fixed":
            fixed_children.add(child)
    removed: set[str] = set()
    changed = True
    while changed:
        changed = False
        for name in sorted(fixed_children - removed - keep):
            link = links.get(name)
            if link is None or any(link.find(tag) is not None for tag in _PHYSICAL_TAGS):
                continue
            if all(child in removed for child in children.get(name, ())):
                removed.add(name)
                changed = True
    return frozenset(removed)


def _end(joint: ET.Element, tag: str) -> str:
    """The link name at one end (``parent`` or ``child``) of a joint element."""
    element = joint.find(tag)
    return "" if element is None else element.get("link", "")


def _removed_element(element: ET.Element, removed: frozenset[str]) -> bool:
    """Whether a top-level element is a removed link or the joint to one."""
    if element.tag == "link":
        return element.get("name") in removed
    if element.tag == "joint":
        return _end(element, "child") in removed
    return False
