"""robot.yaml and URDF faults, and the top-level handler of the unforeseen."""

from __future__ import annotations

import re
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
import yaml
from typer.testing import Result

import runpattern.spec
from runpattern.cli import EXIT_INTERNAL_ERROR

Invoke = Callable[..., Result]
Refused = Callable[..., str]
ROBOT_DIR = Path(__file__).resolve().parents[2] / "robots" / "hrp1"


@pytest.fixture
def robot_copy(tmp_path: Path) -> Path:
    """A copy of the HRP1 robot folder (robot.yaml, URDF, actuators.yaml) to break."""
    folder = tmp_path / "robot"
    shutil.copytree(ROBOT_DIR, folder, ignore=shutil.ignore_patterns("*.py", "*.md"))
    return folder / "robot.yaml"


def _simulate(cli: Invoke, write_spec: Callable[..., Path], robot: Path, out: Path) -> Result:
    spec = write_spec(robot=str(robot), **{"sim.duration": 0.05})
    return cli("simulate", str(spec), "--out", str(out), "-q")


def _edit_yaml(path: Path, change: Callable[[dict], None]) -> None:
    document = yaml.safe_load(path.read_text())
    change(document)
    path.write_text(yaml.safe_dump(document))


@pytest.mark.parametrize(
    ("change", "needles"),
    [
        (lambda doc: doc.pop("legs"), ("robot.yaml", "legs", "required key is missing")),
        (lambda doc: doc["legs"].pop("right"), ("legs.right", "missing")),
        (lambda doc: doc.update(stance="wide"), ("stance",)),
        (lambda doc: doc.update(colour="red"), ("colour", "unknown key")),
        (lambda doc: doc.update(urdf="nowhere.urdf"), ("urdf", "file not found")),
    ],
    ids=["no legs", "no right leg", "stance a string", "unknown key", "missing urdf"],
)
def test_a_broken_robot_yaml_is_one_line(
    change: Callable[[dict], None],
    needles: tuple[str, ...],
    robot_copy: Path,
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
) -> None:
    _edit_yaml(robot_copy, change)
    out = tmp_path / "run"
    refused(_simulate(cli, write_spec, robot_copy, out), 2, *needles)
    assert not out.exists()


@pytest.mark.parametrize(
    ("text", "needles"),
    [
        ("name: x\nlegs: [\n", ("robot.yaml", "not valid YAML", "line")),
        ("- just\n- a list\n", ("robot.yaml", "must be a YAML mapping")),
    ],
)
def test_robot_yaml_that_is_not_a_description(
    text: str,
    needles: tuple[str, ...],
    robot_copy: Path,
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
) -> None:
    robot_copy.write_text(text)
    refused(_simulate(cli, write_spec, robot_copy, tmp_path / "run"), 2, *needles)


@pytest.mark.parametrize(
    ("edit", "needles"),
    [
        (lambda urdf: "<robot name='x'><link", ("urdf", "not valid URDF XML")),
        (lambda urdf: re.sub(r'<mass value="[^"]*"', '<mass value="0"', urdf), ("urdf", "mass")),
        (lambda urdf: urdf.replace('<mass value="12.0"', '<mass value="heavy"'), ("'heavy'",)),
        (lambda urdf: urdf.replace('<mass value="12.0"', '<mass value="-12.0"'), ("'-12.0'",)),
    ],
    ids=["unparsable", "all-zero mass", "text mass", "negative mass"],
)
def test_a_broken_urdf_names_the_urdf_key(
    edit: Callable[[str], str],
    needles: tuple[str, ...],
    robot_copy: Path,
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
) -> None:
    urdf = robot_copy.parent / "hrp1.urdf"
    urdf.write_text(edit(urdf.read_text()))
    out = tmp_path / "run"
    refused(_simulate(cli, write_spec, robot_copy, out), 2, *needles)
    assert not out.exists()


def test_an_unforeseen_error_is_one_line_and_exit_3(
    tmp_path: Path,
    cli: Invoke,
    refused: Refused,
    write_spec: Callable[..., Path],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def broken(problem: object) -> object:
        raise ZeroDivisionError("a bug deep in the numerics")

    monkeypatch.setattr(runpattern.spec, "solve_problem", broken)
    out = tmp_path / "pattern"
    result = cli("solve", str(write_spec()), "--out", str(out))
    assert EXIT_INTERNAL_ERROR == 3
    refused(result, 3, "internal error: ZeroDivisionError", "rerun with --debug")
    assert not out.exists()
    debug = cli("--debug", "solve", str(write_spec()))
    assert debug.exit_code == 3
    assert "Traceback" in debug.stderr and "a bug deep in the numerics" in debug.stderr


def test_a_runpattern_error_is_exit_2(
    tmp_path: Path, cli: Invoke, refused: Refused, write_spec: Callable[..., Path]
) -> None:
    refused(cli("solve", str(tmp_path / "missing.yaml")), 2, "missing.yaml", "cannot read")


@pytest.mark.parametrize(
    "args",
    [
        ["solve"],
        ["solve", "x.yaml", "--bogus"],
        ["report", "run"],
        ["sweep", "s.yaml", "--workers", "two"],
    ],
)
def test_usage_errors_stay_typers_exit_2(args: list[str], cli: Invoke) -> None:
    result = cli(*args)
    assert result.exit_code == 2
    assert "internal error" not in result.output and "Traceback" not in result.output
