"""A fast CSV writer for tables, byte-identical to pandas ``to_csv``.

``DataFrame.to_csv(index=False, float_format=F)`` with LF line ends formats
each float through Python-level calls per value (about 1 µs each: 1.2 s for the
1.4 million values of a solved pattern's ``pattern.csv`` and ``joints.csv``).
:func:`csv_text` writes the same bytes with one ``%`` formatting of the whole
body: a row template of the columns' conversions (the float format for a
float column, ``%s`` for the others) repeated once per row, applied to the
table's cells in row order, so the per-value work is done in C. The rows go in
blocks of about :data:`BLOCK_CELLS` cells: only one block's cells are Python
objects at a time, and a block that fits the CPU's caches formats faster.

Every column is rendered as pandas renders it (pandas 2–3, ``index=False``,
``na_rep=""``, the standard ``csv`` module's minimal quoting):

- a float column (numpy ``float16/32/64``): ``F % value``; NaN as the empty
  field; ``inf`` and ``-inf`` as ``F`` writes them, ``-0.0`` as ``F`` writes it;
- an integer column (numpy ``int``/``uint``): the decimal integer;
- a bool column (numpy ``bool``): ``True``/``False``;
- an object or string column whose values are all ``str``, ``int``, ``bool``,
  ``float`` or missing (``None``, NaN, ``pd.NA``): ``str(value)``, quoted the way
  :mod:`csv` quotes it (each distinct text quoted once, by :mod:`csv` itself),
  missing values as the empty field;
- the header: the column names, quoted the same way.

Any other table (another dtype or value type, a non-``str`` column name, a
float format that is not one ``%`` conversion of a float, one column, no
rows) is written by pandas itself (:func:`pandas_csv_text`), so the output is
always pandas' own.
"""

from __future__ import annotations

import csv
import io
import math
import re

import numpy as np
import pandas as pd

__all__ = ["BLOCK_CELLS", "LINE_END", "csv_text", "pandas_csv_text"]

#: Line end of every CSV the tool writes (LF, on every platform).
LINE_END = "\n"

#: A float format the fast path accepts: exactly one ``%`` conversion of a float,
#: nothing else (no literal text that the csv module might have to quote).
_FLOAT_CONVERSION = re.compile(r"%[-+ #0]*[0-9]*(?:\.[0-9]+)?[eEfFgG]")

#: Cells formatted at a time (a block of rows): bounds the Python objects held at once.
BLOCK_CELLS = 1 << 15

#: Types of an object column's values that ``str`` renders as pandas writes them.
_PLAIN_TYPES = (str, int, bool, float)


def pandas_csv_text(frame: pd.DataFrame, float_format: str) -> str:
    """The table as pandas writes it (no index, the float format, LF line ends)."""
    return frame.to_csv(index=False, float_format=float_format, lineterminator=LINE_END)


def csv_text(frame: pd.DataFrame, float_format: str) -> str:
    """The table as CSV text, identical to :func:`pandas_csv_text`, in a fraction of its time.

    Args:
        frame: The table; its index is not written.
        float_format: The ``%`` conversion of every float value (``"%.10g"``).

    Returns:
        The header line and one line per row, each ended by LF (:data:`LINE_END`).
    """
    n_rows, n_columns = frame.shape
    if (
        n_rows == 0
        or n_columns < 2  # a single empty field is written as "" by csv: leave it to pandas
        or _FLOAT_CONVERSION.fullmatch(float_format) is None
        or not all(type(name) is str for name in frame.columns)
    ):
        return pandas_csv_text(frame, float_format)
    quoter = _Quoter()
    conversions = []
    sources = []
    for j in range(n_columns):
        rendered = _render_column(frame.iloc[:, j], float_format, quoter)
        if rendered is None:
            return pandas_csv_text(frame, float_format)
        conversion, values = rendered
        conversions.append(conversion)
        sources.append(values)
    row_template = ",".join(conversions) + LINE_END
    parts = [",".join(quoter(name) for name in frame.columns) + LINE_END]
    # In blocks of rows: the cells of one block as Python objects at a time, not the table's.
    block_rows = max(1, BLOCK_CELLS // n_columns)
    cells = np.empty((min(block_rows, n_rows), n_columns), dtype=object)
    for start in range(0, n_rows, block_rows):
        stop = min(start + block_rows, n_rows)
        block = cells[: stop - start]
        for j, values in enumerate(sources):
            block[:, j] = values[start:stop]
        parts.append((row_template * (stop - start)) % tuple(block.ravel().tolist()))
    return "".join(parts)


def _render_column(
    column: pd.Series, float_format: str, quoter: _Quoter
) -> tuple[str, np.ndarray | list[object]] | None:
    """A column's conversion in the row template and its cells, or None if pandas must write it.

    A float column without NaN keeps its floats (formatted by the template's
    conversion); every other column becomes the texts of its fields (``%s``).
    """
    dtype = column.dtype
    if not isinstance(dtype, np.dtype):  # an extension dtype: only the string dtypes
        if not isinstance(dtype, pd.StringDtype):
            return None
        return _render_objects(column.astype(object).to_numpy(), quoter)
    values = column.to_numpy()
    if dtype.kind == "f":
        as_float = values.astype(np.float64)  # exact: float16/32 widen without rounding
        missing = np.isnan(as_float)
        if not missing.any():
            return float_format, as_float
        return "%s", [
            "" if gap else float_format % value
            for value, gap in zip(as_float.tolist(), missing.tolist(), strict=True)
        ]
    if dtype.kind in "iu":
        return "%d", values.tolist()
    if dtype.kind == "b":
        return "%s", ["True" if value else "False" for value in values.tolist()]
    if dtype.kind == "O":
        return _render_objects(values, quoter)
    return None


def _render_objects(values: np.ndarray, quoter: _Quoter) -> tuple[str, list[object]] | None:
    """The fields of an object column (``str(value)`` quoted, missing values empty), or None."""
    fields: list[object] = []
    for value in values.tolist():
        kind = type(value)
        if value is None or value is pd.NA or (kind is float and math.isnan(value)):
            fields.append("")
        elif kind is str:
            fields.append(quoter(value))
        elif kind in _PLAIN_TYPES:
            fields.append(str(value))  # digits, "True"/"False", inf: never quoted
        else:
            return None
    return "%s", fields


class _Quoter:
    """The csv module's field for a text (quoted when it must be), each text asked once."""

    def __init__(self) -> None:
        self._buffer = io.StringIO()
        self._writer = csv.writer(self._buffer, lineterminator=LINE_END)
        self._fields: dict[str, str] = {}

    def __call__(self, text: str) -> str:
        field = self._fields.get(text)
        if field is None:
            self._buffer.seek(0)
            self._buffer.truncate()
            # A second, empty field: a lone empty text would be written as "".
            self._writer.writerow((text, ""))
            field = self._buffer.getvalue()[: -len("," + LINE_END)]
            self._fields[text] = field
        return field
