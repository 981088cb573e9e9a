"""The tidy actuator-requirements table: running against walking against the paper.

One row per joint × quantity, ready for a motor-sizing spreadsheet. For each
joint role there is a row per side and a ``max`` row (the larger of the sides,
as the paper's Table 2 reports one number per joint kind). ``ratio`` is the
running value over the walking baseline, the paper's parenthesized numbers of
Table 2; ``paper`` and ``paper_ratio`` hold Table 2 (and Table 4 for the power
per kilogram) on the ``max`` rows of the crotch, knee and ankle pitch.

The quantities are :data:`~runpattern.analysis.METRIC_QUANTITIES`, then, for
the joints whose log has the columns, the gearbox-torque and stop-torque ones
(:data:`~runpattern.analysis.OPTIONAL_QUANTITIES`). A ratio against a baseline
below its quantity's floor (:func:`~runpattern.analysis.quantity_floor`: speed
0.1 rad/s, torque 1 N·m, power 1 W, power per kg 1 W over the baseline's mass)
means nothing: its ``ratio`` is left empty (NaN) while ``value`` and
``baseline`` keep both raw numbers.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..analysis.metrics import (
    METRIC_QUANTITIES,
    OPTIONAL_QUANTITIES,
    POWER_PER_KG,
    QUANTITY_UNITS,
    JointMetrics,
    joint_metrics,
    quantity_floor,
)
from ..analysis.run_data import JOINT_SIDES, RunData
from ..analysis.window import StatsWindow
from ..errors import ReportError
from .paper import PAPER_ROLES, TABLE2_RUNNING, TABLE4_HRP1

__all__ = [
    "FALLEN_COLUMN",
    "MAX_SIDE",
    "REQUIREMENT_COLUMNS",
    "ROLE_LABELS",
    "check_inputs",
    "ratio",
    "requirements_table",
    "role_label",
    "role_order",
]

MAX_SIDE = "max"
"""Side label of the row holding the maximum over the sides of a role."""

FALLEN_COLUMN = "from_fallen_run"
"""Column that is True on every row when the run or its baseline fell."""

REQUIREMENT_COLUMNS = (
    "joint",
    "role",
    "side",
    "quantity",
    "unit",
    "value",
    "baseline",
    "ratio",
    "paper",
    "paper_ratio",
    FALLEN_COLUMN,
    "mode",
    "baseline_mode",
)
"""Columns of the requirements table, in order (``mode``/``baseline_mode``: the
controller mode that produced the run's and the baseline's numbers)."""

ROLE_LABELS = {"hip_pitch": "crotch"}
"""Role names that the table prints as the paper does; every other role prints as itself."""

_SIDE_ORDER = (*JOINT_SIDES, MAX_SIDE)


def role_label(role: str) -> str:
    """The table's name of a joint role: ``crotch`` for hip pitch, else the role itself."""
    return ROLE_LABELS.get(role, role)


def role_order(roles: Sequence[str]) -> list[str]:
    """Roles in table order: the paper's (hip pitch, knee, ankle pitch), then the rest sorted."""
    unique = set(roles)
    first = [role for role in PAPER_ROLES if role in unique]
    return first + sorted(unique - set(PAPER_ROLES))


def check_inputs(run: RunData, baseline: RunData | None, *, allow_fallen: bool = False) -> None:
    """Refuse a run that is not running, a baseline that is not walking, or a fall.

    Raises:
        ReportError: ``run`` is not a run, ``baseline`` (when given) is not a
            walk, or either fell while ``allow_fallen`` is False.
    """
    if run.gait != "run":
        raise ReportError(f"{run.name}: gait = {run.gait!r}; the run to size must be gait 'run'")
    if baseline is not None and baseline.gait != "walk":
        raise ReportError(
            f"{baseline.name}: gait = {baseline.gait!r}; the baseline must be gait 'walk' "
            "(the paper compares running with walking at 0.5 m/s)"
        )
    for data in (run, baseline):
        if data is not None and data.fell and not allow_fallen:
            raise ReportError(
                f"{data.name}: the robot {data.describe_fall()}; its numbers are "
                "not a steady-state requirement; pass --allow-fallen (allow_fallen=True) "
                "to report them anyway"
            )


