"""Regression check of a requirements table against a stored reference table.

Rows are matched by (joint, side, quantity). A row whose ``value`` moved by
more than ``rtol`` relative to the reference, or a reference row the new table
lacks, fails the check. A row only the new table has (a new quantity, such as
the gearbox torque of a log that now records it) is reported as new and fails
the check only when it is strict. The command layer exits with status 1 when
the check is not ok.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..errors import ReportError

__all__ = [
    "KEY_COLUMNS",
    "MovedValue",
    "RegressionResult",
    "compare_to_reference",
    "read_reference",
]

KEY_COLUMNS = ("joint", "side", "quantity")
"""Columns that identify a row of a requirements table."""

_VALUE_COLUMN = "value"

RowKey = tuple[str, str, str]


@dataclass(frozen=True)
class MovedValue:
    """A row whose value moved beyond the tolerance.

    Attributes:
        key: (joint, side, quantity).
        current: The value now, in the quantity's unit.
        reference: The stored value, in the same unit.
        relative_change: (current − reference) / |reference|; inf when the
            reference is 0, NaN when one of the two is NaN.
    """

    key: RowKey
    current: float
    reference: float
    relative_change: float


@dataclass(frozen=True)
class RegressionResult:
    """Outcome of :func:`compare_to_reference`.

    Attributes:
        rtol: The relative tolerance used (dimensionless).
        moved: Rows whose value moved by more than ``rtol``, in the current table's order.
        missing_in_current: Reference rows absent from the current table.
        missing_in_reference: Current rows absent from the reference (new rows).
        strict: Whether new rows fail the check.
    """

    rtol: float
    moved: tuple[MovedValue, ...]
    missing_in_current: tuple[RowKey, ...]
    missing_in_reference: tuple[RowKey, ...]
    strict: bool = False

    @property
    def ok(self) -> bool:
        """True when nothing moved, no reference row is missing and, if strict, no row is new."""
        new_fails = self.strict and bool(self.missing_in_reference)
        return not (self.moved or self.missing_in_current or new_fails)

    def describe(self) -> str:
        """Human-readable lines: an ``ok`` line or one line per failure, then the new rows."""
        new = "missing in reference" if self.strict else "new (not in the reference)"
        new_lines = [f"{new}: {'/'.join(key)}" for key in self.missing_in_reference]
        if self.ok:
            return "\n".join(
                [f"ok: every value within rtol = {self.rtol:g} of the reference", *new_lines]
            )
        lines = [
            f"moved: {'/'.join(m.key)} {m.reference:.6g} -> {m.current:.6g} "
            f"({m.relative_change:+.2%})"
            for m in self.moved
        ]
        lines += [f"missing in current: {'/'.join(key)}" for key in self.missing_in_current]
        return "\n".join(lines + new_lines)


def compare_to_reference(
    current: pd.DataFrame, reference: pd.DataFrame, rtol: float, *, strict: bool = False
) -> RegressionResult:
    """Compare a requirements table with a reference, row by row.

    Args:
        current: The requirements table just computed.
        reference: The stored reference table (e.g. a previous ``requirements.csv``).
        rtol: Relative tolerance, dimensionless, >= 0: a value moved when
            |current − reference| > rtol·|reference|. Two NaNs are equal.
        strict: Fail on rows the reference lacks, instead of listing them as new.

    Returns:
        The moved and missing rows.

    Raises:
        ReportError: rtol is negative, a table lacks a key or value column, or
            a key appears twice in one table.
    """
    if not rtol >= 0.0:
        raise ReportError(f"rtol = {rtol!r} must be >= 0")
    now = _values_by_key(current, "current")
    before = _values_by_key(reference, "reference")
    moved = tuple(
        _moved(key, now[key], before[key])
        for key in now
        if key in before and _differs(now[key], before[key], rtol)
    )
    return RegressionResult(
        rtol=rtol,
        moved=moved,
        missing_in_current=tuple(key for key in before if key not in now),
        missing_in_reference=tuple(key for key in now if key not in before),
        strict=strict,
    )


def _values_by_key(table: pd.DataFrame, name: str) -> dict[RowKey, float]:
    """Map (joint, side, quantity) → value, in table order; refuse missing columns and repeats."""
    needed = [*KEY_COLUMNS, _VALUE_COLUMN]
    missing = [column for column in needed if column not in table.columns]
    if missing:
        raise ReportError(f"{name} requirements table lacks the column(s) {', '.join(missing)}")
    values: dict[RowKey, float] = {}
    for joint, side, quantity, value in table[needed].itertuples(index=False):
        key = (str(joint), str(side), str(quantity))
        if key in values:
            raise ReportError(f"{name} requirements table repeats the row {'/'.join(key)}")
        values[key] = float(value)
    return values


def _differs(current: float, reference: float, rtol: float) -> bool:
    """Whether current moved beyond rtol relative to reference; NaN equals only NaN."""
    if math.isnan(current) or math.isnan(reference):
        return math.isnan(current) != math.isnan(reference)
    return abs(current - reference) > rtol * abs(reference)


def _moved(key: RowKey, current: float, reference: float) -> MovedValue:
    """A moved row with its relative change."""
    if math.isnan(current) or math.isnan(reference):
        change = math.nan
    elif reference == 0.0:
        change = math.copysign(math.inf, current - reference)
    else:
        change = (current - reference) / abs(reference)
    return MovedValue(key=key, current=current, reference=reference, relative_change=change)


def read_reference(path: Path) -> pd.DataFrame:
    """A stored reference requirements table (a requirements.csv).

    Raises:
        ReportError: The file does not exist.
    """
    if not path.is_file():
        raise ReportError(f"--check: reference {path} not found")
    return pd.read_csv(path)
