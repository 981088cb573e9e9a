"""What the command layer needs besides parsing: the error handler, signals, progress, checks.

:class:`Commands` is the one top-level handler of every command's errors: a
:class:`~runpattern.errors.RunpatternError` becomes its one line and exit 2,
anything unforeseen ``internal error: ...`` and exit 3 (``--debug`` prints the
traceback), SIGINT and SIGTERM (handled like SIGINT) exit 130 / 143. The rest
checks command options before any work (:func:`check_log_format`,
:func:`check_report_numbers`, :func:`read_check_reference`), shows progress
(:func:`progress_bar`) and renders what a command prints
(:func:`solution_table`, :func:`number`, :func:`sweep_outcome_counts`).
"""

from __future__ import annotations

import contextlib
import json
import math
import signal
import traceback
from collections.abc import Iterator
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, Any

import typer
from rich.console import Console
from rich.table import Table
from typer.core import TyperGroup
from typer.exceptions import TyperException

from .errors import OutputError, ReportError, RunpatternError

if TYPE_CHECKING:
    import pandas as pd

    from .outputs import LogFormat
    from .sim.loop import ProgressCallback

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_FAILED",
    "EXIT_INTERNAL_ERROR",
    "EXIT_SIGINT",
    "EXIT_SIGTERM",
    "Commands",
    "check_log_format",
    "check_report_numbers",
    "holder",
    "number",
    "progress_bar",
    "read_check_reference",
    "solution_table",
    "sweep_outcome_counts",
]

#: Exit status for bad input (same as typer's own usage errors).
EXIT_BAD_INPUT = 2
#: Exit status of a run that fell or a regression check that found moved values.
EXIT_FAILED = 1
#: Exit status of an unforeseen error (a bug): one line, the traceback with --debug.
EXIT_INTERNAL_ERROR = 3
#: Exit status after SIGINT (Ctrl-C) and SIGTERM: 128 + the signal's number, as a shell's.
EXIT_SIGINT = 128 + signal.SIGINT
EXIT_SIGTERM = 128 + signal.SIGTERM


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C's KeyboardInterrupt so every cleanup runs."""


def _raise_terminated(signum: int, frame: FrameType | None) -> None:
    raise _Terminated()


class Commands(TyperGroup):
    """The command group, with the one top-level handler of every command's errors."""

    def invoke(self, ctx: Any) -> Any:  # typer's vendored click Context
        """Run the command; turn errors and interrupts into one line and an exit status."""
        previous = signal.signal(signal.SIGTERM, _raise_terminated)
        try:
            return super().invoke(ctx)
        except (typer.Exit, typer.Abort, TyperException):  # usage errors, exits: typer's own
            raise
        except RunpatternError as error:
            typer.echo(f"error: {error}", err=True)
            raise typer.Exit(EXIT_BAD_INPUT) from None
        except KeyboardInterrupt as interrupt:
            terminated = isinstance(interrupt, _Terminated)
            name = "SIGTERM" if terminated else "SIGINT"
            typer.echo(f"interrupted ({name}); no output half-written", err=True)
            raise typer.Exit(EXIT_SIGTERM if terminated else EXIT_SIGINT) from None
        except Exception as error:  # the one place the unforeseen is caught
            if ctx.params.get("debug"):
                traceback.print_exc()
            summary = " ".join(str(error).split())[:300]
            typer.echo(
                f"internal error: {type(error).__name__}: {summary} "
                "(rerun with --debug for the traceback)",
                err=True,
            )
            raise typer.Exit(EXIT_INTERNAL_ERROR) from None
        finally:
            signal.signal(signal.SIGTERM, previous)


def holder(command: str) -> str:
    """Who holds an output's lock, for the message a second writer reads."""
    return f"runpattern {command}"


@contextlib.contextmanager
def progress_bar(
    quiet: bool, label: str, unit: str = "s", decimals: int = 1
) -> Iterator[ProgressCallback]:
    """A rich progress bar (simulated time, or cases); silent off a terminal or with --quiet.

    Args:
        quiet: Show nothing.
        label: The bar's label.
        unit: Unit of the progress shown, e.g. "s" (simulated time) or "cases".
        decimals: Decimals of the progress shown.

    Yields:
        A callback taking the progress and its total, in ``unit``.
    """
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    console = Console(stderr=True)
    columns = (
        TextColumn(label),
        BarColumn(),
        TextColumn(f"{{task.completed:.{decimals}f}}/{{task.total:.{decimals}f}} {unit}"),
    )
    with Progress(
        *columns, TimeRemainingColumn(), console=console, disable=quiet or not console.is_terminal
    ) as bar:
        task = bar.add_task(label, total=1.0)

        def update(t_s: float, duration_s: float) -> None:
            bar.update(task, completed=t_s, total=duration_s)

        yield update


