"""Reflected rotor inertia of geared joints, modelled as explicit geared rotors.

The paper models the servomotors' rotor inertia (Section 3.1). A rotor of
inertia I_rotor turning N times faster than its joint adds to the joint-space
equation of motion the reflected inertia I_r = N² · I_rotor on the joint's
diagonal (plus a coupling of order N·I_rotor to the parent link's rotation).

pybullet has no armature parameter (bullet3 issue 2249, whose maintainer
suggests modelling the rotors explicitly with gear constraints). Options
weighed:

* Adding I_r to the child link's inertia about the joint axis in a copy of
  the URDF: right diagonal, but the extra inertia then turns with the child
  link as a rigid body and couples N times too strongly to every joint above
  it and to the floating base. For a humanoid it inflates the whole-body pitch
  inertia by the sum of the leg joints' I_r and falsifies the trunk's reaction
  to leg swing in flight, which running depends on. Rejected.
* A semi-implicit joint-space term τ_link = τ − I_r·q̈̂ with q̈̂ predicted from
  the previous step: exact for one free joint, but a foot on the ground makes
  the joints' effective inertia unknown to the prediction, the term then lags
  the torque by tens of steps, and a small biped that stands with explicit
  rotors rocked off its feet within a second. Rejected.
* Explicit rotors (this module): a copy of the URDF gets, for every geared
  joint, a rotor link attached to the joint's *parent* link (where the stator
  sits) by a continuous joint on the same axis, with inertia I_rotor about
  that axis; pybullet's ``JOINT_GEAR`` constraint then ties the rotor's speed
  to −N times the joint's (:mod:`runpattern.sim.pybullet_backend` creates the
  constraints). This is the physical system itself: the reflected inertia,
  the order-N coupling and the rotor's gyroscopic terms come out of the
  multibody dynamics, contacts included. A constant torque on a single
  pendulum gives τ / (I_link + N²·I_rotor) to 1e-9
  (tests/sim/test_rotor_inertia.py).

The joint torque is applied at the output joint, so the rotor is driven
through the gear: what is logged as ``tau_<joint>`` is the motor torque
referred to the joint, including what it spends accelerating its own rotor
(N²·I_rotor·q̈); it equals the torque commanded. The gearbox output carries
the rest, τ − N²·I_rotor·q̈ (:func:`gearbox_torque_Nm`, logged as
``tau_gear_<joint>``): at an impact the rotor's deceleration goes through the
gear teeth, and the gearbox torque exceeds the motor's.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

__all__ = [
    "ROTOR_MASS_KG",
    "GearedRotor",
    "gearbox_torque_Nm",
    "geared_rotors",
    "reflected_inertia_kg_m2",
    "urdf_with_rotors",
]

FloatArray = NDArray[np.float64]

ROTOR_MASS_KG = 1e-3
"""Stand-in mass of a rotor link in [kg]: pybullet needs a positive mass; the real
rotor mass is already part of the link masses, so the backend leaves it out of
the robot's mass."""

ROTOR_JOINT_SUFFIX = "__rotor"
"""Suffix of the generated rotor joint's name after the geared joint's name."""

ROTOR_LINK_SUFFIX = "__rotor_link"
"""Suffix of the generated rotor link's name (link and joint names must differ)."""

ROTATING_JOINT_TYPES = ("revolute", "continuous")
"""URDF joint types that can carry a rotor."""


