"""Roles of a robot's actuated joints (``hip_pitch``, ``knee``): what gains and reports key on.

Leg joints take the canonical role of their place in the kinematic order
robot.yaml lists them in; any other joint is named by itself without its side
token (``l_elbow`` → ``elbow``, ``arm_left_1_joint`` → ``arm_1_joint``).
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from runpattern.robot.description import RobotDescription

__all__ = ["LEG_ROLES", "joint_roles", "role_of_each_joint"]

#: Roles of the six leg joints in the kinematic order robot.yaml lists them.
LEG_ROLES = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
#: Side tokens stripped from a joint name to make its role (l_elbow → elbow).
_SIDE_TOKEN = re.compile(r"(^(l|r|left|right)_)|(_(left|right)(?=_|$))", re.IGNORECASE)


def joint_roles(
    description: RobotDescription, joint_names: Sequence[str]
) -> dict[str, dict[str, str]]:
    """Role and side (``left``, ``right``, ``center``) of every actuated joint, in order.

    Args:
        description: The robot's checked robot.yaml.
        joint_names: The actuated joints.

    Returns:
        Joint name → ``{"role": ..., "side": ...}`` (the summary's ``joint_roles``).
    """
    roles: dict[str, dict[str, str]] = {}
    for leg in description.legs:
        for joint, role in zip(leg.joint_names, LEG_ROLES, strict=True):
            roles[joint] = {"role": role, "side": leg.side}
    for joint in joint_names:
        if joint not in roles:
            side = _side_of(joint)
            roles[joint] = {"role": _SIDE_TOKEN.sub("", joint).strip("_") or joint, "side": side}
    return {joint: roles[joint] for joint in joint_names}


def role_of_each_joint(description: RobotDescription, joint_names: Sequence[str]) -> dict[str, str]:
    """Joint name → role, the input of the gain resolver."""
    return {name: info["role"] for name, info in joint_roles(description, joint_names).items()}


def _side_of(joint: str) -> str:
    lowered = joint.lower()
    if lowered.startswith(("l_", "left_")) or "_left" in lowered:
        return "left"
    if lowered.startswith(("r_", "right_")) or "_right" in lowered:
        return "right"
    return "center"