def solution_table(summary: dict[str, object]) -> Table:
    """The solved gait's summary as a table of quantities and values, for the terminal."""
    title = {"run": "Running pattern (Kajita et al., sections 2.1–2.3)"}.get(
        str(summary.get("gait")), "Walking pattern (ZMP preview control)"
    )
    table = Table(title=title)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    for key, value in summary.items():
        if isinstance(value, float):
            text = f"{value:.6g}"
        elif isinstance(value, list):
            text = json.dumps(value, default=float)
        else:
            text = str(value)
        table.add_row(key, text)
    return table


def number(value: object) -> str:
    """A summary number for a one-line message (two decimals; n/a when undefined)."""
    return f"{value:.2f}" if isinstance(value, float) else "n/a"


def check_log_format(log_format: str) -> LogFormat:
    """The ``--log-format`` value as a :class:`~runpattern.outputs.LogFormat`.

    Raises:
        OutputError: Naming the option, its value and the valid choices.
    """
    from .outputs import LogFormat

    formats = [f.value for f in LogFormat]
    if log_format not in formats:
        raise OutputError(f"--log-format {log_format!r}: valid choices: {', '.join(formats)}")
    return LogFormat(log_format)


def sweep_outcome_counts(table: pd.DataFrame) -> tuple[int, int]:
    """How many of a sweep table's cases fell, and how many ended in an error.

    Args:
        table: The sweep table (one row per case × joint × quantity; ``case``,
            ``fell`` and ``error`` columns).
    """
    per_case = table.drop_duplicates("case")
    fell = int((per_case["fell"].astype(str).str.lower() == "true").sum())
    failed = int(per_case["error"].fillna("").astype(str).ne("").sum())
    return fell, failed


def check_report_numbers(
    rtol: float, window_start_s: float | None, window_end_s: float | None
) -> None:
    """Refuse a negative or non-finite --rtol and a non-finite or reversed window, before work.

    Args:
        rtol: The relative tolerance of ``--check``.
        window_start_s: The statistics window's start in [s], or None.
        window_end_s: The statistics window's end in [s], or None.

    Raises:
        ReportError: Naming the option and its value.
    """
    if not 0.0 <= rtol < math.inf:
        raise ReportError(f"--rtol = {rtol!r}: must be a finite number ≥ 0")
    for option, value in (("--window-start", window_start_s), ("--window-end", window_end_s)):
        if value is not None and not 0.0 <= value < math.inf:
            raise ReportError(f"{option} = {value!r}: must be a finite time ≥ 0 [s]")
    if window_start_s is not None and window_end_s is not None and window_end_s <= window_start_s:
        raise ReportError(
            f"--window-end = {window_end_s!r}: must be after --window-start = {window_start_s!r}"
        )


def read_check_reference(path: Path) -> Any:
    """The --check reference table, refused unless it is a requirements table of numbers.

    Raises:
        ReportError: Naming --check, the file, and the column or cell at fault.
    """
    import pandas as pd

    from .report import REQUIREMENT_COLUMNS, read_reference

    try:
        table = read_reference(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError, ValueError) as e:
        detail = " ".join(str(e).split())[:200]
        raise ReportError(f"--check {path}: not a requirements table ({detail})") from None
    except OSError as error:
        raise ReportError(f"--check {path}: cannot read ({error.strerror or error})") from None
    missing = [c for c in ("joint", "side", "quantity", "value") if c not in table.columns]
    if missing:
        raise ReportError(
            f"--check {path}: lacks the column(s) {', '.join(missing)} "
            f"(a requirements.csv has {', '.join(REQUIREMENT_COLUMNS)})"
        )
    values = pd.to_numeric(table["value"], errors="coerce")
    bad = values.isna() & table["value"].notna()
    if bad.any():
        row = int(bad.to_numpy().nonzero()[0][0])
        raise ReportError(
            f"--check {path}: value = {table['value'].iloc[row]!r} at row {row + 2} is not a number"
        )
    return table
