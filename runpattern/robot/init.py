"""``runpattern robot init``: a first ``robot.yaml`` from a URDF's kinematic tree.

What :func:`init_robot_yaml` reads from the URDF (zero pose, base upright):

* **body frame**: the root link;
* **legs**: the chain from the root to the joint moving the lowest link, and the
  chain to the lowest link whose chain shares no joint with the first; the one
  whose joints lie at larger y is the left leg;
* **soles**: a ``{parent, offset_m}`` frame on each foot link (the child link of
  the leg's last joint) at the centre of its support rectangle, on the sole
  plane (:mod:`.sole`);
* **arms**: on each side, the deepest chain of joints lying more than
  :data:`ARM_MIN_LATERAL_M` to that side (leg joints excluded), cut after the first
  joint where it branches (fingers); its last link is the wrist frame, and the
  shoulder-pitch and elbow joints found by :mod:`.roles` swing it (eq. 24);
* **stance** for the given l0 (default :data:`DEFAULT_LEG_LENGTH_FRACTION` of the
  longest reachable l): foot spacing of the zero pose, knee bend and CoM offset
  from :func:`~runpattern.robot.stance.stance_at`.

The result is a starting point for the user to read and edit; ``robot check``
shows what runpattern makes of it.
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from runpattern.errors import RobotDescriptionError

from .description import (
    SIDES,
    package_share_dir,
    python_package_dir,
    read_urdf_names,
    robot_description_from_mapping,
)
from .model import RobotModel, import_pinocchio
from .roles import arm_roles_from_geometry, axis_kind, find_joint_roles
from .sole import sole_rectangle
from .stance import leg_geometry, stance_at

__all__ = [
    "ARM_HANG_TOLERANCE_RAD",
    "ARM_MIN_LATERAL_M",
    "DEFAULT_LEG_LENGTH_FRACTION",
    "init_robot_yaml",
    "package_dirs_for",
    "urdf_entry_for",
]

#: Default l0 as a fraction of the longest reachable l (HRP1: 0.521 of 0.72 m).
DEFAULT_LEG_LENGTH_FRACTION = 0.75
#: Smallest lateral distance of an arm joint from the sagittal plane, in [m].
ARM_MIN_LATERAL_M = 0.05
#: An arm whose upper arm (shoulder to elbow, or to the wrist without an elbow) is
#: farther than this from hanging straight down (about the shoulder-pitch axis) in the
#: zero pose is given a nominal shoulder pitch that hangs it, in [rad] (Romeo's arms
#: point forward at zero: 1.64 rad).
ARM_HANG_TOLERANCE_RAD = 0.35
#: How many folders above the URDF's are searched for ``package://`` packages.
_PACKAGE_SEARCH_DEPTH = 4
#: Links whose origins differ in height by less than this count as level, in [m].
_SAME_HEIGHT_M = 1e-6
_PACKAGE_URI = re.compile(r"package://([^/\"']+)/")


def package_dirs_for(urdf_path: Path) -> list[Path]:
    """Folders above the URDF holding the packages its ``package://`` URIs name."""
    text = urdf_path.read_text(encoding="utf-8", errors="replace")
    packages = sorted(set(_PACKAGE_URI.findall(text)))
    found: list[Path] = []
    for folder in [*list(urdf_path.parent.parents)[:_PACKAGE_SEARCH_DEPTH], urdf_path.parent]:
        if any((folder / package).is_dir() for package in packages) and folder not in found:
            found.append(folder)
    return found


