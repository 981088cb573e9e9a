"""``runpattern robot check`` and ``robot init``: parse, call the library, print or write.

Exit codes as the main CLI: 0 success, 2 bad input (one line naming the key or
the option and the value; no traceback, no file written).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from .errors import RunpatternError

__all__ = ["robot_app"]

#: Exit status for bad input (same as the main CLI and typer's usage errors).
EXIT_BAD_INPUT = 2
#: Simulation step at which ``robot check`` checks the gains by default, in [s].
DEFAULT_DT_S = 1e-3

robot_app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="Inspect a robot.yaml, or write a first one from a URDF.",
    pretty_exceptions_enable=False,
)


def _fail(message: str) -> typer.Exit:
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(EXIT_BAD_INPUT)


@robot_app.command("check")
def check(
    robot_yaml: Annotated[Path, typer.Argument(help="The robot.yaml to check.")],
    dt: Annotated[
        float, typer.Option("--dt", help="Simulation step [s] at which the gains are checked.")
    ] = DEFAULT_DT_S,
) -> None:
    """Mass, height, leg chains and roles, soles, IK, reachable l0 and derived gains."""
    from .robot.check import check_robot, render_robot_report

    if not (math.isfinite(dt) and dt > 0.0):
        raise _fail(f"--dt = {dt!r}: must be a positive finite step in seconds")
    try:
        report = check_robot(robot_yaml, dt_s=dt)
    except RunpatternError as error:
        raise _fail(str(error)) from None
    typer.echo(render_robot_report(report), nl=False)


@robot_app.command("init")
def init(
    urdf: Annotated[Path, typer.Argument(help="The URDF to describe.")],
    out: Annotated[Path, typer.Option("--out", help="Where to write the robot.yaml.")],
    leg_length: Annotated[
        float | None,
        typer.Option("--leg-length", help="Neutral leg length l0 [m] of the nominal stance."),
    ] = None,
) -> None:
    """Write a first robot.yaml from the URDF's kinematic tree, for you to edit."""
    from .outputs import check_output_file, output_lock, write_file_atomically
    from .robot.init import init_robot_yaml

    if leg_length is not None and not (math.isfinite(leg_length) and leg_length > 0.0):
        raise _fail(f"--leg-length = {leg_length!r}: must be a positive finite length in metres")
    try:
        check_output_file(out)
        with output_lock(out, "runpattern robot init"):
            text = init_robot_yaml(urdf, leg_length, out)
            write_file_atomically(out, text.encode())
    except RunpatternError as error:
        raise _fail(str(error)) from None
    typer.echo(f"wrote {out}")