@dataclass(frozen=True)
class GearedRotor:
    """The motor rotor behind one joint.

    Attributes:
        joint_name: The geared joint.
        gear_ratio: Rotor turns per joint turn N (dimensionless, > 0).
        rotor_inertia_kg_m2: Rotor inertia about its axis I_rotor in [kg·m²].
    """

    joint_name: str
    gear_ratio: float
    rotor_inertia_kg_m2: float

    def __post_init__(self) -> None:
        if self.gear_ratio <= 0.0:
            raise SimulationError(
                f"gear ratio of {self.joint_name!r} = {self.gear_ratio!r}: must be positive"
            )
        if self.rotor_inertia_kg_m2 <= 0.0:
            raise SimulationError(
                f"rotor inertia of {self.joint_name!r} = {self.rotor_inertia_kg_m2!r}: "
                "must be positive"
            )

    @property
    def reflected_inertia_kg_m2(self) -> float:
        """I_r = N² · I_rotor in [kg·m²]."""
        return self.gear_ratio**2 * self.rotor_inertia_kg_m2

    @property
    def rotor_joint_name(self) -> str:
        """Name of the generated rotor joint."""
        return self.joint_name + ROTOR_JOINT_SUFFIX

    @property
    def rotor_link_name(self) -> str:
        """Name of the generated rotor link."""
        return self.joint_name + ROTOR_LINK_SUFFIX


def geared_rotors(
    joint_names: Sequence[str],
    gear_ratio_by_joint: Mapping[str, float],
    rotor_inertia_kg_m2_by_joint: Mapping[str, float],
) -> tuple[GearedRotor, ...]:
    """Rotors of the joints that have a gear ratio (e.g. from ``actuators.yaml``).

    Raises:
        SimulationError: A joint has a gear ratio but no rotor inertia, or a bad value.
    """
    rotors = []
    for name in joint_names:
        if name not in gear_ratio_by_joint:
            continue
        if name not in rotor_inertia_kg_m2_by_joint:
            raise SimulationError(f"joint {name!r} has a gear ratio but no rotor inertia")
        rotors.append(
            GearedRotor(
                name,
                float(gear_ratio_by_joint[name]),
                float(rotor_inertia_kg_m2_by_joint[name]),
            )
        )
    return tuple(rotors)


def reflected_inertia_kg_m2(
    joint_names: Sequence[str], rotors: Sequence[GearedRotor]
) -> FloatArray:
    """Reflected inertia N² · I_rotor per joint, (n,) in [kg·m²]; 0 for joints without rotor."""
    by_joint = {rotor.joint_name: rotor.reflected_inertia_kg_m2 for rotor in rotors}
    return np.array([by_joint.get(name, 0.0) for name in joint_names])


def gearbox_torque_Nm(
    motor_torque_Nm: FloatArray,
    reflected_inertia_kg_m2: FloatArray,
    dq_rad_s: FloatArray,
    dq_next_rad_s: FloatArray,
    dt_s: float,
) -> FloatArray:
    """Torque the gearbox output carries over one step, (n,) in [N·m].

    τ_gear = τ − N²·I_rotor·q̈ with q̈ = (q̇ₖ₊₁ − q̇ₖ)/Δt, the joint's
    acceleration over the step the motor torque τ (referred to the joint) was
    held: the motor torque less what accelerates its own rotor. The
    engine's velocity step is q̇ₖ₊₁ = q̇ₖ + q̈·Δt (semi-implicit Euler, constraint
    impulses included), so this difference is the step's acceleration, not an
    estimate of it. A joint stop acts on the output side, in parallel with the
    gearbox: it is not part of τ_gear (docs/controller.md, "Gearbox torque").
    """
    return motor_torque_Nm - reflected_inertia_kg_m2 * (dq_next_rad_s - dq_rad_s) / dt_s


def _disk_inertia(axis: FloatArray, inertia_kg_m2: float) -> FloatArray:
    """Inertia tensor of a thin disk: I about the unit axis a, I/2 across: (I/2)(1 + a aᵀ)."""
    return 0.5 * inertia_kg_m2 * (np.eye(3) + np.outer(axis, axis))


