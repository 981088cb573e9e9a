"""Command-line interface: parse, call the library, write files. Nothing more.

Exit codes: 0 success, 1 a run that fell or a regression, 2 bad input (the
message names the field and the value; no traceback, no files written).
"""

from __future__ import annotations

import contextlib
import json
import sys
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.console import Console
from rich.table import Table

from .cli_robot import robot_app
from .errors import RunpatternError, SpecError

if TYPE_CHECKING:
    import pandas as pd

    from .analysis import RunData, StatsWindow
    from .kinematics.whole_body import JointTrajectory
    from .pattern.gaits import GaitSolution
    from .pattern.trajectory import Pattern
    from .robot.model import RobotModel
    from .sim.loop import ProgressCallback, SimulationResult
    from .spec import GaitSpec
    from .sweep import CaseFunction, Mapper, SweepCase

__all__ = ["app", "main"]

#: Exit status for bad input (same as typer's own usage errors).
EXIT_BAD_INPUT = 2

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
    from .pattern.gaits import solve_gait
    from .spec import load_spec, resolve_robot_path

    try:
        gait_spec = load_spec(spec)
        robot_path = resolve_robot_path(gait_spec, spec)
        robot = _load_robot(robot_path) if (out is not None and robot_path is not None) else None
        offset = robot.description.pendulum.height_offset_m if robot is not None else 0.0
        solution = solve_gait(gait_spec, height_offset_m=offset)
        joints = _joint_references(robot, solution.pattern, quiet) if robot is not None else None
    except RunpatternError as error:
        raise _fail(error) from None
    if out is not None:
        _write_pattern(out, solution, spec, joints)
    if as_json:
        typer.echo(json.dumps(solution.summary, default=float))
    elif not quiet:
        Console().print(_solution_table(solution.summary))


def _load_robot(path: Path) -> RobotModel:
    from .robot.model import RobotModel

    return RobotModel.load(path)


def _joint_references(robot: RobotModel, pattern: Pattern, quiet: bool) -> JointTrajectory:
    """IK of the whole pattern: checks reach and joint limits before any simulation."""
    from .kinematics.whole_body import WholeBodyKinematics

    with _progress_bar(quiet, "inverse kinematics") as progress:
        return WholeBodyKinematics(robot).solve(pattern, progress=progress)


def _write_pattern(
    out: Path, solution: GaitSolution, spec: Path, joints: JointTrajectory | None
) -> None:
    from .outputs import csv_bytes, json_bytes, png_bytes, write_atomically
    from .pattern.plot import pattern_figure, walking_figure
    from .pattern.table import PATTERN_CSV_FLOAT_FORMAT, pattern_frame
    from .pattern.trajectory import GaitKind

    pattern = solution.pattern
    if pattern.kind is GaitKind.WALK:
        figure = walking_figure(pattern, title=str(spec))
    else:
        figure = pattern_figure(pattern, solution.gravity_m_s2, title=str(spec))
    files = {
        "pattern.csv": csv_bytes(pattern_frame(pattern), PATTERN_CSV_FLOAT_FORMAT),
        "solution.json": json_bytes(solution.summary),
        "pattern.png": png_bytes(figure),
    }
    if joints is not None:
        from .kinematics.table import JOINTS_CSV_FLOAT_FORMAT, joints_frame

        files["joints.csv"] = csv_bytes(joints_frame(joints), JOINTS_CSV_FLOAT_FORMAT)
    write_atomically(out, files)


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
    from .sim.pipeline import (
        duration_s,
        plan_simulation,
        run_plan,
        snapshot_times_s,
        summary_document,
    )
    from .spec import resolve_robot_path

    try:
        gait_spec = _spec_with_overrides(spec, overrides or [])
        robot_path = resolve_robot_path(gait_spec, spec)
        with _progress_bar(quiet, "inverse kinematics") as ik_progress:
            plan = plan_simulation(gait_spec, spec, robot_path, ik_progress)
    except RunpatternError as error:
        raise _fail(error) from None
    try:
        with _progress_bar(quiet, f"simulating {spec.name}") as progress:
            result = run_plan(plan, progress)
    except RunpatternError as error:  # e.g. a robot the controller cannot drive
        raise _fail(error) from None
    summary = summary_document(plan, result)
    _write_run(out, result, summary, snapshot_times_s(plan.sim, duration_s(plan)))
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


def _spec_with_overrides(spec: Path, overrides: Sequence[str]) -> GaitSpec:
    """The spec file with ``KEY=VALUE`` overrides applied, validated as a whole."""
    from .spec import parse_spec, read_spec_document
    from .sweep import SweepCase, parse_value

    document = read_spec_document(spec)
    if not isinstance(document, dict):
        raise SpecError("<spec>", type(document).__name__, "the spec must be a YAML mapping")
    pairs = []
    for text in overrides:
        key, sep, value = text.partition("=")
        if not sep or not key:
            raise SpecError("--set", text, "expected KEY=VALUE, e.g. sim.friction=0.7")
        pairs.append((key.strip(), parse_value(value.strip())))
    return parse_spec(SweepCase(tuple(pairs)).apply(document))


