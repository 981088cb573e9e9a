"""Joint stops touched in a window: which joints leaned on their limit, how long, how hard.

A joint touches its stop while the stop's torque ``tau_stop_<joint>`` [N·m]
exceeds :data:`STOP_TORQUE_THRESHOLD_NM` in magnitude. Durations are integrals
over the window (:meth:`~.window.StatsWindow.sample_durations_s`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ReportError
from .floors import TORQUE_FLOOR_NM
from .run_data import STOP_TORQUE_PREFIX, RunData
from .window import StatsWindow

__all__ = ["STOP_TORQUE_THRESHOLD_NM", "StopContact", "logs_stop_torque", "stop_contacts"]

STOP_TORQUE_THRESHOLD_NM = TORQUE_FLOOR_NM
"""A joint is on its stop while |stop torque| exceeds 1 N·m (the negligible torque)."""


@dataclass(frozen=True)
class StopContact:
    """How one joint leaned on its stop within a window.

    Attributes:
        joint: Joint name, e.g. ``l_ankle_pitch``.
        role: Joint role.
        side: ``left``, ``right`` or ``center``.
        duration_s: Time on the stop in [s].
        fraction: duration_s over the window's length (dimensionless, 0–1).
        peak_abs_torque_Nm: Largest |stop torque| in [N·m].
    """

    joint: str
    role: str
    side: str
    duration_s: float
    fraction: float
    peak_abs_torque_Nm: float


def logs_stop_torque(run: RunData) -> bool:
    """Whether the log has a stop-torque column for any joint."""
    return any(run.has_column(STOP_TORQUE_PREFIX, joint) for joint in run.joints)


def stop_contacts(run: RunData, window: StatsWindow) -> tuple[StopContact, ...]:
    """Every joint whose stop torque exceeded the threshold in the window, in joint order.

    Joints without a stop-torque column are skipped.

    Raises:
        ReportError: The window holds fewer than 2 of this run's samples.
    """
    time_s = run.time_s
    mask = window.mask(time_s)
    if np.count_nonzero(mask) < 2:
        raise ReportError(
            f"{run.name}: window {window.start_s:.3f}–{window.end_s:.3f} s holds fewer than "
            "2 of its log samples"
        )
    held_s = window.sample_durations_s(time_s)
    contacts = []
    for joint in run.joints:
        if not run.has_column(STOP_TORQUE_PREFIX, joint):
            continue
        stop_Nm = np.abs(run.column(STOP_TORQUE_PREFIX, joint)[mask])
        touching = stop_Nm > STOP_TORQUE_THRESHOLD_NM
        if not np.any(touching):
            continue
        duration_s = float(np.sum(held_s[touching]))
        contacts.append(
            StopContact(
                joint=joint.name,
                role=joint.role,
                side=joint.side,
                duration_s=duration_s,
                fraction=duration_s / float(np.sum(held_s)),
                peak_abs_torque_Nm=float(np.max(stop_Nm)),
            )
        )
    return tuple(contacts)
