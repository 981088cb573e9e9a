"""The contents of one run directory, validated: the log table and the summary.

A run directory written by ``runpattern simulate`` holds ``log.csv`` and
``summary.json``. The command layer reads them and hands the table and the
dictionary to :meth:`RunData.from_frames`; this module never touches files.
Joint names are never hard-coded: every joint, its role (``hip_pitch``,
``knee``, ...) and its side come from the summary's ``joint_roles``.
"""

from __future__ import annotations

import math
import types
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from ..errors import ReportError, bounded_repr
from ..side import SIDES, Side

__all__ = [
    "CENTER",
    "GAITS",
    "GEAR_TORQUE_PREFIX",
    "JOINT_COLUMN_PREFIXES",
    "JOINT_SIDES",
    "LOG_ROWS_KEY",
    "NUMERIC_SUMMARY_KEYS",
    "PHASE_LABELS",
    "REQUIRED_LOG_COLUMNS",
    "REQUIRED_SUMMARY_KEYS",
    "STOP_TORQUE_PREFIX",
    "JointInfo",
    "RunData",
]

FloatArray = NDArray[np.float64]

GAITS = ("run", "walk")
"""Valid values of the summary's ``gait``."""

CENTER = "center"
"""Side label of a joint on the body's mid-plane (waist, neck)."""

JOINT_SIDES = (*(side.value for side in SIDES), CENTER)
"""Valid side labels of a joint: each :class:`~runpattern.side.Side`'s value, then ``center``."""

PHASE_LABELS = ("flight", "right_support", "left_support", "double_support")
"""Valid values of the log's ``phase`` column (the names of :class:`runpattern.pattern.Phase`)."""

REQUIRED_LOG_COLUMNS = ("t", "base_vx", "base_vx_ref", "phase")
"""Log columns needed besides the per-joint ones."""

JOINT_COLUMN_PREFIXES = ("q_", "dq_", "tau_", "power_")
"""Per-joint log columns: angle [rad], speed [rad/s], torque [N·m], power [W]."""

GEAR_TORQUE_PREFIX = "tau_gear_"
"""Optional per-joint log column: the gearbox-side torque τ − N²·I_r·q̈ in [N·m]
(the motor-side torque minus what accelerates the reflected rotor inertia)."""

STOP_TORQUE_PREFIX = "tau_stop_"
"""Optional per-joint log column: the torque the joint's limit stop exerts in [N·m]."""

REQUIRED_SUMMARY_KEYS = (
    "gait",
    "fell",
    "robot",
    "robot_mass_kg",
    "controller",
    "spec",
    "dt_s",
    "mean_speed_m_s",
    "planned_speed_m_s",
    "target_reached_time_s",
    "joint_roles",
)
"""Summary keys the analysis and the report read."""

NUMERIC_SUMMARY_KEYS = (
    "robot_mass_kg",
    "dt_s",
    "mean_speed_m_s",
    "planned_speed_m_s",
    "target_reached_time_s",
    "fall_time_s",
)
"""Summary keys that hold a number or null (NaN written by JSON as null)."""

LOG_ROWS_KEY = "log_rows"
"""Summary key giving the number of rows of log.csv (written with the log)."""

STEPS_KEY = "steps"
"""Summary key counting the touchdowns of the run, the contact rises of its log."""

_LOG_CONTACT_COLUMNS = ("contact_left", "contact_right")
_OPTIONAL_NUMERIC_LOG_COLUMNS = ("base_z", "base_z_ref", "target_speed", *_LOG_CONTACT_COLUMNS)

_SIDE_PREFIXES = {
    "l_": Side.LEFT.value,
    "left_": Side.LEFT.value,
    "r_": Side.RIGHT.value,
    "right_": Side.RIGHT.value,
}


@dataclass(frozen=True)
class JointInfo:
    """One actuated joint as the summary describes it.

    Attributes:
        name: Joint name as in the log columns, e.g. ``l_knee``.
        role: What the joint does, e.g. ``hip_pitch``, ``knee``, ``ankle_pitch``.
        side: ``left``, ``right`` or ``center``.
    """

    name: str
    role: str
    side: str


