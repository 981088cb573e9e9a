"""Reflected rotor inertia of geared joints: one geared rotor body per joint.

The paper models the servomotors' rotor inertia (Section 3.1). A rotor of
inertia I_rotor turning N times faster than its joint adds to the joint-space
equation of motion the reflected inertia I_r = N² · I_rotor on the joint's
diagonal — the "armature" of pinocchio, MuJoCo and Featherstone's joint model
(its other effect, a coupling of order N·I_rotor to the stator link's rotation,
is 1/N of it, under 1 % for the gear ratios here, and is what every armature
model leaves out).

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
* Rotor links inside the robot: for every geared joint a rotor link on the
  joint's parent link, geared to the joint by ``JOINT_GEAR``. Physical, order-N
  coupling included, but it doubles the robot's degrees of freedom and every
  gear row then propagates its impulse through both ends of the same
  66-DoF tree: HRP1 stood at about 1,000 engine steps/s against 7,000 without
  rotors. Replaced (the formulation before this one).
* pybullet's solver settings: fewer iterations, a residual threshold, the
  MLCP solvers. 10 iterations instead of 50 halved the step time with rotor
  links but changes the contact solution as well; a residual threshold never
  ended the iterations earlier (the contacts keep the residual up); Dantzig's
  MLCP missed the joint torques by up to 130 N·m rms. Rejected.
* One rotor body per joint (this module): a separate fixed-base body with one
  continuous joint whose rotor link has inertia I_rotor about its axis, tied to
  the robot's joint by ``JOINT_GEAR`` (rotor speed = −N × joint speed; the
  backend, :mod:`runpattern.sim.pybullet_backend`, loads them and creates the
  constraints). The gear row acts on the joint coordinate only, so the
  rotor's kinetic energy is ½·I_rotor·(N·q̇)² = ½·I_r·q̇²: exactly the joint-space
  armature, no more, and the robot keeps its own degrees of freedom. HRP1's
  logged torques then match pinocchio's inverse dynamics with
  ``model.armature`` = N²·I_rotor to rounding (tests/sim/test_rotor_inertia.py),
  and the engine steps HRP1 1.75× faster than with rotor links (2,245 against
  1,283 steps/s standing, same process), about as fast as with pybullet's own
  position motors on every joint (2,426; one constraint row each), 3.8× slower
  than without rotors (``benchmarks/bench_sim.py``). A
  constant torque on a single pendulum gives τ / (I_link + N²·I_rotor) to 1e-9.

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
    "check_rotor_joints",
    "gearbox_torque_Nm",
    "geared_rotors",
    "reflected_inertia_kg_m2",
    "rotor_urdf",
    "urdf_with_absolute_meshes",
]

FloatArray = NDArray[np.float64]

ROTOR_MASS_KG = 1e-3
"""Stand-in mass of a rotor link in [kg]: pybullet needs a positive mass; the real
rotor mass is already part of the link masses, and the rotor body, fixed in the
world, is not part of the robot."""

ROTOR_JOINT_NAME = "rotor"
"""Name of the one joint of a rotor body (its pybullet joint index is 0)."""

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


_INERTIA_COMPONENTS = {
    "ixx": (0, 0),
    "ixy": (0, 1),
    "ixz": (0, 2),
    "iyy": (1, 1),
    "iyz": (1, 2),
    "izz": (2, 2),
}


def _inertial(link: ET.Element, mass_kg: float, tensor_kg_m2: FloatArray) -> None:
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz="0 0 0", rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=repr(mass_kg))
    ET.SubElement(
        inertial,
        "inertia",
        {k: repr(float(tensor_kg_m2[ij])) for k, ij in _INERTIA_COMPONENTS.items()},
    )


def rotor_urdf(rotor: GearedRotor) -> str:
    """The URDF of one rotor body: a stator (its fixed base) and the rotor on a z-axis joint.

    The rotor link is a thin disk of inertia I_rotor about z (I_rotor/2 across);
    loaded with a fixed base, the body has the one degree of freedom the gear
    ties to the joint. No collision or visual shape: it touches and shows nothing.
    """
    axis = np.array([0.0, 0.0, 1.0])
    root = ET.Element("robot", name=f"{rotor.joint_name}_rotor")
    stator = ET.SubElement(root, "link", name="stator")
    _inertial(stator, ROTOR_MASS_KG, _disk_inertia(axis, rotor.rotor_inertia_kg_m2))
    disk = ET.SubElement(root, "link", name="disk")
    _inertial(disk, ROTOR_MASS_KG, _disk_inertia(axis, rotor.rotor_inertia_kg_m2))
    joint = ET.SubElement(root, "joint", name=ROTOR_JOINT_NAME, type="continuous")
    ET.SubElement(joint, "parent", link="stator")
    ET.SubElement(joint, "child", link="disk")
    ET.SubElement(joint, "origin", xyz="0 0 0", rpy="0 0 0")
    ET.SubElement(joint, "axis", xyz="0 0 1")
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")


def _parse_urdf(urdf_text: str) -> ET.Element:
    try:
        return ET.fromstring(urdf_text)
    except ET.ParseError as exc:
        raise SimulationError(f"URDF does not parse: {exc}") from exc


def check_rotor_joints(urdf_text: str, rotors: Sequence[GearedRotor]) -> None:
    """Raise unless every rotor's joint is in the URDF and rotates.

    Raises:
        SimulationError: The URDF does not parse, or a rotor's joint is missing or not rotating.
    """
    root = _parse_urdf(urdf_text)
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


#: URI scheme of ROS package paths in URDF mesh file names.
PACKAGE_URI_PREFIX = "package://"


def urdf_with_absolute_meshes(
    urdf_text: str, urdf_dir: Path, package_dirs: Sequence[Path] = ()
) -> str:
    """A copy of a URDF whose mesh file names are absolute (it loads from anywhere).

    Relative names resolve against ``urdf_dir``; ``package://NAME/rest`` becomes the
    first ``DIR/NAME/rest`` that exists among ``package_dirs`` (one found nowhere is
    left for pybullet's own search).

    Args:
        urdf_text: The robot's URDF.
        urdf_dir: Folder of the original URDF.
        package_dirs: Folders searched for ``package://`` mesh URIs.

    Raises:
        SimulationError: The URDF does not parse.
    """
    root = _parse_urdf(urdf_text)
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename", "")
        if filename.startswith(PACKAGE_URI_PREFIX):
            relative = filename[len(PACKAGE_URI_PREFIX) :]
            found = next((d / relative for d in package_dirs if (d / relative).is_file()), None)
            if found is not None:
                mesh.set("filename", str(found.resolve()))
        elif filename and "://" not in filename and not Path(filename).is_absolute():
            mesh.set("filename", str((urdf_dir / filename).resolve()))
    # pybullet misreads names in very long lines: write one element per line.
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")
