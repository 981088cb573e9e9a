"""Per-link masses as pinocchio and pybullet load them, and the links that differ.

A URDF link without ``<inertial>`` is massless to pinocchio but gets a default
1 kg and a 1 kg·m² diagonal inertia in pybullet (``URDF_USE_INERTIA_FROM_FILE``
or not), so the two simulations of one robot weigh differently without a word.
This module reads the URDF's XML (no pybullet, no pinocchio), lists those links,
and says what the simulator backend must do: load them as nearly massless
(``changeDynamics(body, link, mass=1e-3, localInertiaDiagonal=(1e-6,) * 3)`` for
each of :attr:`MassCheck.massless_links`: links of mass and inertia 0 made
JVRC-1's multibody diverge within 10 ms). A massless *root* link is listed
apart (:attr:`MassCheck.massless_root`): pybullet treats a base of mass 0 as
fixed in the world, so it gets the same negligible mass.

A link that *has* an ``<inertial>`` of mass 0 (Romeo's root link and its 48
finger links) is the same problem in another form: pybullet fixes a root of
mass 0 in the world (the robot would hang in the air), and a joint that moves
only links of mass 0 has no inertia to hold (pinocchio: I = 0). Those links are
listed with the massless ones when they are the root or hang on a moving joint
with nothing of mass beyond it (:attr:`MassCheck.zero_mass_links`); links of
mass 0 on fixed joints (HRP1's sole and wrist frames) are merged into their
parent by pinocchio and left as they are. The simulator loads each listed link
with :data:`MASSLESS_LINK_MASS_KG` and :data:`MASSLESS_LINK_INERTIA_KGM2` (so a
root is free and every joint has something to move), and
:func:`stand_in_inertias` gives pinocchio the same for the joints that move them.

A URDF whose links all have zero mass is refused: it cannot be simulated.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from runpattern.errors import RobotDescriptionError

__all__ = [
    "MASSLESS_LINK_INERTIA_KGM2",
    "MASSLESS_LINK_MASS_KG",
    "PYBULLET_DEFAULT_INERTIA_KGM2",
    "PYBULLET_DEFAULT_MASS_KG",
    "LinkMass",
    "MassCheck",
    "check_link_masses",
    "stand_in_inertias",
]

#: Mass pybullet gives a URDF link without ``<inertial>``, in [kg].
PYBULLET_DEFAULT_MASS_KG = 1.0
#: Principal inertia pybullet gives such a link about each axis, in [kg·m²].
PYBULLET_DEFAULT_INERTIA_KGM2 = 1.0

MASSLESS_LINK_MASS_KG = 1e-3
"""Mass in [kg] given to a link without ``<inertial>`` (pinocchio sees 0, pybullet
would load 1 kg): a base of mass 0 is fixed in pybullet, and links of mass 0 made
the multibody diverge; the totals then differ by this much per such link."""

MASSLESS_LINK_INERTIA_KGM2 = 1e-6
"""Principal inertia in [kg·m²] given to such a link about each axis (pybullet: 1)."""

#: URDF joint types that do not move.
_FIXED_JOINT_TYPES = frozenset({"fixed"})


@dataclass(frozen=True)
class LinkMass:
    """One link's mass as each library loads it.

    Attributes:
        link_name: The link.
        has_inertial: Whether the URDF gives it an ``<inertial>``.
        pinocchio_mass_kg: Mass pinocchio sees (0 without ``<inertial>``), in [kg].
        pybullet_mass_kg: Mass pybullet loads (1 kg without ``<inertial>``), in [kg].
    """

    link_name: str
    has_inertial: bool
    pinocchio_mass_kg: float
    pybullet_mass_kg: float


@dataclass(frozen=True)
class MassCheck:
    """The per-link comparison and what the simulator must fix.

    Attributes:
        urdf_path: The URDF read.
        links: Every link, in file order.
        massless_links: Non-root links without ``<inertial>``: load them nearly massless.
        massless_root: Whether the root link has no ``<inertial>`` or one of mass 0
            (pybullet: 1 kg, or fixed in the world; it must not get 0).
        findings: Warning-level sentences for the user, empty when both agree.
        zero_mass_links: The links among ``massless_links`` (and the root, when
            ``massless_root``) that have an ``<inertial>`` of mass 0: the root, or
            links on a moving joint with nothing of mass beyond it.
        unheld_joints: Moving joints with nothing of mass beyond them: pinocchio
            gets :func:`stand_in_inertias` for their links.
    """

    urdf_path: Path
    links: tuple[LinkMass, ...]
    massless_links: tuple[str, ...]
    massless_root: bool
    findings: tuple[str, ...]
    zero_mass_links: tuple[str, ...] = ()
    unheld_joints: tuple[str, ...] = ()

    @property
    def pinocchio_mass_kg(self) -> float:
        """Total mass pinocchio sees, in [kg]."""
        return sum(link.pinocchio_mass_kg for link in self.links)

    @property
    def pybullet_default_mass_kg(self) -> float:
        """Total mass pybullet loads if nothing is fixed, in [kg]."""
        return sum(link.pybullet_mass_kg for link in self.links)


def _mass_of(link: ET.Element, urdf_path: Path) -> float | None:
    inertial = link.find("inertial")
    if inertial is None:
        return None
    mass = inertial.find("mass")
    try:
        return float(mass.get("value", "0")) if mass is not None else 0.0
    except ValueError as exc:
        raise RobotDescriptionError(
            f"{urdf_path}: link {link.get('name')!r}: <mass value> is not a number"
        ) from exc


def check_link_masses(urdf_path: Path, source: Path | None = None) -> MassCheck:
    """Compare each link's mass in pinocchio and pybullet, from the URDF's XML.

    Args:
        urdf_path: The URDF file.
        source: The robot.yaml naming it, for messages.

    Returns:
        The comparison.

    Raises:
        RobotDescriptionError: Not URDF XML, or every link massless (the message
            names robot.yaml's ``urdf`` key and the file).
    """
    try:
        root = ET.parse(urdf_path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise RobotDescriptionError(f"{urdf_path}: not readable URDF XML: {exc}") from exc
    children = {str(c.get("link")) for j in root.findall("joint") for c in j.findall("child")}
    masses = {str(e.get("name")): _mass_of(e, urdf_path) for e in root.findall("link")}
    unheld, zero_mass = _unheld(root, masses, children)
    links, massless, massless_root = [], [], False
    for element in root.findall("link"):
        name = str(element.get("name"))
        mass = masses[name]
        if name in zero_mass:
            if name in children:
                massless.append(name)
            else:
                massless_root = True
        links.append(
            LinkMass(
                link_name=name,
                has_inertial=mass is not None,
                pinocchio_mass_kg=mass or 0.0,
                pybullet_mass_kg=PYBULLET_DEFAULT_MASS_KG if mass is None else mass,
            )
        )
        if mass is None:
            if name in children:
                massless.append(name)
            else:
                massless_root = True
    check = MassCheck(
        urdf_path=urdf_path,
        links=tuple(links),
        massless_links=tuple(massless),
        massless_root=massless_root,
        findings=(),
        zero_mass_links=tuple(sorted(zero_mass)),
        unheld_joints=unheld,
    )
    if check.pinocchio_mass_kg <= 0.0:
        where = f"{source}: " if source is not None else ""
        raise RobotDescriptionError(
            f"{where}urdf = {str(urdf_path)!r}: every link has zero mass (no <inertial> "
            "with a positive <mass>); the robot cannot be simulated"
        )
    findings = []
    without = [name for name in massless if name not in zero_mass]
    root_without = massless_root and not any(name not in children for name in zero_mass)
    if zero_mass:
        findings.append(
            f"{len(zero_mass)} link(s) with an <inertial> of mass 0 that pybullet and "
            "pinocchio cannot hold (a root of mass 0 is fixed in pybullet; a joint moving "
            "only such links has no inertia): the simulator and the model load them with "
            f"{MASSLESS_LINK_MASS_KG * 1e3:g} g each: {_listed(sorted(zero_mass))}"
        )
    if without or root_without:
        massless, massless_root = without, root_without
        count = len(massless) + int(massless_root)
        findings.append(
            f"{count} link(s) without <inertial>: pinocchio sees "
            f"{check.pinocchio_mass_kg:.2f} kg, pybullet would load "
            f"{check.pybullet_default_mass_kg:.2f} kg (1 kg each); the simulator loads "
            f"them as nearly massless (1 g each): {', '.join(massless) or '(none)'}"
            + (
                "; the root link has none either: it gets 1 g too (a base of mass 0 "
                "is fixed in pybullet)"
                if massless_root
                else ""
            )
        )
    return MassCheck(
        urdf_path=check.urdf_path,
        links=check.links,
        massless_links=check.massless_links,
        massless_root=check.massless_root,
        findings=tuple(findings),
        zero_mass_links=check.zero_mass_links,
        unheld_joints=check.unheld_joints,
    )


#: How many link names a finding lists before it says how many more there are.
_LISTED_NAMES = 8


def _listed(names: list[str]) -> str:
    shown = ", ".join(names[:_LISTED_NAMES])
    return shown + (f" and {len(names) - _LISTED_NAMES} more" if len(names) > _LISTED_NAMES else "")


def _unheld(
    root: ET.Element, masses: dict[str, float | None], children: set[str]
) -> tuple[tuple[str, ...], set[str]]:
    """Moving joints with no mass beyond them, and the links of mass 0 to stand in for.

    Returns:
        The joints in file order, and the links with an ``<inertial>`` of mass 0
        that are the root or lie beyond one of those joints.
    """
    below: dict[str, list[tuple[str, str, str]]] = {}
    for joint in root.findall("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None:
            continue
        below.setdefault(str(parent.get("link")), []).append(
            (str(joint.get("name")), str(joint.get("type")), str(child.get("link")))
        )

    def subtree(link: str) -> list[str]:
        found, stack = [], [link]
        while stack:
            current = stack.pop()
            found.append(current)
            stack.extend(child for _, _, child in below.get(current, ()))
        return found

    unheld: list[str] = []
    beyond_unheld: set[str] = set()
    for hinges in below.values():
        for joint_name, kind, child_link in hinges:
            carried = subtree(child_link)
            if kind not in _FIXED_JOINT_TYPES and not any(
                (masses.get(n) or 0.0) > 0.0 for n in carried
            ):
                unheld.append(joint_name)
                beyond_unheld.update(carried)
    roots = {n for n in masses if n not in children}
    zero_mass = {n for n, m in masses.items() if m is not None and m <= 0.0}
    zero_mass &= roots | beyond_unheld
    order = {str(j.get("name")): i for i, j in enumerate(root.findall("joint"))}
    return tuple(sorted(unheld, key=order.__getitem__)), zero_mass


def stand_in_inertias(pin: Any, model: Any, check: MassCheck) -> None:
    """Give pinocchio's joints that move nothing of mass the simulator's stand-in.

    Each of :attr:`MassCheck.unheld_joints` gets a body of
    :data:`MASSLESS_LINK_MASS_KG` with :data:`MASSLESS_LINK_INERTIA_KGM2` about
    each axis at its joint frame, as pybullet loads the link (so the joint has
    an inertia to hold and both simulators weigh the same). A no-op for robots
    whose every moving joint carries mass.

    Args:
        pin: The pinocchio module.
        model: The pinocchio model (changed in place).
        check: The URDF's mass check.
    """
    names = list(model.names)
    for joint_name in check.unheld_joints:
        if joint_name in names:
            model.inertias[names.index(joint_name)] = pin.Inertia(
                MASSLESS_LINK_MASS_KG, np.zeros(3), MASSLESS_LINK_INERTIA_KGM2 * np.eye(3)
            )
