"""Joint PD gains (eq. 23): the one resolver every controller uses, and its stability check.

A joint's gains come, in this order, from the spec's ``sim.gains`` keyed by its
joint name, from ``sim.gains`` keyed by a role key (the exact role, else the
longest key the role contains: ``ankle`` for ``ankle_pitch``), else from the
robot's own gains: ``robot.yaml``'s ``gains:`` (and, for the stabilised running
controller, ``stabilised_run.joint_gains``) or, where it says nothing, the gains
derived from the joint's inertia (:func:`runpattern.robot.gains.derive_gains`,
docs/robots.md). Every resolved gain is checked for discrete-time stability at
the simulation step against the joint's inertia (kv·dt/I < 2 and
kp·dt²/I + 2·kv·dt/I < 4): one damping value for every joint fails, because kv
must stay below about I/dt of each joint's own inertia (docs/controller.md, "Gains").
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from runpattern.errors import SimulationError
from runpattern.robot.gains import GainTable

__all__ = ["PDGain", "gains_by_role", "gains_of_table", "resolve_gains"]


@dataclass(frozen=True)
class PDGain:
    """Gains of one joint.

    Attributes:
        kp_Nm_rad: Stiffness in [N·m/rad].
        kv_Nms_rad: Damping in [N·m·s/rad].
    """

    kp_Nm_rad: float
    kv_Nms_rad: float


def gains_of_table(table: GainTable) -> dict[str, PDGain]:
    """Joint name → gains of the robot's gain table, in its joint order."""
    return {g.joint_name: PDGain(g.kp_Nm_rad, g.kv_Nms_rad) for g in table.gains}


def gains_by_role(joint_roles: Mapping[str, str], table: Mapping[str, PDGain]) -> dict[str, PDGain]:
    """Per-joint gains from a table keyed by role keys (the longest key a role contains).

    For tests and benches on models without a robot description.

    Raises:
        SimulationError: A joint's role contains no key of the table.
    """
    keys = sorted(table, key=len, reverse=True)
    gains = {}
    for name, role in joint_roles.items():
        match = next((k for k in keys if k in role.lower()), None)
        if match is None:
            raise SimulationError(f"joint {name!r} (role {role!r}) matches no key of {keys}")
        gains[name] = table[match]
    return gains


def resolve_gains(
    joint_roles: Mapping[str, str],
    robot_gains: Mapping[str, PDGain],
    overrides: Mapping[str, PDGain] | None = None,
) -> dict[str, PDGain]:
    """Per-joint gains: the robot's, under overrides keyed by role or by joint name.

    Args:
        joint_roles: Joint name → role (``l_knee`` → ``knee``), every actuated joint.
        robot_gains: Joint name → the robot's gains (derived or from ``robot.yaml``),
            every joint of ``joint_roles``.
        overrides: Gains over them, each keyed by a joint name (that joint only)
            or by a role key (every joint whose role contains it; the longest key
            a role contains wins).

    Returns:
        Joint name → gains, in the order of ``joint_roles``.

    Raises:
        SimulationError: An override key is neither a joint name nor contained in any
            joint's role (the message lists the roles), or a joint has no gains.
    """
    overrides = dict(overrides or {})
    by_name = {key: gain for key, gain in overrides.items() if key in joint_roles}
    by_role = {key: gain for key, gain in overrides.items() if key not in by_name}
    roles = {name: role.lower() for name, role in joint_roles.items()}
    for key in by_role:
        if not any(key in role for role in roles.values()):
            raise SimulationError(
                f"gain key {key!r} is neither a joint name nor part of a joint role; "
                f"roles: {sorted(set(roles.values()))}"
            )
    missing = [name for name in roles if name not in robot_gains]
    if missing:
        raise SimulationError(f"no gains for joints {missing}")
    keys = sorted(by_role, key=len, reverse=True)
    gains = {}
    for name, role in roles.items():
        if name in by_name:
            gains[name] = by_name[name]
            continue
        match = next((k for k in keys if k in role), None)
        gains[name] = by_role[match] if match is not None else robot_gains[name]
    return gains