def _number(value: object) -> str:
    """A summary number for a one-line message (two decimals; n/a when undefined)."""
    return f"{value:.2f}" if isinstance(value, float) else "n/a"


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


def _write_run(
    out: Path,
    result: SimulationResult,
    summary: dict[str, object],
    times_s: tuple[tuple[float, ...], tuple[float, ...]],
) -> None:
    import numpy as np

    from .outputs import csv_bytes, json_bytes, write_atomically
    from .sim.pipeline import GIF_FRAME_MS
    from .sim.recorder import LOG_FLOAT_FORMAT
    from .sim.snapshots import animated_gif, png_bytes

    files = {
        "log.csv": csv_bytes(result.log, LOG_FLOAT_FORMAT),
        "summary.json": json_bytes(summary),
    }
    frame_times, gif_times = (set(np.round(times, 6)) for times in times_s)
    frames = [s for s in result.snapshots if round(s.time_s, 6) in frame_times]
    gif = [s for s in result.snapshots if round(s.time_s, 6) in gif_times]
    for k, snapshot in enumerate(frames):
        files[f"frames/frame_{k:02d}_t{snapshot.time_s:07.3f}s.png"] = png_bytes(snapshot)
    if gif:
        files["run.gif"] = animated_gif(gif, GIF_FRAME_MS)
    write_atomically(out, files)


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
    import pandas as pd

    from .outputs import csv_bytes, write_atomically
    from .spec import read_spec_document
    from .sweep import check_cases, expand_grid, parse_vary, sweep_rows

    try:
        document = read_spec_document(spec)
        if not isinstance(document, dict):
            raise SpecError("<spec>", type(document).__name__, "the spec must be a YAML mapping")
        cases = expand_grid([parse_vary(text) for text in vary])
        check_cases(document, cases)
    except RunpatternError as error:
        raise _fail(error) from None
    with _progress_bar(quiet, f"sweeping {len(cases)} cases", unit="cases") as progress:
        mapper = _case_mapper(scheduler, workers, progress)
        rows = sweep_rows(document, cases, spec, simulate_cases, mapper)
    write_atomically(out, {"sweep.csv": csv_bytes(pd.DataFrame(rows), REQUIREMENTS_FLOAT_FORMAT)})
    failed = [row for row in rows if row.get("error")]
    if not quiet:
        typer.echo(f"{len(rows)} cases, {len(failed)} with errors; wrote {out / 'sweep.csv'}")


def _case_mapper(scheduler: str | None, workers: int, progress: ProgressCallback) -> Mapper:
    """Serial map in this process, or Dask (a remote scheduler or a local cluster)."""
    if scheduler is None and workers == 0:

        def serial(function: CaseFunction, cases: Sequence[SweepCase]) -> list[dict[str, object]]:
            rows = []
            for k, case in enumerate(cases):
                rows.append(function(case))
                progress(k + 1, len(cases))
            return rows

        return serial

    def on_dask(function: CaseFunction, cases: Sequence[SweepCase]) -> list[dict[str, object]]:
        from .sweep import import_dask_distributed

        distributed = import_dask_distributed()
        if scheduler is not None:
            client = distributed.Client(scheduler)
        else:
            cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1)
            client = distributed.Client(cluster)
        with client:
            futures = client.map(function, list(cases), pure=False)
            for done, _ in enumerate(distributed.as_completed(futures), start=1):
                progress(done, len(cases))
            return list(client.gather(futures))

    return on_dask


#: Exit status of a run that fell or a regression check that found moved values.
EXIT_FAILED = 1
#: Float format of requirements.csv: 6 significant digits, far finer than any rtol.
REQUIREMENTS_FLOAT_FORMAT = "%.6g"


def _read_run(run_dir: Path, name: str) -> RunData:
    """Read a run directory (log.csv + summary.json) into validated run data."""
    import pandas as pd

    from .analysis import RunData
    from .errors import ReportError

    log_path, summary_path = run_dir / "log.csv", run_dir / "summary.json"
    for path in (log_path, summary_path):
        if not path.is_file():
            raise ReportError(f"{name}: {path} not found (is {run_dir} a run directory?)")
    try:
        summary = json.loads(summary_path.read_text())
    except json.JSONDecodeError as error:
        raise ReportError(f"{name}: {summary_path} is not valid JSON ({error.msg})") from None
    return RunData.from_frames(pd.read_csv(log_path), summary, name=name)


def _actuator_limits(run: RunData, actuators: Path | None) -> dict[str, tuple[float, float]]:
    """Velocity and torque limits per joint from actuators.yaml (empty if none is known)."""
    from .robot.actuators import load_actuator_table

    path = actuators
    if path is None and run.summary.get("actuators"):
        path = Path(str(run.summary["actuators"]))
    if path is None:
        return {}
    table = load_actuator_table(path, [joint.name for joint in run.joints])
    return {a.joint_name: (a.velocity_limit_rad_s, a.torque_limit_Nm) for a in table.actuators}