def urdf_entry_for(urdf_path: Path) -> tuple[dict[str, str], Path] | None:
    """The URDF as a path inside an installed package, if it lies in one.

    A URDF under ``share/<distribution>/`` of an installed distribution (cmeel data
    packages such as example-robot-data) becomes ``{package_share, path}``; one
    inside an installed Python package becomes ``{python_package, path}``. Either
    form keeps the ``robot.yaml`` valid wherever the environment lives (a path
    into a virtual environment does not survive another checkout).

    Args:
        urdf_path: The URDF file, resolved.

    Returns:
        The ``urdf:`` entry and the package folder it adds to the package folders
        (so ``package_dirs`` need not repeat it), or None outside any package.
    """
    folders = list(urdf_path.parents)
    for folder in folders:
        if folder.parent.name == "share":
            try:
                share = package_share_dir(folder.name)
            except RobotDescriptionError:
                continue
            if share.resolve() == folder:
                entry = {"package_share": folder.name, "path": _posix(urdf_path, folder)}
                return entry, folder.parent
    for folder in reversed(folders):
        if not folder.name.isidentifier() or not (folder / "__init__.py").is_file():
            continue
        try:
            package = python_package_dir(folder.name)
        except RobotDescriptionError:
            continue
        if package == folder:
            return {"python_package": folder.name, "path": _posix(urdf_path, folder)}, folder.parent
    return None


def _posix(path: Path, folder: Path) -> str:
    return path.relative_to(folder).as_posix()


def _child_links(urdf_path: Path) -> dict[str, str]:
    root = ET.parse(urdf_path).getroot()
    children = {}
    for joint in root.findall("joint"):
        child = joint.find("child")
        if child is not None:
            children[str(joint.get("name"))] = str(child.get("link"))
    return children


def _leg_ends(model: Any, data: Any) -> tuple[int, int]:
    """The joints moving the lowest link, and the lowest link on a disjoint chain."""
    bodies = [
        (float(data.oMf[i].translation[2]), int(f.parentJoint))
        for i, f in enumerate(model.frames)
        if f.type.name == "BODY" and int(f.parentJoint) >= 2
    ]
    if not bodies:
        raise RobotDescriptionError("urdf: no movable link below the root: no legs to find")
    # Lowest first; among links at one height (an ankle cross and its foot) the deepest joint.
    bodies.sort(key=lambda b: (round(b[0] / _SAME_HEIGHT_M), -len(model.supports[b[1]])))
    first = bodies[0][1]
    first_chain = {int(j) for j in model.supports[first]} - {0, 1}
    for _, joint in bodies[1:]:
        chain = {int(j) for j in model.supports[joint]} - {0, 1}
        if not chain & first_chain:
            return first, joint
    raise RobotDescriptionError("urdf: found one leg only (no second chain to a low link)")


def _chain(model: Any, end: int) -> list[int]:
    return [int(j) for j in model.supports[end]][2:]


def _children(model: Any, joint: int) -> list[int]:
    return [k for k in range(2, model.njoints) if int(model.parents[k]) == joint]


def _arm(model: Any, data: Any, sign: float, leg_joints: set[int]) -> list[int] | None:
    candidates = [
        j
        for j in range(2, model.njoints)
        if j not in leg_joints and sign * float(data.oMi[j].translation[1]) > ARM_MIN_LATERAL_M
    ]
    if not candidates:
        return None
    deepest = max(candidates, key=lambda j: len(model.supports[j]))
    chain = [j for j in _chain(model, deepest) if j in candidates]
    for i, joint in enumerate(chain):
        if len(_children(model, joint)) >= 2:
            return chain[: i + 1]
    return chain


