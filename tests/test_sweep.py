from pathlib import Path

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from runpattern.cli import app
from runpattern.errors import SpecError
from runpattern.spec import parse_spec
from runpattern.sweep import (
    SweepCase,
    case_mapper,
    check_cases,
    expand_grid,
    parse_vary,
    plan_sweep,
    run_sweep,
    sweep_rows,
)

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "configs" / "hrp1_run.yaml"
runner = CliRunner()


def _document() -> dict:
    doc = yaml.safe_load(SPEC.read_text())
    doc.pop("robot")
    doc["pattern"].update({"ramp_steps": 2, "hold_steps": 2})
    return doc


def test_parse_vary_and_grid() -> None:
    assert parse_vary("gait.speed=1,2.5") == ("gait.speed", [1, 2.5])
    grid = expand_grid([("gait.speed", [1, 2]), ("gait.flight_time", [0.1, 0.12])])
    assert [c.label() for c in grid] == [
        "gait.speed=1,gait.flight_time=0.1",
        "gait.speed=1,gait.flight_time=0.12",
        "gait.speed=2,gait.flight_time=0.1",
        "gait.speed=2,gait.flight_time=0.12",
    ]
    with pytest.raises(SpecError, match="KEY=VALUE"):
        parse_vary("gait.speed")


def test_case_overrides_a_copy() -> None:
    doc = _document()
    changed = SweepCase((("gait.speed", 1.5),)).apply(doc)
    assert changed["gait"]["speed"] == 1.5 and doc["gait"]["speed"] == 3.3


def test_a_bad_case_is_refused_before_any_work_and_named() -> None:
    cases = expand_grid([("gait.speed", [1.0, 9.0])])
    with pytest.raises(SpecError, match=r"case gait\.speed=9\.0"):
        check_cases(_document(), cases)


def test_rows_equal_direct_solves() -> None:
    doc = _document()
    cases = expand_grid([("gait.speed", [1.0, 2.0])])
    rows = sweep_rows(doc, cases, SPEC, simulate=False)
    for row, case in zip(rows, cases, strict=True):
        solution = parse_spec(case.apply(doc)).running_problem().solve()
        assert row["steady_speed_m_s"] == pytest.approx(
            solution.sagittal.steady_speed_m_s, abs=1e-12
        )
        assert row["error"] == ""


def test_the_cli_on_a_local_dask_cluster_writes_the_serial_table(tmp_path: Path) -> None:
    """``--workers 2``: the command's own Dask path (cluster started and shut down by sweep)."""
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(_document()))
    args = ["sweep", str(spec), "--vary", "gait.speed=0.5,1.5,2.5", "-q"]
    serial = runner.invoke(app, [*args, "--out", str(tmp_path / "serial")])
    assert serial.exit_code == 0, serial.output
    on_dask = runner.invoke(app, [*args, "--workers", "2", "--out", str(tmp_path / "dask")])
    assert on_dask.exit_code == 0, on_dask.output
    table = (tmp_path / "dask" / "sweep.csv").read_bytes()
    assert table == (tmp_path / "serial" / "sweep.csv").read_bytes()
    assert len(pd.read_csv(tmp_path / "dask" / "sweep.csv")) == 3


def test_case_mapper_reports_progress_serially() -> None:
    seen: list[tuple[float, float]] = []
    mapper = case_mapper(progress=lambda done, total: seen.append((done, total)))
    cases = expand_grid([("gait.speed", [1.0, 2.0])])
    rows = mapper(lambda case: {"case": case.label()}, cases)
    assert rows == [{"case": "gait.speed=1.0"}, {"case": "gait.speed=2.0"}]
    assert seen == [(1, 2), (2, 2)]


def test_plan_sweep_checks_every_case_before_any_work(tmp_path: Path) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(_document()))
    plan = plan_sweep(spec, ["gait.speed=1,2"])
    assert [case.label() for case in plan.cases] == ["gait.speed=1", "gait.speed=2"]
    rows = run_sweep(plan, simulate=False)
    assert [row["error"] for row in rows] == ["", ""]
    with pytest.raises(SpecError, match=r"case gait\.speed=9"):
        plan_sweep(spec, ["gait.speed=1,9"])


def test_sweep_command_writes_one_row_per_case(tmp_path: Path) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(_document()))
    out = tmp_path / "sweep"
    args = ["sweep", str(spec), "--vary", "gait.speed=1,2", "--vary", "gait.support_time=0.16,0.2"]
    result = runner.invoke(app, [*args, "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    table = pd.read_csv(out / "sweep.csv")
    assert len(table) == 4 and set(table["gait.support_time"]) == {0.16, 0.2}
