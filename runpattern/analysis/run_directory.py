"""Reading a run directory from disk: its log, its summary, the actuator limits it names.

A run directory written by ``runpattern simulate`` holds its log, ``log.parquet``
(the default) or ``log.csv`` (``--log-format csv``), and ``summary.json``; this
module reads them into :class:`~.run_data.RunData` (which validates them) and
finds the velocity and torque limits of the robot's actuators for the report's
torque-speed figure. Both log formats are read the same way, into the same
table (Parquet keeps float64 at full precision, CSV holds 9 significant digits).

Every read is checked before anything is computed from it, each failure a
one-line :class:`~runpattern.errors.ReportError` naming the file, and where it
applies the column or key and the value: a file missing, unreadable, larger
than :data:`MAX_RUN_FILE_BYTES`, both logs at once (which one is the run's?);
a CSV log not UTF-8, empty, cut mid-row (the tool ends every line, so a last
line without its newline is a cut), not a table; a Parquet log that pyarrow
cannot read (cut, corrupted, not Parquet); ``summary.json`` not a JSON object;
the contents are then checked by :meth:`RunData.from_frames` (types, NaN, a log
shorter than the summary says).
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import pandas as pd

from ..errors import ReportError
from .run_data import RunData

__all__ = [
    "LOG_FILE",
    "LOG_FILES",
    "MAX_RUN_FILE_BYTES",
    "SUMMARY_FILE",
    "actuator_limits",
    "read_log",
    "read_run",
    "read_summary",
]

#: The log table of a run directory in CSV (``simulate --log-format csv``).
LOG_FILE = "log.csv"
#: The log table in Parquet (``simulate``'s default).
PARQUET_LOG_FILE = "log.parquet"
#: The log's file names a run directory may hold (exactly one of them).
LOG_FILES = (PARQUET_LOG_FILE, LOG_FILE)
#: The summary document of a run directory.
SUMMARY_FILE = "summary.json"
#: Largest log or summary read, in [bytes] (a 15.6 s HRP1 run logs 31 MB of CSV at 1 kHz).
MAX_RUN_FILE_BYTES = 8 * 2**30


def _read_bytes(path: Path, what: str) -> bytes:
    """A run file's bytes, refused when missing, unreadable or too big.

    Raises:
        ReportError: Naming the file and what is wrong with it.
    """
    if not path.is_file():
        raise ReportError(f"{what}: {path} not found (is {path.parent} a run directory?)")
    try:
        size = path.stat().st_size
        if size > MAX_RUN_FILE_BYTES:
            raise ReportError(f"{what}: {path} is {size} bytes, over {MAX_RUN_FILE_BYTES}")
        return path.read_bytes()
    except OSError as error:
        raise ReportError(f"{what}: cannot read {path} ({error.strerror or error})") from None


def _read_text(path: Path, what: str) -> str:
    """A run file's text, refused when missing, too big or not UTF-8.

    Raises:
        ReportError: Naming the file and what is wrong with it.
    """
    raw = _read_bytes(path, what)
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ReportError(
            f"{what}: {path} is not UTF-8 text (byte 0x{raw[error.start]:02x} "
            f"at offset {error.start})"
        ) from None


def _read_parquet(path: Path, what: str) -> pd.DataFrame:
    """A Parquet log table, refused when pyarrow cannot read it (cut, corrupted, not Parquet).

    Raises:
        ReportError: Naming the file and what is wrong.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    raw = _read_bytes(path, what)
    if not raw:
        raise ReportError(f"{what}: {path} is empty")
    try:
        table = pq.read_table(pa.BufferReader(raw))
    except (pa.ArrowException, OSError, ValueError) as error:
        detail = " ".join(str(error).split())[:200]
        raise ReportError(
            f"{what}: {path} is not a readable Parquet table ({detail}; was the run interrupted?)"
        ) from None
    return table.to_pandas()


def _log_path(run_dir: Path, what: str) -> Path:
    """The run directory's one log file (Parquet or CSV).

    Raises:
        ReportError: There is none, or there are both.
    """
    found = [run_dir / name for name in LOG_FILES if (run_dir / name).is_file()]
    if not found:
        raise ReportError(
            f"{what}: {run_dir / PARQUET_LOG_FILE} or {LOG_FILE} not found "
            f"(is {run_dir} a run directory?)"
        )
    if len(found) > 1:
        raise ReportError(
            f"{what}: {run_dir} holds both {' and '.join(LOG_FILES)}; keep the run's own log"
        )
    return found[0]


