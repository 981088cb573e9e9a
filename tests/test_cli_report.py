import json
from collections.abc import Callable
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from runpattern.analysis import RunData
from runpattern.cli import app

runner = CliRunner()
FILES = [
    "joint_power.png",
    "joint_speed.png",
    "joint_torque.png",
    "report.md",
    "requirements.csv",
    "speed.png",
    "torque_speed.png",
]


def _write(run: RunData, folder: Path) -> Path:
    folder.mkdir()
    run.log.to_csv(folder / "log.csv", index=False)
    (folder / "summary.json").write_text(json.dumps(dict(run.summary)))
    return folder


@pytest.fixture
def dirs(tmp_path: Path, make_run: Callable[..., RunData]) -> tuple[Path, Path]:
    run = _write(make_run(gait="run", scale=3.0), tmp_path / "run")
    walk = _write(make_run(gait="walk", speed_m_s=0.5, name="walk"), tmp_path / "walk")
    return run, walk


def _report(run: Path, walk: Path, out: Path, *extra: str) -> object:
    return runner.invoke(
        app, ["report", str(run), "--baseline", str(walk), "--out", str(out), *extra]
    )


def test_report_writes_every_file(tmp_path: Path, dirs: tuple[Path, Path]) -> None:
    out = tmp_path / "rep"
    result = _report(*dirs, out)
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == FILES
    table = pd.read_csv(out / "requirements.csv")
    knee = table[
        (table.role == "knee") & (table.side == "max") & (table.quantity == "peak_abs_speed_rad_s")
    ]
    # Synthetic: knee is joint k = 3, a = 3·4·1.2 (left) rad/s running vs 1·4·1.2 walking.
    assert knee.value.iloc[0] == pytest.approx(14.4, rel=1e-3)
    assert knee.ratio.iloc[0] == pytest.approx(3.0, rel=1e-3)
    # Every number says which mode produced it (the synthetic runs' controller).
    assert set(table["mode"]) == {"paper_pd"} and set(table["baseline_mode"]) == {"paper_pd"}


def test_check_against_itself_passes_and_a_moved_value_fails(
    tmp_path: Path, dirs: tuple[Path, Path]
) -> None:
    assert _report(*dirs, tmp_path / "ref").exit_code == 0
    reference = tmp_path / "ref" / "requirements.csv"
    same = _report(*dirs, tmp_path / "a", "--check", str(reference), "--rtol", "0.05")
    assert same.exit_code == 0, same.output
    table = pd.read_csv(reference)
    row = table.index[(table.joint == "l_knee") & (table.quantity == "peak_abs_torque_Nm")][0]
    table.loc[row, "value"] *= 1.2
    moved = tmp_path / "moved.csv"
    table.to_csv(moved, index=False)
    result = _report(*dirs, tmp_path / "b", "--check", str(moved), "--rtol", "0.05")
    assert result.exit_code == 1
    assert "l_knee" in result.stderr and "peak_abs_torque_Nm" in result.stderr


def test_baseline_that_is_not_a_walk_is_refused(tmp_path: Path, dirs: tuple[Path, Path]) -> None:
    run, _ = dirs
    result = _report(run, run, tmp_path / "x")
    assert result.exit_code == 2 and "walk" in result.stderr
    assert not (tmp_path / "x").exists()


def test_fallen_run_refused_unless_allowed(
    tmp_path: Path, make_run: Callable[..., RunData]
) -> None:
    run = _write(make_run(gait="run", fell=True, fall_time_s=2.9), tmp_path / "fell")
    walk = _write(make_run(gait="walk", name="walk"), tmp_path / "walk")
    refused = _report(run, walk, tmp_path / "r1")
    assert refused.exit_code == 2 and "fell" in refused.stderr.lower()
    allowed = _report(run, walk, tmp_path / "r2", "--allow-fallen")
    assert allowed.exit_code == 0, allowed.output
    assert "FALLEN" in (tmp_path / "r2" / "report.md").read_text()


def test_missing_run_directory(tmp_path: Path, dirs: tuple[Path, Path]) -> None:
    _, walk = dirs
    result = _report(tmp_path / "nope", walk, tmp_path / "o")
    assert result.exit_code == 2 and "nope" in result.stderr


def test_new_quantities_are_new_rows_unless_strict(
    tmp_path: Path, dirs: tuple[Path, Path], make_run: Callable[..., RunData]
) -> None:
    run_dir, walk = dirs
    assert _report(run_dir, walk, tmp_path / "ref").exit_code == 0  # an old-format log
    reference = tmp_path / "ref" / "requirements.csv"
    old = make_run(gait="run", scale=3.0)
    log = old.log.copy()
    for joint in old.joints:
        log[f"tau_gear_{joint.name}"] = log[f"tau_{joint.name}"]
    new = RunData.from_frames(log, dict(old.summary))
    new_dir = _write(new, tmp_path / "new")

    lenient = _report(new_dir, walk, tmp_path / "a", "--check", str(reference))
    assert lenient.exit_code == 0, lenient.output
    assert "new (not in the reference): l_knee/left/peak_abs_gear_torque_Nm" in lenient.stdout
    strict = _report(new_dir, walk, tmp_path / "b", "--check", str(reference), "--strict")
    assert strict.exit_code == 1
    assert "missing in reference: l_knee/left/rms_gear_torque_Nm" in strict.stderr


def test_the_same_inputs_give_the_same_bytes(tmp_path: Path, dirs: tuple[Path, Path]) -> None:
    for name in ("a", "b"):
        assert _report(*dirs, tmp_path / name).exit_code == 0
    for name in ("report.md", "requirements.csv"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