@dataclass(frozen=True, eq=False)
class RunData:
    """A validated run: its log table, its summary and its joints.

    Build it with :meth:`from_frames`, which checks every column and key the
    analysis needs and raises :class:`~runpattern.errors.ReportError` naming
    the missing ones.

    Attributes:
        name: Label used in messages, e.g. ``run`` or ``baseline``.
        log: The log table, one row per logged sample, sorted by ``t`` in [s].
        summary: The summary dictionary (read-only view).
        joints: The actuated joints from ``joint_roles``, in the summary's order.
    """

    name: str
    log: pd.DataFrame
    summary: Mapping[str, Any]
    joints: tuple[JointInfo, ...]

    @classmethod
    def from_frames(
        cls, log: pd.DataFrame, summary: Mapping[str, Any], name: str = "run"
    ) -> RunData:
        """Validate a log table and a summary dictionary and bundle them.

        Args:
            log: Contents of ``log.csv``.
            summary: Contents of ``summary.json``.
            name: Label of this run in error messages (``run``, ``baseline``).

        Returns:
            The validated run.

        Raises:
            ReportError: A key or column is missing, a value is out of range, or
                the time column is not strictly increasing.
        """
        _check_summary(summary, name)
        joints = _parse_joint_roles(summary["joint_roles"], name)
        _check_log(log, joints, name)
        _check_log_matches_summary(log, summary, name)
        frozen_summary = types.MappingProxyType(dict(summary))
        return cls(name=name, log=log.reset_index(drop=True), summary=frozen_summary, joints=joints)

    @property
    def time_s(self) -> FloatArray:
        """Sample times in [s]."""
        return self.log["t"].to_numpy(dtype=float)

    @property
    def gait(self) -> str:
        """``run`` or ``walk``."""
        return str(self.summary["gait"])

    @property
    def fell(self) -> bool:
        """Whether the robot fell during the run."""
        return bool(self.summary["fell"])

    @property
    def fall_time_s(self) -> float | None:
        """Time of the fall in [s], or None when the robot did not fall."""
        return _optional_float(self.summary.get("fall_time_s")) if self.fell else None

    def describe_fall(self) -> str:
        """``fell at t = 2.345 s``, ``fell (time not logged)`` or ``did not fall``."""
        if not self.fell:
            return "did not fall"
        fall_s = self.fall_time_s
        return "fell (time not logged)" if fall_s is None else f"fell at t = {fall_s:.3f} s"

    @property
    def robot_mass_kg(self) -> float:
        """Total robot mass in [kg]."""
        return float(self.summary["robot_mass_kg"])

    @property
    def target_reached_time_s(self) -> float | None:
        """Time the planned speed reached its target in [s], or None if it never did."""
        return _optional_float(self.summary["target_reached_time_s"])

    def joint(self, role: str, side: str) -> JointInfo | None:
        """The joint with this role on this side, or None when there is none."""
        for joint in self.joints:
            if joint.role == role and joint.side == side:
                return joint
        return None

    def has_column(self, prefix: str, joint: JointInfo) -> bool:
        """Whether the log has this per-joint column (the optional ones may be absent)."""
        return f"{prefix}{joint.name}" in self.log.columns

    def column(self, prefix: str, joint: JointInfo) -> FloatArray:
        """One per-joint log column, e.g. ``column("tau_", knee)``, as floats."""
        return self.log[f"{prefix}{joint.name}"].to_numpy(dtype=float)


def _optional_float(value: object) -> float | None:
    """A float, or None for a missing or NaN value."""
    if value is None:
        return None
    number = float(value)  # type: ignore[arg-type]
    return None if math.isnan(number) else number


def _check_summary(summary: Mapping[str, Any], name: str) -> None:
    """Raise when a summary key the analysis reads is missing or out of range."""
    if not isinstance(summary, Mapping):
        raise ReportError(f"{name} summary.json holds {type(summary).__name__}, not a JSON object")
    missing = [key for key in REQUIRED_SUMMARY_KEYS if key not in summary]
    if missing:
        raise ReportError(f"{name} summary.json lacks the key(s) {', '.join(missing)}")
    if not isinstance(summary["fell"], bool):
        raise ReportError(
            f"{name} summary.json: fell = {bounded_repr(summary['fell'])} must be true or false"
        )
    for key in NUMERIC_SUMMARY_KEYS:
        value = summary.get(key)
        if value is not None and (isinstance(value, bool) or not isinstance(value, int | float)):
            raise ReportError(
                f"{name} summary.json: {key} = {bounded_repr(value)} is not a number or null"
            )
    for key in (LOG_ROWS_KEY, STEPS_KEY):
        value = summary.get(key)
        if value is not None and (
            isinstance(value, bool) or not isinstance(value, int) or value < 0
        ):
            raise ReportError(f"{name} summary.json: {key} = {bounded_repr(value)} is not a count")
    if summary["gait"] not in GAITS:
        raise ReportError(
            f"{name} summary.json: gait = {bounded_repr(summary['gait'])}; "
            f"valid choices: {', '.join(GAITS)}"
        )
    try:
        mass_kg = float(summary["robot_mass_kg"])
    except (TypeError, ValueError) as error:
        raise ReportError(
            f"{name} summary.json: robot_mass_kg = {bounded_repr(summary['robot_mass_kg'])} "
            "is not a number"
        ) from error
    if not 0.0 < mass_kg < math.inf:
        raise ReportError(f"{name} summary.json: robot_mass_kg = {mass_kg!r} must be positive")