def requirements_table(
    run: RunData,
    baseline: RunData | None,
    window_run: StatsWindow,
    window_base: StatsWindow | None,
    *,
    allow_fallen: bool = False,
) -> pd.DataFrame:
    """The actuator requirements of a run against a walking baseline and the paper.

    Args:
        run: The running run (gait ``run``).
        baseline: The walking baseline (gait ``walk``); joints are matched by role and
            side. None (a sweep's cases): ``baseline``, ``ratio`` and ``baseline_mode``
            are left empty.
        window_run: Statistics window of the run.
        window_base: Statistics window of the baseline (unused without one).
        allow_fallen: Report a run or baseline that fell instead of refusing it.

    Returns:
        The table with :data:`REQUIREMENT_COLUMNS`, rows ordered by role
        (:func:`role_order`), side (left, right, center, max) and quantity
        (:data:`~runpattern.analysis.METRIC_QUANTITIES`, then the optional
        quantities the run's log has). ``attrs`` holds ``run_fell`` and
        ``baseline_fell``.

    Raises:
        ReportError: As :func:`check_inputs`.
    """
    check_inputs(run, baseline, allow_fallen=allow_fallen)
    ours = _by_role_side(joint_metrics(run, window_run))
    base = (
        _by_role_side(joint_metrics(baseline, window_base))
        if baseline is not None and window_base is not None
        else {}
    )
    fallen = run.fell or (baseline is not None and baseline.fell)
    # Without a baseline every ratio is NaN; the run's own mass sets the (unused) floor.
    mass_kg = baseline.robot_mass_kg if baseline is not None else run.robot_mass_kg
    rows: list[dict[str, object]] = []
    for role in role_order([role for role, _ in ours]):
        sides = [side for side in JOINT_SIDES if (role, side) in ours]
        for side in sides:
            member = ours[role, side]
            rows += _rows(member.joint, role, side, [member], base, fallen, mass_kg)
        members = [ours[role, side] for side in sides]
        names = "|".join(item.joint for item in members)
        rows += _rows(names, role, MAX_SIDE, members, base, fallen, mass_kg)
    for row in rows:
        row["mode"] = _mode(run)
        row["baseline_mode"] = _mode(baseline) if baseline is not None else ""
    table = pd.DataFrame(rows, columns=list(REQUIREMENT_COLUMNS))
    table.attrs.update(run_fell=run.fell, baseline_fell=baseline is not None and baseline.fell)
    return table


def _mode(run: RunData) -> str:
    """The controller mode of a run (``mode`` in its summary, else its controller name)."""
    return str(run.summary.get("mode", run.summary.get("controller", "")))


def _by_role_side(metrics: tuple[JointMetrics, ...]) -> dict[tuple[str, str], JointMetrics]:
    """Index joint metrics by (role, side)."""
    return {(item.role, item.side): item for item in metrics}


def _rows(
    joint: str,
    role: str,
    side: str,
    members: list[JointMetrics],
    base: dict[tuple[str, str], JointMetrics],
    fallen: bool,
    baseline_mass_kg: float,
) -> list[dict[str, object]]:
    """The rows of one (role, side) or (role, max): one per quantity its members have."""
    if side == MAX_SIDE:
        base_members = [item for (r, _), item in base.items() if r == role]
    else:
        base_members = [base[role, side]] if (role, side) in base else []
    rows = []
    for quantity in (*METRIC_QUANTITIES, *OPTIONAL_QUANTITIES):
        measured = [item.value(quantity) for item in members if item.has(quantity)]
        if not measured:
            continue
        value = max(measured)
        baseline = max(
            (item.value(quantity) for item in base_members if item.has(quantity)),
            default=math.nan,
        )
        paper, paper_ratio = _paper(role, side, quantity)
        rows.append(
            {
                "joint": joint,
                "role": role_label(role),
                "side": side,
                "quantity": quantity,
                "unit": QUANTITY_UNITS[quantity],
                "value": value,
                "baseline": baseline,
                "ratio": ratio(value, baseline, quantity_floor(quantity, baseline_mass_kg)),
                "paper": paper,
                "paper_ratio": paper_ratio,
                FALLEN_COLUMN: fallen,
            }
        )
    return rows


def ratio(value: float, baseline: float, floor: float) -> float:
    """The ratio value / baseline; NaN when the baseline is missing or below the floor.

    Args:
        value: The run's number.
        baseline: The baseline's number, same unit; NaN when there is none.
        floor: The quantity's negligible magnitude, same unit (> 0).
    """
    if not np.isfinite(baseline) or abs(baseline) < floor:
        return math.nan
    return value / baseline


def _paper(role: str, side: str, quantity: str) -> tuple[float, float]:
    """The paper's (value, ratio to walking) for a max row, NaN where it has none."""
    if side != MAX_SIDE or role not in PAPER_ROLES:
        return math.nan, math.nan
    table = TABLE4_HRP1 if quantity == POWER_PER_KG else TABLE2_RUNNING
    value, ratio = table.value(role, quantity), table.ratio(role, quantity)
    return (
        math.nan if value is None else value,
        math.nan if ratio is None else ratio,
    )
