"""Joint PD gains (eq. 23): the role tables and the one resolver every controller uses.

A joint's gains come, in this order, from an override keyed by its joint name,
from the override or table entry keyed by its role (the exact role, else the
longest key the role contains: ``ankle`` for ``ankle_pitch``), else from
:data:`FALLBACK_GAIN`. Gains are chosen per role because one damping value
for every joint fails: kv must stay below about I/dt of each joint's own
inertia or the light distal joints chatter (docs/controller.md, "Gains").
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from runpattern.errors import SimulationError

__all__ = ["DEFAULT_GAINS_BY_ROLE", "FALLBACK_GAIN", "PDGain", "resolve_gains"]


@dataclass(frozen=True)
class PDGain:
    """Gains of one joint.

    Attributes:
        kp_Nm_rad: Stiffness in [N·m/rad].
        kv_Nms_rad: Damping in [N·m·s/rad].
    """

    kp_Nm_rad: float
    kv_Nms_rad: float


DEFAULT_GAINS_BY_ROLE: Mapping[str, PDGain] = MappingProxyType(
    {
        # Gains that held the 117 kg HRP1-class humanoid (docs/controller.md, "Gains").
        "hip_roll": PDGain(1e4, 100.0),
        "hip_pitch": PDGain(1e4, 100.0),
        "knee": PDGain(1e4, 100.0),
        "hip_yaw": PDGain(5e3, 10.0),
        "ankle": PDGain(2e3, 4.0),
        # Arms (about 5 kg each) and trunk joints: kv well under I/dt.
        "shoulder": PDGain(1e3, 10.0),
        "elbow": PDGain(5e2, 5.0),
        "wrist": PDGain(1e2, 1.0),
        "waist": PDGain(5e3, 50.0),
        "chest": PDGain(5e3, 50.0),
        "neck": PDGain(1e2, 1.0),
        "gripper": PDGain(5e1, 0.5),
    }
)
"""Default gains per joint role; a joint takes the longest key its role contains."""

FALLBACK_GAIN = DEFAULT_GAINS_BY_ROLE["elbow"]
"""Gains of a joint whose role contains no key (a third-party arm or head joint such as
``arm_1_joint``): the elbow's, light enough for any arm joint."""


def resolve_gains(
    joint_roles: Mapping[str, str],
    gains_by_role: Mapping[str, PDGain] = DEFAULT_GAINS_BY_ROLE,
    overrides: Mapping[str, PDGain] | None = None,
) -> dict[str, PDGain]:
    """Per-joint gains from a role table and overrides keyed by role or by joint name.

    Args:
        joint_roles: Joint name → role (``l_knee`` → ``knee``), every actuated joint.
        gains_by_role: The controller's role table, e.g. :data:`DEFAULT_GAINS_BY_ROLE`.
        overrides: Gains over the table, each keyed by a joint name (that joint only)
            or by a role key (every joint whose role contains it, as the table's keys).

    Returns:
        Joint name → gains, in the order of ``joint_roles``.

    Raises:
        SimulationError: An override key is neither a joint name nor contained in any
            joint's role (the message lists the roles).
    """
    overrides = dict(overrides or {})
    by_name = {key: gain for key, gain in overrides.items() if key in joint_roles}
    table = {**gains_by_role, **{k: g for k, g in overrides.items() if k not in by_name}}
    roles = {name: role.lower() for name, role in joint_roles.items()}
    for key in overrides:
        if key not in by_name and not any(key in role for role in roles.values()):
            raise SimulationError(
                f"gain key {key!r} is neither a joint name nor part of a joint role; "
                f"roles: {sorted(set(roles.values()))}"
            )
    keys = sorted(table, key=len, reverse=True)
    gains = {}
    for name, role in roles.items():
        if name in by_name:
            gains[name] = by_name[name]
            continue
        match = next((k for k in keys if k in role), None)
        gains[name] = table[match] if match is not None else FALLBACK_GAIN
    return gains
