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

A URDF whose links all have zero mass is refused: it cannot be simulated.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from runpattern.errors import RobotDescriptionError

__all__ = [
    "PYBULLET_DEFAULT_INERTIA_KGM2",
    "PYBULLET_DEFAULT_MASS_KG",
    "LinkMass",
    "MassCheck",
    "check_link_masses",
]

#: Mass pybullet gives a URDF link without ``<inertial>``, in [kg].
PYBULLET_DEFAULT_MASS_KG = 1.0
#: Principal inertia pybullet gives such a link about each axis, in [kg·m²].
PYBULLET_DEFAULT_INERTIA_KGM2 = 1.0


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
        massless_root: Whether the root link has no ``<inertial>`` (pybullet: 1 kg;
            it must not get 0, a base of mass 0 is fixed in pybullet).
        findings: Warning-level sentences for the user, empty when both agree.
    """

    urdf_path: Path
    links: tuple[LinkMass, ...]
    massless_links: tuple[str, ...]
    massless_root: bool
    findings: tuple[str, ...]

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
    links, massless, massless_root = [], [], False
    for element in root.findall("link"):
        name = str(element.get("name"))
        mass = _mass_of(element, urdf_path)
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
    )
    if check.pinocchio_mass_kg <= 0.0:
        where = f"{source}: " if source is not None else ""
        raise RobotDescriptionError(
            f"{where}urdf = {str(urdf_path)!r}: every link has zero mass (no <inertial> "
            "with a positive <mass>); the robot cannot be simulated"
        )
    findings = []
    if massless or massless_root:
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
    )
