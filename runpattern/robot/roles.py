"""Joint roles (hip yaw, knee, shoulder pitch, ...) found from the kinematics.

A role names what a joint does, whatever the URDF calls it or where the chain
puts it. Each limb joint's role comes from its axis in the body frame in the
zero pose (every joint at 0, or at the limit nearest 0), and from its position
along the limb:

* the axis's largest component in the body frame says the kind, when the axis
  lies within :data:`AXIS_TOLERANCE_RAD` of that body axis: z → yaw, x → roll,
  y → pitch (the sign does not matter);
* the **knee** is the leg's pitch joint farthest from both ends of the leg,
  measured along the line from the first leg joint to the sole, and it must lie
  at least :data:`MIDDLE_FRACTION` of the leg's length from either end; the
  joints before it in the chain form the hip group (``hip_yaw``, ``hip_roll``,
  ``hip_pitch``), the joints after it the ankle group (``ankle_pitch``,
  ``ankle_roll``). The hip order does not matter: HRP1 and TALOS are
  yaw–roll–pitch, JVRC-1 and iCub pitch–roll–yaw.
* an arm is read the same way: the **elbow** is the arm's pitch joint farthest
  from the shoulder (its first joint) and the wrist frame, the joints before it
  are ``shoulder_<kind>``, the joints after it that move the wrist frame
  ``wrist_<kind>``. An arm joint that fits no such role (a second yaw in the
  wrist group, a finger) takes its name without the side token
  (``l_gripper`` → ``gripper``), as does every joint outside the limbs.

``robot.yaml`` may give any joint's role (``roles: {joint: role}``); the given
roles win, and the rest of the limb is still read from the kinematics. A leg
joint whose role cannot be found (an axis far from every body axis, a second
joint of one role, a yaw below the knee, no knee) raises
:class:`~runpattern.errors.RobotDescriptionError` naming the joint and the axis
found.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import RobotDescriptionError

if TYPE_CHECKING:
    from .model import RobotModel

__all__ = [
    "ALL_ROLES",
    "ARM_ROLES",
    "AXIS_TOLERANCE_RAD",
    "LEG_ROLES",
    "MIDDLE_FRACTION",
    "JointRole",
    "RoleTable",
    "arm_roles_from_geometry",
    "axis_kind",
    "find_joint_roles",
    "leg_roles_from_geometry",
    "role_from_name",
]

FloatArray = NDArray[np.float64]

#: Leg roles, hip to ankle in the HRP order.
LEG_ROLES: tuple[str, ...] = (
    "hip_yaw",
    "hip_roll",
    "hip_pitch",
    "knee",
    "ankle_pitch",
    "ankle_roll",
)
#: Arm roles found from the kinematics.
ARM_ROLES: tuple[str, ...] = (
    "shoulder_pitch",
    "shoulder_roll",
    "shoulder_yaw",
    "elbow",
    "wrist_yaw",
    "wrist_pitch",
    "wrist_roll",
)
#: Every role the kinematics can find (and ``robot.yaml``'s ``roles:`` may give).
ALL_ROLES: tuple[str, ...] = LEG_ROLES + ARM_ROLES
#: Largest angle between a joint axis and the body axis that names its kind, in [rad] (30°).
AXIS_TOLERANCE_RAD = math.radians(30.0)
#: Smallest distance of the knee (elbow) from either end of its limb, as a
#: fraction of the limb's length (dimensionless).
MIDDLE_FRACTION = 0.2

#: Body axis index → kind of a joint turning about it.
_KIND_OF_AXIS = ("roll", "pitch", "yaw")
#: A side token at the start (``l_``, ``LEFT_``) or inside (``_left``) a joint name.
_SIDE_TOKEN = re.compile(r"(^(l|r|left|right)_)|(_(left|right)(?=_|$))", re.IGNORECASE)
#: A CamelCase side prefix: one capital L or R before a capitalised word (Romeo's
#: ``LShoulderPitch``, NAO's ``RHipYaw``; not ``LIDAR``).
_CAMEL_SIDE_TOKEN = re.compile(r"^(?P<side>[LR])(?=[A-Z][a-z])")


@dataclass(frozen=True)
class JointRole:
    """The role of one actuated joint.

    Attributes:
        joint_name: The joint.
        role: Its role, e.g. ``hip_pitch`` (see :data:`ALL_ROLES`), or its name
            without the side token for a joint outside the limb roles.
        side: ``left``, ``right`` or ``center``.
        source: How the role was found: ``kinematics`` (axis and position),
            ``robot.yaml`` (the ``roles:`` override) or ``name``.
        axis_in_body: Unit joint axis in the body frame in the zero pose, (3,).
    """

    joint_name: str
    role: str
    side: str
    source: str
    axis_in_body: tuple[float, float, float]


@dataclass(frozen=True)
class RoleTable:
    """The roles of every actuated joint, in the robot's joint order.

    Attributes:
        roles: One entry per actuated joint.
    """

    roles: tuple[JointRole, ...]

    def __getitem__(self, joint_name: str) -> JointRole:
        """The role entry of ``joint_name``."""
        for entry in self.roles:
            if entry.joint_name == joint_name:
                return entry
        raise RobotDescriptionError(f"joint {joint_name!r} has no role (not an actuated joint)")

    def role_of(self, joint_name: str) -> str:
        """The role of ``joint_name``, e.g. ``knee``."""
        return self[joint_name].role

    def joint_of(self, side: str, role: str) -> str:
        """The joint of one side playing ``role``; RobotDescriptionError if none does."""
        for entry in self.roles:
            if entry.side == side and entry.role == role:
                return entry.joint_name
        raise RobotDescriptionError(f"no {side} joint has the role {role!r}")

    def as_dict(self) -> dict[str, dict[str, str]]:
        """``{joint: {"role": ..., "side": ...}}``, the shape ``summary.json`` stores."""
        return {e.joint_name: {"role": e.role, "side": e.side} for e in self.roles}


def role_from_name(joint_name: str) -> str:
    """A joint's name without its side token, lower case (``L_WRIST_Y`` → ``wrist_y``)."""
    stripped = _CAMEL_SIDE_TOKEN.sub("", _SIDE_TOKEN.sub("", joint_name))
    return stripped.strip("_").lower() or joint_name.lower()