def _parse_joint_roles(joint_roles: object, name: str) -> tuple[JointInfo, ...]:
    """Read ``joint_roles``: joint name → {role, side}, (role, side) or a role string.

    A bare role string takes its side from the joint-name prefix (``l_``/``left_``
    → left, ``r_``/``right_`` → right, otherwise center).
    """
    if not isinstance(joint_roles, Mapping) or not joint_roles:
        raise ReportError(
            f"{name} summary.json: joint_roles must be a non-empty mapping "
            f"joint name → {{role, side}}, got {bounded_repr(joint_roles)}"
        )
    joints = tuple(_joint_info(str(joint), entry, name) for joint, entry in joint_roles.items())
    seen: dict[tuple[str, str], str] = {}
    for joint in joints:
        key = (joint.role, joint.side)
        if key in seen:
            raise ReportError(
                f"{name} summary.json: joints {seen[key]} and {joint.name} both have "
                f"role {joint.role} on side {joint.side}"
            )
        seen[key] = joint.name
    return joints


def _joint_info(joint: str, entry: object, name: str) -> JointInfo:
    """One joint_roles entry as a :class:`JointInfo`."""
    if isinstance(entry, str):
        role, side = entry, _side_from_name(joint)
    elif isinstance(entry, Mapping) and "role" in entry:
        role, side = str(entry["role"]), str(entry.get("side", _side_from_name(joint)))
    elif isinstance(entry, Sequence) and len(entry) == 2:
        role, side = str(entry[0]), str(entry[1])
    else:
        raise ReportError(
            f"{name} summary.json: joint_roles[{joint!r}] = {bounded_repr(entry)}; expected "
            "{'role': ..., 'side': ...}, [role, side] or a role string"
        )
    if side not in JOINT_SIDES:
        raise ReportError(
            f"{name} summary.json: joint_roles[{joint!r}] side = {side!r}; "
            f"valid choices: {', '.join(JOINT_SIDES)}"
        )
    return JointInfo(name=joint, role=role, side=side)


def _side_from_name(joint: str) -> str:
    """Side implied by a joint-name prefix, ``center`` when there is none."""
    for prefix, side in _SIDE_PREFIXES.items():
        if joint.startswith(prefix):
            return side
    return CENTER


def _check_log(log: pd.DataFrame, joints: tuple[JointInfo, ...], name: str) -> None:
    """Raise when a log column is missing, the time is not increasing or a phase is unknown."""
    wanted = list(REQUIRED_LOG_COLUMNS)
    wanted += [f"{prefix}{joint.name}" for joint in joints for prefix in JOINT_COLUMN_PREFIXES]
    missing = [column for column in wanted if column not in log.columns]
    if missing:
        raise ReportError(f"{name} log.csv lacks the column(s) {', '.join(missing)}")
    if len(log) < 2:
        raise ReportError(f"{name} log.csv has {len(log)} row(s); at least 2 are needed")
    numeric = [column for column in wanted if column != "phase"]
    numeric += [column for column in _OPTIONAL_NUMERIC_LOG_COLUMNS if column in log.columns]
    for column in numeric:
        _check_numeric_column(log, column, name)
    time_s = log["t"].to_numpy(dtype=float)
    if not np.all(np.diff(time_s) > 0.0):
        raise ReportError(f"{name} log.csv: column t is not strictly increasing")
    unknown = sorted(set(log["phase"].astype(str)) - set(PHASE_LABELS))
    if unknown:
        raise ReportError(
            f"{name} log.csv: phase value(s) {', '.join(unknown)} unknown; "
            f"valid choices: {', '.join(PHASE_LABELS)}"
        )


def _check_numeric_column(log: pd.DataFrame, column: str, name: str) -> None:
    """Raise naming the first row whose cell is not a finite number."""
    values = pd.to_numeric(log[column], errors="coerce").to_numpy(dtype=float)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        row = int(bad[0])
        raise ReportError(
            f"{name} log.csv: column {column} = {bounded_repr(log[column].iloc[row])} "
            f"at row {row + 1} is not a finite number"
        )


def _check_log_matches_summary(log: pd.DataFrame, summary: Mapping[str, Any], name: str) -> None:
    """Raise when the log is shorter or longer than the summary written with it says.

    The summary's ``log_rows`` must equal the row count; without it (older run
    directories) its ``steps`` must equal the log's touchdowns (contact rises),
    which is how the simulator counted them.
    """
    rows = summary.get(LOG_ROWS_KEY)
    if rows is not None:
        if rows != len(log):
            raise ReportError(
                f"{name} log.csv has {len(log)} rows but summary.json says {LOG_ROWS_KEY} = "
                f"{rows}: the log is cut or belongs to another run"
            )
        return
    steps = summary.get(STEPS_KEY)
    if steps is None or not all(column in log.columns for column in _LOG_CONTACT_COLUMNS):
        return
    touchdowns = 0
    for column in _LOG_CONTACT_COLUMNS:
        contact = log[column].to_numpy(dtype=float) > 0.5
        touchdowns += int(np.count_nonzero(contact[1:] & ~contact[:-1]))
    if touchdowns != steps:
        raise ReportError(
            f"{name} log.csv holds {touchdowns} touchdowns but summary.json says steps = "
            f"{steps}: the log is cut or belongs to another run"
        )
