"""Command-line interface: parse, call the library, write files. Nothing more.

Each command checks its ``--out`` (:mod:`runpattern.outputs`) and its inputs
before any work, takes the output's lock, calls one library function and writes
what it returns as a whole. Exit codes: 0 success, 1 a run that fell or a
regression, 2 bad input (one line naming the field and the value; no
traceback, no files written), 3 an internal error (one line; ``--debug``
prints the traceback), 130 / 143 interrupted by SIGINT / SIGTERM (``--out``
holds its old folder, or the new one if the swap had begun, never a mix;
temporaries removed).

The top-level error handler, the signal handling, the progress bars and the
checks of command options live in :mod:`runpattern.cli_support`.
"""

from __future__ import annotations

import contextlib
import json
import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from .cli_robot import robot_app
from .cli_support import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_INTERNAL_ERROR,
    EXIT_SIGINT,
    EXIT_SIGTERM,
    Commands,
    check_log_format,
    check_report_numbers,
    holder,
    number,
    progress_bar,
    read_check_reference,
    solution_table,
    sweep_outcome_counts,
)

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_FAILED",
    "EXIT_INTERNAL_ERROR",
    "EXIT_SIGINT",
    "EXIT_SIGTERM",
    "app",
    "main",
]

app = typer.Typer(
    cls=Commands,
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

            stack.enter_context(output_lock(out, holder("solve")))
        if out is not None and robot_path is not None:
            # The front of a simulation: the robot, the gait at its height, the IK of
            # the whole pattern (reach and joint limits checked).
            from .workflow import plan_simulation

            with progress_bar(quiet, "inverse kinematics") as progress:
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
        Console().print(solution_table(solution.summary))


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
    from .outputs import RUN_FOLDER, check_output_folder, output_lock, replace_folder, run_files
    from .spec import load_spec, resolve_robot_path

    log_file_format = check_log_format(log_format)
    check_output_folder(out, RUN_FOLDER)
    gait_spec = load_spec(spec, overrides or [])
    robot_path = resolve_robot_path(gait_spec, spec)
    with output_lock(out, holder("simulate")):  # before the simulator's slow imports
        from .workflow import (
            duration_s,
            plan_simulation,
            run_plan,
            snapshot_times_s,
            summary_document,
        )

        with progress_bar(quiet, "inverse kinematics") as ik_progress:
            plan = plan_simulation(gait_spec, spec, robot_path, ik_progress)
        with progress_bar(quiet, f"simulating {spec.name}") as progress:
            result = run_plan(plan, progress)
        summary = summary_document(plan, result)
        frame_times_s, gif_times_s = snapshot_times_s(plan.run_settings, duration_s(plan))
        files = run_files(result, summary, frame_times_s, gif_times_s, log_file_format)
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
            f"ran {summary['steps']} steps at {number(summary['mean_speed_m_s'])} m/s "
            f"(planned {number(summary['planned_speed_m_s'])} m/s, mode {summary['mode']}); "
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
    with output_lock(out, holder("sweep")):
        done = finished_case_ids(plan, simulate_cases, cases_dir)

        def write_case(result: CaseResult) -> None:
            replace_folder(cases_dir / result.case_id, CASE_FOLDER, result.files)

        label = f"sweeping {len(plan.cases)} cases"
        with progress_bar(quiet, label, unit="cases", decimals=0) as progress:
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
    fell, failed = sweep_outcome_counts(table)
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
    check_report_numbers(rtol, window_start, window_end)
    reference = read_check_reference(check) if check is not None else None
    with output_lock(out, holder("report")):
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
    with output_lock(out, holder("figure8")):
        png = figure8_png(
            {
                "with landing modification": read_log(with_modification),
                "without landing modification": read_log(without_modification),
            }
        )
        write_file_atomically(out, png)


def main(argv: list[str] | None = None) -> None:
    """Entry point of the ``runpattern`` console script; callable from tests."""
    app(args=argv if argv is not None else sys.argv[1:], prog_name="runpattern")