def axis_kind(axis_in_body: Sequence[float] | FloatArray) -> str | None:
    """``yaw``, ``roll`` or ``pitch`` for an axis near z, x or y; None if near none.

    Args:
        axis_in_body: Joint axis in the body frame (any length but 0), (3,).

    Returns:
        The kind, or None when the axis is more than :data:`AXIS_TOLERANCE_RAD`
        from every body axis.
    """
    axis = np.asarray(axis_in_body, dtype=float)
    axis = axis / np.linalg.norm(axis)
    largest = int(np.argmax(np.abs(axis)))
    if abs(axis[largest]) < math.cos(AXIS_TOLERANCE_RAD):
        return None
    return _KIND_OF_AXIS[largest]


def _fraction_along(points: FloatArray, start: FloatArray, end: FloatArray) -> FloatArray:
    """Position of each point projected on the segment start → end, 0 at start, 1 at end."""
    direction = end - start
    return np.asarray(((points - start) @ direction) / float(direction @ direction), dtype=float)


def _format_axis(axis: FloatArray) -> str:
    return "(" + ", ".join(f"{c:.3f}" for c in axis) + ")"


def _middle_pitch_joint(
    kinds: Sequence[str | None], fractions: FloatArray, candidates: Sequence[int]
) -> int | None:
    """The pitch joint among ``candidates`` farthest from both ends, if far enough."""
    pitch = [i for i in candidates if kinds[i] == "pitch"]
    if not pitch:
        return None
    best = max(pitch, key=lambda i: min(fractions[i], 1.0 - fractions[i]))
    if min(fractions[best], 1.0 - fractions[best]) < MIDDLE_FRACTION:
        return None
    return best