def _read_log_file(path: Path, what: str) -> pd.DataFrame:
    """A log table in the format its file name says."""
    if path.name == PARQUET_LOG_FILE:
        return _read_parquet(path, what)
    return _read_table(path, what)


def _read_table(path: Path, what: str) -> pd.DataFrame:
    """A CSV log table, refused when empty, cut mid-row or not a table.

    Raises:
        ReportError: Naming the file, the line and what is wrong.
    """
    text = _read_text(path, what)
    if not text.strip():
        raise ReportError(f"{what}: {path} is empty")
    if not text.endswith("\n"):
        last = text.count("\n") + 1
        raise ReportError(
            f"{what}: {path} is cut mid-row (line {last} has no end; was the run interrupted?)"
        )
    header_fields = text.partition("\n")[0].count(",") + 1
    for number, line in enumerate(text.splitlines()[1:], start=2):
        fields = line.count(",") + 1
        if fields != header_fields:
            raise ReportError(
                f"{what}: {path} line {number} has {fields} fields, the header {header_fields}; "
                "the log is cut or corrupted"
            )
    try:
        table = pd.read_csv(io.StringIO(text))
    except (pd.errors.ParserError, pd.errors.EmptyDataError, ValueError) as error:
        detail = " ".join(str(error).split())[:200]
        raise ReportError(f"{what}: {path} is not a CSV table ({detail})") from None
    return table


def read_summary(path: Path, what: str) -> dict[str, Any]:
    """A summary.json document, refused unless it is a JSON object.

    Raises:
        ReportError: Naming the file and what is wrong.
    """
    text = _read_text(path, what)
    try:
        document = json.loads(text)
    except json.JSONDecodeError as error:
        raise ReportError(
            f"{what}: {path} is not valid JSON ({error.msg}, line {error.lineno})"
        ) from None
    except RecursionError:
        raise ReportError(f"{what}: {path} is nested too deeply to be a summary") from None
    if not isinstance(document, dict):
        raise ReportError(
            f"{what}: {path} holds {type(document).__name__ if document is not None else 'null'}, "
            "not a JSON object"
        )
    return document


def read_run(run_dir: Path, name: str) -> RunData:
    """Read a run directory (log.parquet or log.csv, and summary.json) into validated run data.

    Args:
        run_dir: The run directory.
        name: What the run is to the caller (``run``, ``baseline``), used in messages.

    Raises:
        ReportError: A file is missing, the summary is not valid JSON, or the
            contents fail :meth:`RunData.from_frames`'s checks.
    """
    summary_path = run_dir / SUMMARY_FILE
    if not run_dir.is_dir():
        raise ReportError(f"{name}: {run_dir} is not a folder (give a run directory)")
    log_path = _log_path(run_dir, name)
    if not summary_path.is_file():
        raise ReportError(f"{name}: {summary_path} not found (is {run_dir} a run directory?)")
    summary = read_summary(summary_path, name)
    return RunData.from_frames(_read_log_file(log_path, name), summary, name=name)


def read_log(run_dir: Path) -> pd.DataFrame:
    """The log table of a run directory (either format), unvalidated (Figure 8 needs a few columns).

    Raises:
        ReportError: The directory has no log or both, or it is empty, cut or not a table.
    """
    path = _log_path(run_dir, str(run_dir))
    log = _read_log_file(path, str(run_dir))
    if "t" not in log.columns or not pd.api.types.is_numeric_dtype(log["t"]):
        raise ReportError(f"{path}: column t is missing or not numeric")
    return log


def actuator_limits(run: RunData, actuators: Path | None) -> dict[str, tuple[float, float]]:
    """Velocity [rad/s] and torque [N·m] limits per joint from actuators.yaml.

    Args:
        run: The run; its summary may name the robot's actuators.yaml.
        actuators: An actuators.yaml to use instead, or None.

    Returns:
        Joint name → (velocity limit, torque limit); empty if no table is known.

    Raises:
        RobotDescriptionError: The table is missing or malformed.
    """
    from ..robot.actuators import load_actuator_table

    path = actuators
    if path is None and run.summary.get("actuators"):
        path = Path(str(run.summary["actuators"]))
    if path is None:
        return {}
    table = load_actuator_table(path, [joint.name for joint in run.joints])
    return {a.joint_name: (a.velocity_limit_rad_s, a.torque_limit_Nm) for a in table.actuators}
