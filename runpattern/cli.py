"""Command-line interface: parse, call the library, write files. Nothing more.

Each command checks its ``--out`` (:mod:`runpattern.outputs`) and its inputs
before any work, takes the output's lock, calls one library function and writes
what it returns as a whole. Exit codes: 0 success, 1 a run that fell or a
regression, 2 bad input (one line naming the field and the value; no
traceback, no files written), 3 an internal error (one line; ``--debug``
prints the traceback), 130 / 143 interrupted by SIGINT / SIGTERM (``--out``
holds its old folder, or the new one if the swap had begun, never a mix;
temporaries removed).

One handler (:class:`_Commands`) turns every :class:`RunpatternError` into its
one line, and anything unforeseen into ``internal error: ...``; SIGTERM is
handled like SIGINT.
"""

from __future__ import annotations

import contextlib
import json
import math
import signal
import sys
import traceback
from collections.abc import Iterator
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.console import Console
from rich.table import Table
from typer.core import TyperGroup
from typer.exceptions import TyperException

from .cli_robot import robot_app
from .errors import ReportError, RunpatternError

if TYPE_CHECKING:
    from .sim.loop import ProgressCallback

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_FAILED",
    "EXIT_INTERNAL_ERROR",
    "EXIT_SIGINT",
    "EXIT_SIGTERM",
    "app",
    "main",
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


class _Commands(TyperGroup):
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


app = typer.Typer(
    cls=_Commands,
    add_completion=False,
    no_args_is_help=True,
    help="Running-pattern generation and actuator sizing for humanoid robots.",
    pretty_exceptions_enable=False,
)


app.add_typer(robot_app, name="robot")


@app.callback()
def _root(
    debug: Annotated[
        bool, typer.Option("--debug", help="print the traceback of an internal error")
    ] = False,
) -> None:
    """runpattern: what must a humanoid's actuators deliver for it to run at a given speed?"""


def _holder(command: str) -> str:
    """Who holds an output's lock, for the message a second writer reads."""
    return f"runpattern {command}"


@contextlib.contextmanager
def _progress_bar(
    quiet: bool, label: str, unit: str = "s", decimals: int = 1
) -> Iterator[ProgressCallback]:
    """A rich progress bar (simulated time, or cases); silent off a terminal or with --quiet."""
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


def _solution_table(summary: dict[str, object]) -> Table:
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


def _number(value: object) -> str:
    """A summary number for a one-line message (two decimals; n/a when undefined)."""
    return f"{value:.2f}" if isinstance(value, float) else "n/a"


@app.command()
def solve(
    spec: Annotated[Path, typer.Argument(help="gait spec (YAML)")],
    out: Annotated[
        Path | None,
        typer.Option(help="write pattern.csv, pattern.png (and joints.csv with a robot) here"),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="print one JSON object")] = False,
    overrides: Annotated[
        list[str] | None,
        typer.Option("--set", help="KEY=VALUE over the spec, e.g. gait.speed=2"),
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="print nothing but errors")] = False,
) -> None:
    """Solve the gait of SPEC (running: α, ω, k_ẋ and its stability); optionally write it."""
    from .spec import load_spec, resolve_robot_path

    if out is not None:
        from .outputs import PATTERN_FOLDER, check_output_folder

        check_output_folder(out, PATTERN_FOLDER)
    joints = None
    gait_spec = load_spec(spec, overrides or [])
    robot_path = resolve_robot_path(gait_spec, spec)
    with contextlib.ExitStack() as stack:
        if out is not None:
            from .outputs import output_lock

            stack.enter_context(output_lock(out, _holder("solve")))
        if out is not None and robot_path is not None:
            # The front of a simulation: the robot, the gait at its height, the IK of
            # the whole pattern (reach and joint limits checked).
            from .workflow import plan_simulation

            with _progress_bar(quiet, "inverse kinematics") as progress:
                plan = plan_simulation(gait_spec, spec, robot_path, progress)
            solution, joints = plan.solution, plan.trajectory
        else:
            solution = gait_spec.solve_gait()
        if out is not None:
            from .outputs import PATTERN_FOLDER, pattern_files, replace_folder

            replace_folder(out, PATTERN_FOLDER, pattern_files(solution, str(spec), joints))
    if as_json:
        typer.echo(json.dumps(solution.summary, default=float))
    elif not quiet:
        Console().print(_solution_table(solution.summary))