def leg_roles_from_geometry(
    joint_names: Sequence[str],
    axes_in_body: FloatArray,
    origins_in_body: FloatArray,
    sole_position_in_body: FloatArray,
    overrides: Mapping[str, str] | None = None,
    limb: str = "leg",
) -> tuple[str, ...]:
    """Roles of a leg's joints from their axes and positions (see the module docstring).

    Args:
        joint_names: Leg joints from hip to ankle, in chain order.
        axes_in_body: Their unit axes in the body frame, (n, 3).
        origins_in_body: Their joint-frame origins in the body frame, (n, 3) in [m].
        sole_position_in_body: The sole frame's origin, (3,) in [m].
        overrides: Joint → role given in ``robot.yaml``; they win.
        limb: Limb name for errors, e.g. ``left_leg``.

    Returns:
        One role per joint, in chain order.

    Raises:
        RobotDescriptionError: No knee, an axis near no body axis, a role found
            twice, or an ankle yaw; the message names the joint and its axis.
    """
    overrides = overrides or {}
    axes = np.asarray(axes_in_body, dtype=float)
    kinds = [axis_kind(axis) for axis in axes]
    fractions = _fraction_along(
        np.asarray(origins_in_body, dtype=float),
        np.asarray(origins_in_body[0], dtype=float),
        np.asarray(sole_position_in_body, dtype=float),
    )
    given = [overrides.get(name) for name in joint_names]
    if "knee" in given:
        knee = given.index("knee")
    else:
        free = [i for i, role in enumerate(given) if role is None]
        found = _middle_pitch_joint(kinds, fractions, free)
        if found is None:
            raise RobotDescriptionError(
                f"{limb}: no knee found: no pitch joint (axis within "
                f"{math.degrees(AXIS_TOLERANCE_RAD):.0f}° of the body's y) lies between the hip "
                f"and the ankle; axes: "
                + ", ".join(
                    f"{n} {_format_axis(a)}" for n, a in zip(joint_names, axes, strict=True)
                )
                + "; give the roles in robot.yaml `roles:`"
            )
        knee = found
    roles: list[str] = []
    for i, name in enumerate(joint_names):
        role = given[i]
        if role is None:
            role = "knee" if i == knee else _group_role(i < knee, kinds[i], name, axes[i], limb)
        roles.append(role)
    _refuse_duplicates(joint_names, roles, axes, limb)
    return tuple(roles)


def _group_role(in_hip: bool, kind: str | None, name: str, axis: FloatArray, limb: str) -> str:
    group = "hip" if in_hip else "ankle"
    if kind is None:
        raise RobotDescriptionError(
            f"{limb}: joint {name!r}: its axis {_format_axis(axis)} in the body frame is more "
            f"than {math.degrees(AXIS_TOLERANCE_RAD):.0f}° from x, y and z, so its role is not "
            "known; give it in robot.yaml `roles:`"
        )
    role = f"{group}_{kind}"
    if role not in LEG_ROLES:
        raise RobotDescriptionError(
            f"{limb}: joint {name!r}: a {kind} axis {_format_axis(axis)} below the knee "
            f"({role}) is not a leg role ({', '.join(LEG_ROLES)}); give it in robot.yaml `roles:`"
        )
    return role


def _refuse_duplicates(
    joint_names: Sequence[str], roles: Sequence[str], axes: FloatArray, limb: str
) -> None:
    first: dict[str, int] = {}
    for i, role in enumerate(roles):
        if role in first:
            j = first[role]
            raise RobotDescriptionError(
                f"{limb}: joints {joint_names[j]!r} (axis {_format_axis(axes[j])}) and "
                f"{joint_names[i]!r} (axis {_format_axis(axes[i])}) both have the role "
                f"{role!r}; give their roles in robot.yaml `roles:`"
            )
        first[role] = i


def arm_roles_from_geometry(
    joint_names: Sequence[str],
    axes_in_body: FloatArray,
    origins_in_body: FloatArray,
    wrist_position_in_body: FloatArray,
    moves_wrist: Sequence[bool],
    overrides: Mapping[str, str] | None = None,
) -> tuple[str, ...]:
    """Roles of an arm's joints; a joint that fits no arm role is named by its name.

    Args:
        joint_names: Arm joints in chain order.
        axes_in_body: Their unit axes in the body frame, (n, 3).
        origins_in_body: Their joint-frame origins in the body frame, (n, 3) in [m].
        wrist_position_in_body: The wrist frame's origin, (3,) in [m].
        moves_wrist: Whether each joint moves the wrist frame (fingers do not).
        overrides: Joint → role given in ``robot.yaml``; they win.

    Returns:
        One role per joint, in chain order. Never raises for an odd arm.
    """
    overrides = overrides or {}
    axes = np.asarray(axes_in_body, dtype=float)
    kinds = [axis_kind(axis) for axis in axes]
    origins = np.asarray(origins_in_body, dtype=float)
    chain = [i for i, moves in enumerate(moves_wrist) if moves]
    fractions = (
        _fraction_along(origins, origins[chain[0]], np.asarray(wrist_position_in_body, float))
        if chain
        else np.zeros(len(joint_names))
    )
    given = [overrides.get(name) for name in joint_names]
    free = [i for i in chain if given[i] is None]
    elbow = (
        given.index("elbow") if "elbow" in given else _middle_pitch_joint(kinds, fractions, free)
    )
    roles: list[str] = []
    used = {role for role in given if role is not None}
    for i, name in enumerate(joint_names):
        role = given[i]
        if role is None:
            role = role_from_name(name)
            kind = kinds[i]
            if i == elbow:
                role = "elbow"
            elif elbow is not None and i in chain and kind is not None:
                candidate = f"{'shoulder' if i < elbow else 'wrist'}_{kind}"
                if candidate not in used:
                    role = candidate
            used.add(role)
        roles.append(role)
    return tuple(roles)


