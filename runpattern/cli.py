"""Command-line interface: parse, call the library, write files. Nothing more.

Each command parses its arguments, calls one library function and writes what
it returns through :mod:`runpattern.outputs`. Exit codes: 0 success, 1 a run
that fell or a regression, 2 bad input (the message names the field and the
value; no traceback, no files written).
"""

from __future__ import annotations

import contextlib
import json
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.console import Console
from rich.table import Table

from .cli_robot import robot_app
from .errors import RunpatternError

if TYPE_CHECKING:
    from .sim.loop import ProgressCallback

__all__ = ["EXIT_BAD_INPUT", "EXIT_FAILED", "app", "main"]

#: Exit status for bad input (same as typer's own usage errors).
EXIT_BAD_INPUT = 2
#: Exit status of a run that fell or a regression check that found moved values.
EXIT_FAILED = 1

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="Running-pattern generation and actuator sizing for humanoid robots.",
    pretty_exceptions_enable=False,
)


app.add_typer(robot_app, name="robot")


@app.callback()
def _root() -> None:
    """runpattern: what must a humanoid's actuators deliver for it to run at a given speed?"""


def _fail(error: RunpatternError) -> typer.Exit:
    typer.echo(f"error: {error}", err=True)
    return typer.Exit(EXIT_BAD_INPUT)


@contextlib.contextmanager
def _progress_bar(quiet: bool, label: str, unit: str = "s") -> Iterator[ProgressCallback]:
    """A rich progress bar (simulated time, or cases); silent off a terminal or with --quiet."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    console = Console(stderr=True)
    columns = (
        TextColumn(label),
        BarColumn(),
        TextColumn(f"{{task.completed:.1f}}/{{task.total:.1f}} {unit}"),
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
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="print nothing but errors")] = False,
) -> None:
    """Solve the gait of SPEC (running: α, ω, k_ẋ and its stability); optionally write it."""
    from .spec import load_spec, resolve_robot_path

    joints = None
    try:
        gait_spec = load_spec(spec)
        robot_path = resolve_robot_path(gait_spec, spec)
        if out is not None and robot_path is not None:
            # The front of a simulation: the robot, the gait at its height, the IK of
            # the whole pattern (reach and joint limits checked).
            from .workflow import plan_simulation

            with _progress_bar(quiet, "inverse kinematics") as progress:
                plan = plan_simulation(gait_spec, spec, robot_path, progress)
            solution, joints = plan.solution, plan.trajectory
        else:
            solution = gait_spec.solve_gait()
    except RunpatternError as error:
        raise _fail(error) from None
    if out is not None:
        from .outputs import pattern_files, write_atomically

        write_atomically(out, pattern_files(solution, str(spec), joints))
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
) -> None:
    """Simulate SPEC's pattern on its robot in pybullet; write log.csv, summary.json, frames."""
    from .outputs import run_files, write_atomically
    from .spec import load_spec, resolve_robot_path
    from .workflow import (
        duration_s,
        plan_simulation,
        run_plan,
        snapshot_times_s,
        summary_document,
    )

    try:
        gait_spec = load_spec(spec, overrides or [])
        robot_path = resolve_robot_path(gait_spec, spec)
        with _progress_bar(quiet, "inverse kinematics") as ik_progress:
            plan = plan_simulation(gait_spec, spec, robot_path, ik_progress)
        with _progress_bar(quiet, f"simulating {spec.name}") as progress:
            result = run_plan(plan, progress)
    except RunpatternError as error:  # bad input, or a robot the controller cannot drive
        raise _fail(error) from None
    summary = summary_document(plan, result)
    frame_times_s, gif_times_s = snapshot_times_s(plan.run_settings, duration_s(plan))
    write_atomically(out, run_files(result, summary, frame_times_s, gif_times_s))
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
    out: Annotated[Path, typer.Option(help="folder for sweep.csv")],
    vary: Annotated[
        list[str], typer.Option(help="KEY=V1,V2,... e.g. gait.speed=1,2,3.3 (repeat: a grid)")
    ],
    simulate_cases: Annotated[
        bool, typer.Option("--simulate", help="also simulate every case (needs a robot)")
    ] = False,
    scheduler: Annotated[
        str | None, typer.Option(help="Dask scheduler address (tcp://host:8786) for a cluster")
    ] = None,
    workers: Annotated[int, typer.Option(help="local Dask worker processes; 0: no Dask")] = 0,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="no progress bar")] = False,
) -> None:
    """Solve (and --simulate) SPEC over a grid of overrides, serially or on Dask."""
    from .outputs import csv_bytes, write_atomically
    from .sweep import SWEEP_FLOAT_FORMAT, plan_sweep, run_sweep, sweep_table

    try:
        plan = plan_sweep(spec, vary)
        with _progress_bar(quiet, f"sweeping {len(plan.cases)} cases", unit="cases") as progress:
            rows = run_sweep(plan, simulate_cases, scheduler, workers, progress)
    except RunpatternError as error:  # bad input, or dask.distributed missing
        raise _fail(error) from None
    write_atomically(out, {"sweep.csv": csv_bytes(sweep_table(rows), SWEEP_FLOAT_FORMAT)})
    failed = [row for row in rows if row.get("error")]
    if not quiet:
        typer.echo(f"{len(rows)} cases, {len(failed)} with errors; wrote {out / 'sweep.csv'}")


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
    from .outputs import write_atomically
    from .report import build_report, read_reference

    try:
        run = read_run(run_dir, "run")
        built = build_report(
            run,
            read_run(baseline, "baseline"),
            allow_fallen=allow_fallen,
            window_start_s=window_start,
            window_end_s=window_end,
            limits=actuator_limits(run, actuators),
            reference=read_reference(check) if check is not None else None,
            rtol=rtol,
            strict=strict,
        )
    except RunpatternError as error:
        raise _fail(error) from None
    write_atomically(out, built.files)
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
    from .outputs import write_atomically
    from .report import figure8_png

    try:
        png = figure8_png(
            {
                "with landing modification": read_log(with_modification),
                "without landing modification": read_log(without_modification),
            }
        )
    except RunpatternError as error:
        raise _fail(error) from None
    write_atomically(out.parent, {out.name: png})


def main(argv: list[str] | None = None) -> None:
    """Entry point of the ``runpattern`` console script; callable from tests."""
    app(args=argv if argv is not None else sys.argv[1:], prog_name="runpattern")