def init_robot_yaml(
    urdf_path: Path | str,
    leg_length_m: float | None = None,
    out_path: Path | str | None = None,
) -> str:
    """A first ``robot.yaml`` for a URDF (module docstring), as YAML text.

    Args:
        urdf_path: The URDF file.
        leg_length_m: l0 for the nominal stance, in [m]; None for
            :data:`DEFAULT_LEG_LENGTH_FRACTION` of the longest reachable l.
        out_path: Where the YAML will be written: paths in it are made relative
            to its folder (absolute if None).

    Returns:
        The YAML document.

    Raises:
        RobotDescriptionError: The URDF has no two legs, or l0 is out of reach.
    """
    urdf = Path(urdf_path).resolve()
    if not urdf.is_file():
        raise RobotDescriptionError(f"urdf: file not found: {urdf}")
    names = read_urdf_names(urdf)
    base = Path(out_path).resolve().parent if out_path is not None else None
    package_dirs = package_dirs_for(urdf)
    pin = import_pinocchio()
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    data = model.createData()
    q = pin.neutral(model)
    q = np.clip(q, model.lowerPositionLimit, model.upperPositionLimit)
    q[:7] = [0, 0, 0, 0, 0, 0, 1]
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    ends = _leg_ends(model, data)
    chains = [_chain(model, end) for end in ends]
    lateral = [float(np.mean([data.oMi[j].translation[1] for j in c])) for c in chains]
    if lateral[1] > lateral[0]:
        chains.reverse()
    children = _child_links(urdf)
    legs = {
        side: {
            "joints": [str(model.names[j]) for j in chain],
            "foot": children[model.names[chain[-1]]],
        }
        for side, chain in zip(SIDES, chains, strict=True)
    }
    leg_joints = {j for c in chains for j in c}
    arms: dict[str, list[int]] = {}
    for side, sign in zip(SIDES, (1.0, -1.0), strict=True):
        arm = _arm(model, data, sign, leg_joints)
        if arm:
            arms[side] = arm
    raw: dict[str, Any] = {
        "name": str(ET.parse(urdf).getroot().get("name") or urdf.stem),
        "urdf": str(urdf),
        "package_dirs": [str(d) for d in package_dirs],
        "body_frame": names.root_link,
        "legs": {
            side: {"joints": legs[side]["joints"], "sole_frame": legs[side]["foot"]}
            for side in SIDES
        },
        "stance": {"foot_spacing_m": 0.2, "knee_bend_rad": 0.0},
        "pendulum": {"height_offset_m": 0.0},
    }
    provisional = robot_description_from_mapping(raw, urdf.parent / "robot.yaml")
    robot = RobotModel(provisional)
    soles = {}
    for side in SIDES:
        rectangle = sole_rectangle(robot, side)
        cx, cy = rectangle.centre_in_sole_m
        soles[side] = {
            "parent": legs[side]["foot"],
            "offset_m": [_round(cx), _round(cy), _round(rectangle.height_m)],
            "name": f"{side}_sole",
        }
        raw["legs"][side]["sole_frame"] = soles[side]
    if len(arms) == 2:
        raw["arms"] = {side: _arm_entry(model, data, arms[side], children) for side in SIDES}
    described = robot_description_from_mapping(raw, urdf.parent / "robot.yaml")
    robot = RobotModel(described)
    roles = find_joint_roles(robot)
    q_zero = robot.zero_configuration()
    spacing = abs(
        float(
            robot.frame_pose(q_zero, "left_sole").position_in_world[1]
            - robot.frame_pose(q_zero, "right_sole").position_in_world[1]
        )
    )
    if leg_length_m is None:
        longest = min(leg_geometry(robot, roles, s).leg_length_max_m for s in SIDES)
        leg_length_m = round(DEFAULT_LEG_LENGTH_FRACTION * longest, 3)
    stance = stance_at(robot, roles, leg_length_m)
    raw["stance"] = {"foot_spacing_m": _round(spacing), "knee_bend_rad": stance.knee_bend_rad}
    raw["pendulum"] = {"height_offset_m": stance.height_offset_m}
    packaged = urdf_entry_for(urdf)
    if packaged is None:
        raw["urdf"] = _path_text(urdf, base)
    else:
        raw["urdf"], added = packaged
        package_dirs = [d for d in package_dirs if d != added]
    raw["package_dirs"] = [_path_text(d, base) for d in package_dirs]
    header = (
        f"# First robot.yaml for {urdf.name}, written by `runpattern robot init`: read and edit.\n"
        f"# Nominal stance for l0 = {leg_length_m:g} m: CoM {stance.com_height_m:.4f} m above "
        f"the soles.\n# A URDF carries no rotor inertia: if the drives are known, add "
        f"`actuators: actuators.yaml`\n# (docs/robots.md); without it the gains are derived "
        f"on the links alone.\n# Check it with `runpattern robot check`.\n"
    )
    return header + yaml.safe_dump(raw, sort_keys=False, default_flow_style=None, width=100)