def find_joint_roles(robot: RobotModel) -> RoleTable:
    """The role of every actuated joint of a loaded robot.

    Leg and arm joints are read from the kinematics in the zero pose (see the
    module docstring), ``robot.yaml``'s ``roles:`` winning; every other joint
    takes its name without the side token.

    Args:
        robot: The loaded robot.

    Returns:
        The roles, in the robot's joint order.

    Raises:
        RobotDescriptionError: A leg joint's role cannot be found (joint and axis named).
    """
    description = robot.description
    overrides = description.role_overrides
    q_zero = robot.q_from(
        np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), robot.neutral_joint_angles_rad()
    )
    found: dict[str, tuple[str, str, str]] = {}
    for leg in description.legs:
        axes, origins = _axes_and_origins(robot, q_zero, leg.joint_names)
        sole = robot.frame_pose(q_zero, leg.sole.name).position_in_world
        roles = leg_roles_from_geometry(
            leg.joint_names, axes, origins, sole, overrides, limb=leg.limb
        )
        for name, role in zip(leg.joint_names, roles, strict=True):
            found[name] = (role, leg.side, "robot.yaml" if name in overrides else "kinematics")
    for arm in description.arms or ():
        axes, origins = _axes_and_origins(robot, q_zero, arm.joint_names)
        wrist = robot.frame_pose(q_zero, arm.wrist.name).position_in_world
        wrist_joint = int(robot.model.frames[robot.frame_id(arm.wrist.name)].parentJoint)
        supports = {int(j) for j in robot.model.supports[wrist_joint]}
        moves = [robot.joint_id(name) in supports for name in arm.joint_names]
        roles = arm_roles_from_geometry(arm.joint_names, axes, origins, wrist, moves, overrides)
        for name, role in zip(arm.joint_names, roles, strict=True):
            source = "robot.yaml" if name in overrides else "kinematics"
            if role == role_from_name(name) and role not in ARM_ROLES and source != "robot.yaml":
                source = "name"
            found[name] = (role, arm.side, source)
    entries = []
    for name in robot.joint_names:
        axis = robot.joint_axis(q_zero, name).direction_in_world
        if name in found:
            role, side, source = found[name]
        elif name in overrides:
            role, side, source = overrides[name], _side_of(name), "robot.yaml"
        else:
            role, side, source = role_from_name(name), _side_of(name), "name"
        entries.append(
            JointRole(
                joint_name=name,
                role=role,
                side=side,
                source=source,
                axis_in_body=(float(axis[0]), float(axis[1]), float(axis[2])),
            )
        )
    return RoleTable(roles=tuple(entries))


def _axes_and_origins(
    robot: RobotModel, q: FloatArray, joint_names: Sequence[str]
) -> tuple[FloatArray, FloatArray]:
    axes, origins = [], []
    for name in joint_names:
        axis = robot.joint_axis(q, name)
        axes.append(axis.direction_in_world)
        origins.append(axis.origin_in_world)
    return np.array(axes), np.array(origins)


def _side_of(joint_name: str) -> str:
    lowered = joint_name.lower()
    camel = _CAMEL_SIDE_TOKEN.match(joint_name)
    if camel is not None:
        return "left" if camel.group("side") == "L" else "right"
    if lowered.startswith(("l_", "left_")) or "_left" in lowered:
        return "left"
    if lowered.startswith(("r_", "right_")) or "_right" in lowered:
        return "right"
    return "center"