def _rotor_elements(joint: ET.Element, rotor: GearedRotor) -> tuple[ET.Element, ET.Element]:
    """The rotor link and its joint, copying the geared joint's parent, origin and axis."""
    axis_element = joint.find("axis")
    axis_text = "1 0 0" if axis_element is None else axis_element.get("xyz", "1 0 0")
    axis = np.array([float(v) for v in axis_text.split()])
    axis = axis / np.linalg.norm(axis)
    tensor = _disk_inertia(axis, rotor.rotor_inertia_kg_m2)
    link = ET.Element("link", name=rotor.rotor_link_name)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz="0 0 0", rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=repr(ROTOR_MASS_KG))
    components = {
        "ixx": (0, 0),
        "ixy": (0, 1),
        "ixz": (0, 2),
        "iyy": (1, 1),
        "iyz": (1, 2),
        "izz": (2, 2),
    }
    ET.SubElement(inertial, "inertia", {k: repr(float(tensor[ij])) for k, ij in components.items()})
    rotor_joint = ET.Element("joint", name=rotor.rotor_joint_name, type="continuous")
    parent = joint.find("parent")
    if parent is None:
        raise SimulationError(f"joint {rotor.joint_name!r} has no parent link")
    ET.SubElement(rotor_joint, "parent", link=parent.get("link", ""))
    ET.SubElement(rotor_joint, "child", link=rotor.rotor_link_name)
    origin = joint.find("origin")
    ET.SubElement(
        rotor_joint,
        "origin",
        xyz="0 0 0" if origin is None else origin.get("xyz", "0 0 0"),
        rpy="0 0 0" if origin is None else origin.get("rpy", "0 0 0"),
    )
    ET.SubElement(rotor_joint, "axis", xyz=" ".join(repr(float(v)) for v in axis))
    return link, rotor_joint


#: URI scheme of ROS package paths in URDF mesh file names.
PACKAGE_URI_PREFIX = "package://"


def _absolute_mesh_paths(
    root: ET.Element, mesh_dir: Path, package_dirs: Sequence[Path] = ()
) -> None:
    """Make relative and ``package://`` mesh file names absolute, so the copy loads from anywhere.

    ``package://NAME/rest`` becomes the first ``DIR/NAME/rest`` that exists among
    ``package_dirs``; one found nowhere is left for pybullet's own search.
    """
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename", "")
        if filename.startswith(PACKAGE_URI_PREFIX):
            relative = filename[len(PACKAGE_URI_PREFIX) :]
            found = next((d / relative for d in package_dirs if (d / relative).is_file()), None)
            if found is not None:
                mesh.set("filename", str(found.resolve()))
        elif filename and "://" not in filename and not Path(filename).is_absolute():
            mesh.set("filename", str((mesh_dir / filename).resolve()))


def urdf_with_rotors(
    urdf_text: str,
    rotors: Sequence[GearedRotor],
    urdf_dir: Path,
    package_dirs: Sequence[Path] = (),
) -> str:
    """A copy of a URDF with one rotor link and joint per geared joint.

    Args:
        urdf_text: The robot's URDF.
        rotors: Rotors to add.
        urdf_dir: Folder of the original URDF (relative mesh paths are made absolute).
        package_dirs: Folders searched for ``package://`` mesh URIs (made absolute too).

    Raises:
        SimulationError: The URDF does not parse, or a rotor's joint is missing or not rotating.
    """
    try:
        root = ET.fromstring(urdf_text)
    except ET.ParseError as exc:
        raise SimulationError(f"URDF does not parse: {exc}") from exc
    joints = {joint.get("name", ""): joint for joint in root.findall("joint")}
    for rotor in rotors:
        joint = joints.get(rotor.joint_name)
        if joint is None:
            raise SimulationError(
                f"rotor joint {rotor.joint_name!r} is not in the URDF; valid: {sorted(joints)}"
            )
        if joint.get("type") not in ROTATING_JOINT_TYPES:
            raise SimulationError(
                f"joint {rotor.joint_name!r} is {joint.get('type')!r}; "
                f"a rotor needs one of {ROTATING_JOINT_TYPES}"
            )
        root.extend(_rotor_elements(joint, rotor))
    _absolute_mesh_paths(root, urdf_dir, package_dirs)
    # pybullet misreads names in very long lines: write one element per line.
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")
