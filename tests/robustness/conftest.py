"""Fixtures of the hostile-input corpus: a CLI runner that checks the one-line contract.

Every refusal is checked alike (:func:`refused`): the exit status, no traceback
anywhere in the output, exactly one line on stderr, and that line naming what
the test says it must (a key, a file, a value).
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner, Result

from runpattern.analysis import RunData
from runpattern.cli import app

ROOT = Path(__file__).resolve().parents[2]
#: The paper's Table 1 spec, without its robot (pattern-only commands).
RUN_DOCUMENT: dict[str, Any] = {
    "gait": {
        "speed": 3.3,
        "support_time": 0.18,
        "flight_time": 0.12,
        "leg_length": 0.521,
        "speed_gain": 0.24,
    },
    "pattern": {"ramp_steps": 2, "hold_steps": 2},
}


def invoke(*args: str) -> Result:
    """Run ``runpattern ARGS`` in this process (stderr kept apart)."""
    return CliRunner().invoke(app, list(args))


def check_refused(result: Result, exit_code: int, *needles: str) -> str:
    """Assert the refusal contract and return the message line."""
    output = result.stdout + result.stderr
    assert "Traceback" not in output, output
    assert result.exit_code == exit_code, (result.exit_code, output)
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, result.stderr
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])
    return lines[0]


@pytest.fixture
def cli() -> Callable[..., Result]:
    """``cli("solve", SPEC, ...)``: the CLI's result."""
    return invoke


@pytest.fixture
def refused() -> Callable[..., str]:
    """``refused(result, 2, "gait.speed", "1e+308")``: the one-line contract, checked."""
    return check_refused


@pytest.fixture
def write_spec(tmp_path: Path) -> Callable[..., Path]:
    """``write_spec(**{"gait.speed": 2})``: the Table 1 spec with dotted keys set, as a file."""

    def write(name: str = "spec.yaml", **dotted: object) -> Path:
        document = json.loads(json.dumps(RUN_DOCUMENT))
        for key, value in dotted.items():
            *parents, leaf = key.split(".")
            node = document
            for part in parents:
                node = node.setdefault(part, {})
            node[leaf] = value
        path = tmp_path / name
        path.write_text(yaml.safe_dump(document))
        return path

    return write


def write_run_directory(run: RunData, folder: Path, **summary: object) -> Path:
    """A run directory as ``simulate`` writes it (log.csv, summary.json with log_rows)."""
    folder.mkdir(parents=True)
    run.log.to_csv(folder / "log.csv", index=False, lineterminator="\n")
    document = {**dict(run.summary), "log_rows": len(run.log), **summary}
    (folder / "summary.json").write_text(json.dumps(document, indent=2) + "\n")
    return folder


@pytest.fixture
def write_run() -> Callable[..., Path]:
    """:func:`write_run_directory`, for tests that write their own runs."""
    return write_run_directory


@pytest.fixture(scope="session")
def _run_dirs_cache(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Run directories written once per session (copied for each test to break)."""
    return {"root": tmp_path_factory.mktemp("run_dirs")}


@pytest.fixture
def run_dirs(
    tmp_path: Path, make_run: Callable[..., RunData], _run_dirs_cache: dict[str, Path]
) -> tuple[Path, Path]:
    """A synthetic running run and walking baseline, written as run directories."""
    root = _run_dirs_cache["root"]
    if not (root / "walk").exists():
        write_run_directory(make_run(gait="run", scale=3.0), root / "run")
        write_run_directory(make_run(gait="walk", speed_m_s=0.5, name="walk"), root / "walk")
    for name in ("run", "walk"):
        shutil.copytree(root / name, tmp_path / name)
    return tmp_path / "run", tmp_path / "walk"