@app.command()
def report(
    run_dir: Annotated[Path, typer.Argument(help="run directory of a running simulation")],
    baseline: Annotated[Path, typer.Option(help="run directory of the walking baseline")],
    out: Annotated[Path, typer.Option(help="write the report here")],
    check: Annotated[
        Path | None, typer.Option(help="reference requirements.csv to compare against")
    ] = None,
    rtol: Annotated[float, typer.Option(help="relative tolerance of --check")] = 0.05,
    allow_fallen: Annotated[
        bool, typer.Option(help="report a fallen run, labelled as such")
    ] = False,
    window_start: Annotated[float | None, typer.Option(help="statistics window start [s]")] = None,
    window_end: Annotated[float | None, typer.Option(help="statistics window end [s]")] = None,
    actuators: Annotated[Path | None, typer.Option(help="actuators.yaml for the limits")] = None,
) -> None:
    """Actuator requirements of RUN_DIR against --baseline: Tables 2–4, Figures 10, 12–14."""
    from .analysis import steady_state_window
    from .outputs import csv_bytes, png_bytes, write_atomically
    from .report import (
        check_inputs,
        compare_to_reference,
        joint_figure,
        report_markdown,
        requirements_table,
        speed_figure,
        torque_speed_figure,
    )

    try:
        run = _read_run(run_dir, "run")
        base = _read_run(baseline, "baseline")
        check_inputs(run, base, allow_fallen=allow_fallen)
        override = None
        if window_start is not None or window_end is not None:
            override = (window_start or 0.0, window_end if window_end is not None else float("inf"))
        window_run = steady_state_window(run, override)
        window_base = steady_state_window(base)
        table = requirements_table(run, base, window_run, window_base, allow_fallen=allow_fallen)
        limits = _actuator_limits(run, actuators)
        reference = _read_reference(check) if check is not None else None
    except RunpatternError as error:
        raise _fail(error) from None
    files = {
        "requirements.csv": csv_bytes(table, REQUIREMENTS_FLOAT_FORMAT),
        "report.md": report_markdown(table, run, base, window_run, window_base).encode(),
        "speed.png": png_bytes(speed_figure(run, window_run)),
        "joint_speed.png": png_bytes(joint_figure(run, "speed", _plot_range(window_run))),
        "joint_torque.png": png_bytes(joint_figure(run, "torque", _plot_range(window_run))),
        "joint_power.png": png_bytes(joint_figure(run, "power", _plot_range(window_run))),
        "torque_speed.png": png_bytes(torque_speed_figure(run, limits, window_run)),
    }
    write_atomically(out, files)
    if reference is not None:
        result = compare_to_reference(table, reference, rtol)
        if not result.ok:
            typer.echo(result.describe(), err=True)
            raise typer.Exit(EXIT_FAILED)
        typer.echo(f"check: every requirement within rtol = {rtol} of {check}")


@app.command()
def figure8(
    with_modification: Annotated[Path, typer.Argument(help="run dir, landing modification on")],
    without_modification: Annotated[Path, typer.Argument(help="run dir, landing modification off")],
    out: Annotated[Path, typer.Option(help="PNG file to write")],
) -> None:
    """Figure 8 analog: vertical height and leg length at zero speed, with and without Fig. 9."""
    import pandas as pd

    from .errors import ReportError
    from .outputs import png_bytes, write_atomically
    from .report import landing_figure

    logs = {}
    try:
        for label, run_dir in (
            ("with landing modification", with_modification),
            ("without landing modification", without_modification),
        ):
            if not (run_dir / "log.csv").is_file():
                raise ReportError(f"{run_dir / 'log.csv'} not found")
            logs[label] = pd.read_csv(run_dir / "log.csv")
        figure = landing_figure(logs)
    except RunpatternError as error:
        raise _fail(error) from None
    write_atomically(out.parent, {out.name: png_bytes(figure)})


#: Length of the Figures 12–14 plots: two strides of the steady window, in [s].
JOINT_PLOT_LENGTH_S = 1.2


def _plot_range(window: StatsWindow) -> tuple[float, float]:
    """The first JOINT_PLOT_LENGTH_S seconds of the statistics window (as the paper shows)."""
    return (window.start_s, min(window.end_s, window.start_s + JOINT_PLOT_LENGTH_S))


def _read_reference(path: Path) -> pd.DataFrame:
    import pandas as pd

    from .errors import ReportError

    if not path.is_file():
        raise ReportError(f"--check: reference {path} not found")
    return pd.read_csv(path)


def main(argv: list[str] | None = None) -> None:
    """Entry point of the ``runpattern`` console script; callable from tests."""
    app(args=argv if argv is not None else sys.argv[1:], prog_name="runpattern")
