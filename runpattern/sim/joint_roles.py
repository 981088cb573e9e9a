"""Roles of a robot's actuated joints (``hip_pitch``, ``knee``): what gains and reports key on.

The roles come from the kinematics (:func:`runpattern.robot.roles.find_joint_roles`:
each leg and arm joint's axis in the body frame and its place along the limb,
``robot.yaml``'s ``roles:`` winning); every other joint is named by itself
without its side token (``l_gripper`` → ``gripper``). This module only puts
them in the order of the simulated joints.
"""

from __future__ import annotations

from collections.abc import Sequence

from runpattern.errors import SimulationError
from runpattern.robot.roles import LEG_ROLES, RoleTable

__all__ = ["LEG_ROLES", "joint_roles", "leg_joint_of_role", "role_of_each_joint"]


def joint_roles(table: RoleTable, joint_names: Sequence[str]) -> dict[str, dict[str, str]]:
    """Role and side (``left``, ``right``, ``center``) of every simulated joint, in order.

    Args:
        table: The robot's joint roles (:func:`~runpattern.robot.roles.find_joint_roles`).
        joint_names: The simulated joints.

    Returns:
        Joint name → ``{"role": ..., "side": ...}`` (the summary's ``joint_roles``).

    Raises:
        SimulationError: A simulated joint is not an actuated joint of the robot.
    """
    found = table.as_dict()
    missing = [name for name in joint_names if name not in found]
    if missing:
        raise SimulationError(f"joints {missing} have no role: not actuated joints of the robot")
    return {name: found[name] for name in joint_names}


def role_of_each_joint(table: RoleTable, joint_names: Sequence[str]) -> dict[str, str]:
    """Joint name → role, in the order of ``joint_names`` (the gain resolver's input)."""
    return {name: info["role"] for name, info in joint_roles(table, joint_names).items()}


def leg_joint_of_role(table: RoleTable, side: str, role: str) -> str:
    """The joint of one leg playing a leg role (``hip_roll`` of the ``left`` leg)."""
    return table.joint_of(side, role)