def _arm_entry(model: Any, data: Any, chain: list[int], children: dict[str, str]) -> dict[str, Any]:
    joints = [str(model.names[j]) for j in chain]
    wrist = children[joints[-1]]
    wrist_position = np.asarray(data.oMi[chain[-1]].translation, dtype=float)
    axes, origins = [], []
    for j in chain:
        placement = data.oMi[j]
        axis = np.asarray(placement.rotation, dtype=float) @ _local_axis(model, j)
        axes.append(axis)
        origins.append(np.asarray(placement.translation, dtype=float))
    roles = arm_roles_from_geometry(
        joints, np.array(axes), np.array(origins), wrist_position, [True] * len(joints)
    )
    swing = [joints[roles.index(r)] for r in ("shoulder_pitch", "elbow") if r in roles]
    entry: dict[str, Any] = {
        "joints": joints,
        "swing_joints": swing or joints[:1],
        "wrist_frame": wrist,
    }
    # The first swing joint (the shoulder pitch, or the arm's first joint when no elbow
    # is found) hangs the arm if it turns about the body's y.
    i = joints.index(entry["swing_joints"][0])
    if axis_kind(axes[i]) == "pitch":
        # The upper arm: shoulder to elbow (to the wrist when no elbow is found).
        end = origins[roles.index("elbow")] if "elbow" in roles else wrist_position
        angle = _hanging_angle_rad(axes[i], end - origins[i])
        if abs(angle) > ARM_HANG_TOLERANCE_RAD:
            q_index = model.joints[chain[i]].idx_q
            lower = float(model.lowerPositionLimit[q_index])
            upper = float(model.upperPositionLimit[q_index])
            entry["nominal_rad"] = {joints[i]: _round(float(np.clip(angle, lower, upper)))}
    return entry


def _hanging_angle_rad(axis: np.ndarray, shoulder_to_wrist_m: np.ndarray) -> float:
    """The turn about ``axis`` that brings the shoulder-to-wrist line straight down, in [rad].

    Both the line and the downward direction are projected on the plane normal to
    the axis; the angle is signed by the right-hand rule about the axis.
    """
    unit = axis / np.linalg.norm(axis)
    line = shoulder_to_wrist_m - unit * float(unit @ shoulder_to_wrist_m)
    down = np.array([0.0, 0.0, -1.0])
    down = down - unit * float(unit @ down)
    if np.linalg.norm(line) < _SAME_HEIGHT_M or np.linalg.norm(down) < _SAME_HEIGHT_M:
        return 0.0
    return float(math.atan2(float(unit @ np.cross(line, down)), float(line @ down)))


def _local_axis(model: Any, joint: int) -> np.ndarray:
    """A revolute or prismatic joint's axis in its own frame, from its motion subspace."""
    pin = import_pinocchio()
    data = model.createData()
    q = pin.neutral(model)
    pin.forwardKinematics(model, data, q)
    pin.computeJointJacobians(model, data, q)
    column = np.asarray(pin.getJointJacobian(model, data, joint, pin.LOCAL), dtype=float)[
        :, model.joints[joint].idx_v
    ]
    direction = (
        column[3:] if np.linalg.norm(column[3:]) > np.linalg.norm(column[:3]) else column[:3]
    )
    return np.asarray(direction / np.linalg.norm(direction), dtype=float)


def _round(value: float) -> float:
    """Round a length to 1 µm, so the YAML stays readable."""
    rounded = round(float(value), 6)
    return 0.0 if math.copysign(1.0, rounded) < 0 and rounded == 0.0 else rounded


def _path_text(path: Path, base: Path | None) -> str:
    return str(path) if base is None else os.path.relpath(path, base)