@app.command()
def simulate(
    spec: Annotated[Path, typer.Argument(help="gait spec (YAML) naming a robot")],
    out: Annotated[Path, typer.Option(help="run directory to write, e.g. runs/NAME")],
    overrides: Annotated[
        list[str] | None,
        typer.Option("--set", help="KEY=VALUE over the spec, e.g. sim.landing_modification=false"),
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress bar")] = False,
    log_format: Annotated[
        str, typer.Option("--log-format", help="log file: parquet (log.parquet) or csv (log.csv)")
    ] = "parquet",
) -> None:
    """Simulate SPEC's pattern on its robot in pybullet; write the log, summary.json, frames."""
    from .outputs import (
        RUN_FOLDER,
        LogFormat,
        check_output_folder,
        output_lock,
        replace_folder,
        run_files,
    )
    from .spec import load_spec, resolve_robot_path

    formats = [f.value for f in LogFormat]
    if log_format not in formats:
        from .errors import OutputError

        raise OutputError(f"--log-format {log_format!r}: valid choices: {', '.join(formats)}")
    check_output_folder(out, RUN_FOLDER)
    gait_spec = load_spec(spec, overrides or [])
    robot_path = resolve_robot_path(gait_spec, spec)
    with output_lock(out, _holder("simulate")):  # before the simulator's slow imports
        from .workflow import (
            duration_s,
            plan_simulation,
            run_plan,
            snapshot_times_s,
            summary_document,
        )

        with _progress_bar(quiet, "inverse kinematics") as ik_progress:
            plan = plan_simulation(gait_spec, spec, robot_path, ik_progress)
        with _progress_bar(quiet, f"simulating {spec.name}") as progress:
            result = run_plan(plan, progress)
        summary = summary_document(plan, result)
        frame_times_s, gif_times_s = snapshot_times_s(plan.run_settings, duration_s(plan))
        files = run_files(result, summary, frame_times_s, gif_times_s, LogFormat(log_format))
        replace_folder(out, RUN_FOLDER, files)
    if result.fall is not None:
        fall = result.fall
        typer.echo(
            f"fell at t = {fall.time_s:.3f} s ({fall.reason.value}: {fall.detail}); "
            f"log kept in {out}",
            err=True,
        )
        raise typer.Exit(EXIT_FAILED)
    if not quiet:
        typer.echo(
            f"ran {summary['steps']} steps at {_number(summary['mean_speed_m_s'])} m/s "
            f"(planned {_number(summary['planned_speed_m_s'])} m/s, mode {summary['mode']}); "
            f"wrote {out}"
        )


@app.command()
def sweep(
    spec: Annotated[Path, typer.Argument(help="base gait spec (YAML)")],
    out: Annotated[Path, typer.Option(help="folder for sweep.csv, the figures and cases/")],
    vary: Annotated[
        list[str], typer.Option(help="KEY=V1,V2,... e.g. gait.speed=1,2,3.3 (repeat: a grid)")
    ],
    simulate_cases: Annotated[
        bool, typer.Option("--simulate", help="also simulate every case (needs a robot)")
    ] = False,
    overrides: Annotated[
        list[str] | None,
        typer.Option("--set", help="KEY=VALUE over the base spec, e.g. pattern.hold_steps=16"),
    ] = None,
    scheduler: Annotated[
        str | None, typer.Option(help="Dask scheduler address (tcp://host:8786) for a cluster")
    ] = None,
    workers: Annotated[
        int | None, typer.Option(help="local Dask worker processes (default: serial, no Dask)")
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress bar")] = False,
) -> None:
    """Solve (and --simulate) SPEC over a grid of overrides, serially or on Dask; resumable.

    Each finished case is written to OUT/cases/<case-id>/ at once; a rerun of the
    same command skips the finished cases. OUT gets sweep.csv (one row per case ×
    joint × quantity), requirements.csv (the envelope over the cases that ran) and
    the figures.
    """
    from .outputs import SWEEP_FOLDER, check_output_folder, output_lock, replace_folder
    from .sweep import (
        CASE_FOLDER,
        CASES_FOLDER,
        CaseResult,
        actuator_limits,
        check_executor,
        finished_case_ids,
        plan_sweep,
        run_sweep,
        sweep_table,
    )

    check_output_folder(out, SWEEP_FOLDER)
    plan = plan_sweep(spec, vary, overrides or [])
    check_executor(scheduler, workers)
    cases_dir = out / CASES_FOLDER
    with output_lock(out, _holder("sweep")):
        done = finished_case_ids(plan, simulate_cases, cases_dir)

        def write_case(result: CaseResult) -> None:
            replace_folder(cases_dir / result.case_id, CASE_FOLDER, result.files)

        label = f"sweeping {len(plan.cases)} cases"
        with _progress_bar(quiet, label, unit="cases", decimals=0) as progress:
            ran = run_sweep(
                plan,
                simulate_cases,
                write_case,
                scheduler=scheduler,
                workers=workers,
                skip=done,
                progress=progress,
            )
        from .report.sweep import sweep_files

        table = sweep_table(plan, cases_dir)
        files = sweep_files(table, plan.keys, actuator_limits(plan, cases_dir))
        replace_folder(out, SWEEP_FOLDER, files)
    per_case = table.drop_duplicates("case")
    fell = int((per_case["fell"].astype(str).str.lower() == "true").sum())
    failed = int(per_case["error"].fillna("").astype(str).ne("").sum())
    if not quiet:
        typer.echo(
            f"{len(plan.cases)} cases ({ran} run, {len(plan.cases) - ran} already done), "
            f"{fell} fell, {failed} with errors; wrote {out / 'sweep.csv'}"
        )


@app.command()
def report(
    run_dir: Annotated[Path, typer.Argument(help="run directory of a running simulation")],
    baseline: Annotated[Path, typer.Option(help="run directory of the walking baseline")],
    out: Annotated[Path, typer.Option(help="write the report here")],
    check: Annotated[
        Path | None, typer.Option(help="reference requirements.csv to compare against")
    ] = None,
    rtol: Annotated[float, typer.Option(help="relative tolerance of --check")] = 0.05,
    strict: Annotated[
        bool, typer.Option(help="--check fails on rows the reference lacks (else: listed as new)")
    ] = False,
    allow_fallen: Annotated[
        bool, typer.Option(help="report a fallen run, labelled as such")
    ] = False,
    window_start: Annotated[float | None, typer.Option(help="statistics window start [s]")] = None,
    window_end: Annotated[float | None, typer.Option(help="statistics window end [s]")] = None,
    actuators: Annotated[Path | None, typer.Option(help="actuators.yaml for the limits")] = None,
) -> None:
    """Actuator requirements of RUN_DIR against --baseline: Tables 2–4, Figures 10, 12–14."""
    from .analysis import actuator_limits, read_run
    from .outputs import REPORT_FOLDER, check_output_folder, output_lock, replace_folder
    from .report import build_report

    check_output_folder(out, REPORT_FOLDER)
    _check_report_numbers(rtol, window_start, window_end)
    reference = _read_check_reference(check) if check is not None else None
    with output_lock(out, _holder("report")):
        run = read_run(run_dir, "run")
        built = build_report(
            run,
            read_run(baseline, "baseline"),
            allow_fallen=allow_fallen,
            window_start_s=window_start,
            window_end_s=window_end,
            limits=actuator_limits(run, actuators),
            reference=reference,
            rtol=rtol,
            strict=strict,
        )
        replace_folder(out, REPORT_FOLDER, built.files)
    if built.regression is not None:
        if not built.regression.ok:
            typer.echo(built.regression.describe(), err=True)
            raise typer.Exit(EXIT_FAILED)
        typer.echo(f"check against {check}: {built.regression.describe()}")


@app.command()
def figure8(
    with_modification: Annotated[Path, typer.Argument(help="run dir, landing modification on")],
    without_modification: Annotated[Path, typer.Argument(help="run dir, landing modification off")],
    out: Annotated[Path, typer.Option(help="PNG file to write")],
) -> None:
    """Figure 8 analog: vertical height and leg length at zero speed, with and without Fig. 9."""
    from .analysis import read_log
    from .outputs import check_output_file, output_lock, write_file_atomically
    from .report import figure8_png

    check_output_file(out)
    with output_lock(out, _holder("figure8")):
        png = figure8_png(
            {
                "with landing modification": read_log(with_modification),
                "without landing modification": read_log(without_modification),
            }
        )
        write_file_atomically(out, png)


def _check_report_numbers(
    rtol: float, window_start_s: float | None, window_end_s: float | None
) -> None:
    """Refuse a negative or non-finite --rtol and a non-finite or reversed window, before work.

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


def _read_check_reference(path: Path) -> Any:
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


def main(argv: list[str] | None = None) -> None:
    """Entry point of the ``runpattern`` console script; callable from tests."""
    app(args=argv if argv is not None else sys.argv[1:], prog_name="runpattern")
