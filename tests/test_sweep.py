import dataclasses
import json
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from runpattern.cli import app
from runpattern.errors import SpecError
from runpattern.spec import parse_spec
from runpattern.sweep import (
    CASE_FILE,
    CASES_FOLDER,
    MAX_CASE_ID_CHARS,
    SweepCase,
    case_mapper,
    check_cases,
    expand_grid,
    finished_case_ids,
    inputs_fingerprint,
    parse_vary,
    plan_sweep,
    run_case,
    run_sweep,
    sweep_table,
)

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "configs" / "hrp1_run.yaml"
runner = CliRunner()


def _document() -> dict:
    doc = yaml.safe_load(SPEC.read_text())
    doc.pop("robot")
    doc["pattern"].update({"ramp_steps": 2, "hold_steps": 2})
    return doc


def _spec_file(tmp_path: Path) -> Path:
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(_document()))
    return spec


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


def test_case_ids_are_readable_safe_and_unique() -> None:
    case = SweepCase((("gait.speed", 2.5), ("sim.torque_limits", True)))
    assert case.case_id() == "gait.speed=2.5__sim.torque_limits=true"
    assert case.label() == "gait.speed=2.5,sim.torque_limits=true"
    odd = [SweepCase((("sim.controller", text),)).case_id() for text in ("a/b", "a b", "a_b")]
    assert odd[2] == "sim.controller=a_b"
    assert len(set(odd)) == 3  # the cleaned ones carry a hash of the whole label
    assert all("/" not in item and " " not in item for item in odd)
    long = SweepCase(tuple((f"gait.k{k}", 1.0) for k in range(40))).case_id()
    assert len(long) <= MAX_CASE_ID_CHARS
    assert SweepCase(()).case_id() == "base"


def test_case_overrides_a_copy() -> None:
    doc = _document()
    changed = SweepCase((("gait.speed", 1.5),)).apply(doc)
    assert changed["gait"]["speed"] == 1.5 and doc["gait"]["speed"] == 3.3


def test_a_bad_case_is_refused_before_any_work_and_named() -> None:
    cases = expand_grid([("gait.speed", [1.0, 9.0])])
    with pytest.raises(SpecError, match=r"case gait\.speed=9\.0"):
        check_cases(_document(), cases)
    with pytest.raises(SpecError, match="the same case"):
        check_cases(_document(), expand_grid([("gait.speed", [1.0, 1.0])]))


def test_solve_only_rows_equal_direct_solves(tmp_path: Path) -> None:
    """sweep.csv's tidy rows hold each case's solved parameters (6 significant digits)."""
    spec = _spec_file(tmp_path)
    result = runner.invoke(
        app, ["sweep", str(spec), "--vary", "gait.speed=1,2", "--out", str(tmp_path / "s"), "-q"]
    )
    assert result.exit_code == 0, result.output
    table = pd.read_csv(tmp_path / "s" / "sweep.csv")
    for speed in (1.0, 2.0):
        solution = parse_spec(SweepCase((("gait.speed", speed),)).apply(_document()))
        expected = solution.running_problem().solve().sagittal.steady_speed_m_s
        row = table[(table["gait.speed"] == speed) & (table["quantity"] == "steady_speed_m_s")]
        assert len(row) == 1
        assert row["value"].iloc[0] == pytest.approx(expected, rel=1e-5)  # %.6g
        assert row["unit"].iloc[0] == "m/s"
        assert (table.loc[table["gait.speed"] == speed, "commanded_speed_m_s"] == speed).all()
    assert table["error"].isna().all()


def test_the_cli_on_a_local_dask_cluster_writes_the_serial_table(tmp_path: Path) -> None:
    """``--workers 2``: the command's own LocalCluster path gives the serial bytes."""
    spec = _spec_file(tmp_path)
    args = ["sweep", str(spec), "--vary", "gait.speed=0.5,1.5,2.5", "-q"]
    serial = runner.invoke(app, [*args, "--out", str(tmp_path / "serial")])
    assert serial.exit_code == 0, serial.output
    on_dask = runner.invoke(app, [*args, "--workers", "2", "--out", str(tmp_path / "dask")])
    assert on_dask.exit_code == 0, on_dask.output
    table = (tmp_path / "dask" / "sweep.csv").read_bytes()
    assert table == (tmp_path / "serial" / "sweep.csv").read_bytes()
    for case in ("gait.speed=0.5", "gait.speed=1.5", "gait.speed=2.5"):
        files = [tmp_path / kind / CASES_FOLDER / case / CASE_FILE for kind in ("serial", "dask")]
        assert files[0].read_bytes() == files[1].read_bytes()
    assert set(pd.read_csv(tmp_path / "dask" / "sweep.csv")["case"]) == {
        "gait.speed=0.5",
        "gait.speed=1.5",
        "gait.speed=2.5",
    }


def test_missing_dask_is_one_line_with_the_install_hint(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "dask.distributed", None)  # import → ImportError
    spec = _spec_file(tmp_path)
    out = tmp_path / "s"
    args = ["sweep", str(spec), "--vary", "gait.speed=1", "--workers", "2", "--out", str(out)]
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and "pip install 'runpattern[cluster]'" in lines[0]
    assert "Traceback" not in result.output
    assert not out.exists()


def test_case_mapper_serial_yields_in_order() -> None:
    cases = expand_grid([("gait.speed", [1.0, 2.0])])
    results = list(case_mapper()(lambda case: case.label(), cases))  # type: ignore[arg-type,return-value]
    assert results == ["gait.speed=1.0", "gait.speed=2.0"]


def test_run_sweep_skips_finished_cases_and_reports_progress(tmp_path: Path) -> None:
    spec = _spec_file(tmp_path)
    plan = plan_sweep(spec, ["gait.speed=1,2"])
    seen: list[tuple[float, float]] = []
    got: list[str] = []
    count = run_sweep(
        plan,
        False,
        lambda result: got.append(result.case_id),
        skip={"gait.speed=1"},
        progress=lambda done, total: seen.append((done, total)),
    )
    assert count == 1 and got == ["gait.speed=2"]
    assert seen == [(1, 2), (2, 2)]


def test_finished_cases_need_the_same_spec(tmp_path: Path) -> None:
    """A case folder from another base spec, or without --simulate, is not taken as done."""
    spec = _spec_file(tmp_path)
    plan = plan_sweep(spec, ["gait.speed=1"])
    result = run_case(plan.document, plan.cases[0], spec, simulate=False, inputs=plan.inputs)
    folder = tmp_path / CASES_FOLDER / result.case_id
    folder.mkdir(parents=True)
    for name, content in result.files.items():
        (folder / name).write_bytes(content)
    assert finished_case_ids(plan, False, tmp_path / CASES_FOLDER) == {"gait.speed=1"}
    assert finished_case_ids(plan, True, tmp_path / CASES_FOLDER) == set()
    other = plan_sweep(spec, ["gait.speed=1"], ["gait.flight_time=0.1"])
    assert finished_case_ids(other, False, tmp_path / CASES_FOLDER) == set()
    # Other code or robot files (another inputs fingerprint): not the same case.
    changed = dataclasses.replace(plan, inputs="0" * 64)
    assert finished_case_ids(changed, False, tmp_path / CASES_FOLDER) == set()
    (folder / CASE_FILE).write_text("{cut")
    assert finished_case_ids(plan, False, tmp_path / CASES_FOLDER) == set()


def test_inputs_fingerprint_follows_the_robot_folder_and_nothing_else(tmp_path: Path) -> None:
    robot = tmp_path / "robot"
    robot.mkdir()
    (robot / "robot.yaml").write_text("name: r\n")
    (robot / "actuators.yaml").write_text("actuators: []\n")
    spec = tmp_path / "spec.yaml"
    document = {"robot": "robot/robot.yaml"}
    first = inputs_fingerprint(document, spec)
    assert len(first) == 64 and first == inputs_fingerprint(document, spec)  # deterministic
    (tmp_path / "elsewhere.txt").write_text("not the robot's")
    assert inputs_fingerprint(document, spec) == first
    (robot / "actuators.yaml").write_text("actuators: [changed]\n")
    assert inputs_fingerprint(document, spec) != first
    # Without a robot the fingerprint is the package's alone, still a digest.
    assert len(inputs_fingerprint({}, spec)) == 64


def test_sweep_command_writes_rows_per_case_and_quantity(tmp_path: Path) -> None:
    spec = _spec_file(tmp_path)
    out = tmp_path / "sweep"
    args = ["sweep", str(spec), "--vary", "gait.speed=1,2", "--vary", "gait.support_time=0.16,0.2"]
    result = runner.invoke(app, [*args, "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    table = pd.read_csv(out / "sweep.csv")
    assert table["case"].nunique() == 4 and set(table["gait.support_time"]) == {0.16, 0.2}
    assert table.groupby("case")["quantity"].nunique().eq(7).all()
    assert sorted(p.name for p in (out / CASES_FOLDER).iterdir()) == [
        "gait.speed=1__gait.support_time=0.16",
        "gait.speed=1__gait.support_time=0.2",
        "gait.speed=2__gait.support_time=0.16",
        "gait.speed=2__gait.support_time=0.2",
    ]
    first = (out / "sweep.csv").read_bytes()
    again = runner.invoke(app, [*args, "--out", str(out)])
    assert again.exit_code == 0 and "0 run, 4 already done" in again.output
    assert (out / "sweep.csv").read_bytes() == first


def test_an_unreachable_case_is_a_row_with_its_reason_and_the_sweep_goes_on(
    tmp_path: Path,
) -> None:
    """IK refuses a 0.9 m leg on HRP1 (hip-to-ankle at most 0.72 m) before any physics."""
    out = tmp_path / "s"
    result = runner.invoke(
        app,
        [
            "sweep",
            str(SPEC),
            "--simulate",
            "--vary",
            "gait.leg_length=0.9,0.95",
            "-q",
            "--out",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    table = pd.read_csv(out / "sweep.csv")
    assert list(table["case"]) == ["gait.leg_length=0.9", "gait.leg_length=0.95"]
    assert table["error"].str.contains("leg cannot reach").all()
    assert table["value"].isna().all()
    record = json.loads((out / CASES_FOLDER / "gait.leg_length=0.9" / CASE_FILE).read_text())
    assert "leg cannot reach" in record["error"]
    assert not (out / "requirements.csv").exists()  # nothing ran: no envelope


def test_sweep_table_refuses_a_missing_case(tmp_path: Path) -> None:
    plan = plan_sweep(_spec_file(tmp_path), ["gait.speed=1"])
    from runpattern.errors import RunpatternError

    with pytest.raises(RunpatternError, match="no finished folder"):
        sweep_table(plan, tmp_path / CASES_FOLDER)


def test_a_simulated_sweep_keeps_the_fallen_case_and_sizes_the_one_that_ran(
    tmp_path: Path,
) -> None:
    """A 0.02 rad fall tilt makes one case fall at once; the other runs at 2 m/s."""
    out = tmp_path / "s"
    args = ["sweep", str(SPEC), "--simulate", "--vary", "sim.fall_tilt=1.0,0.02", "-q"]
    args += ["--set", "gait.speed=2", "--set", "pattern.ramp_steps=4"]
    args += ["--set", "pattern.hold_steps=6", "--set", "sim.snapshots=0"]
    args += ["--set", "sim.gif_frames=0", "--out", str(out)]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    table = pd.read_csv(out / "sweep.csv")
    ran, fallen = (table[table["sim.fall_tilt"] == tilt] for tilt in (1.0, 0.02))
    assert len(fallen) == 1 and bool(fallen["fell"].iloc[0])
    assert fallen["fall_reason"].iloc[0] == "trunk_tilt"
    assert fallen["error"].iloc[0].startswith("no requirements:")
    assert not ran["fell"].any() and ran["error"].isna().all()
    summary = json.loads((out / CASES_FOLDER / "sim.fall_tilt=1.0" / "summary.json").read_text())
    assert ran["achieved_speed_m_s"].iloc[0] == pytest.approx(summary["mean_speed_m_s"], rel=1e-5)
    # The same rows as the case's requirements.csv (built by the report's own table).
    case_rows = pd.read_csv(out / CASES_FOLDER / "sim.fall_tilt=1.0" / "requirements.csv")
    assert list(ran["quantity"]) == list(case_rows["quantity"])
    assert list(ran["value"]) == pytest.approx(list(case_rows["value"]), rel=1e-5)
    knee = ran[(ran["role"] == "knee") & (ran["side"] == "max")]
    assert {"peak_abs_torque_Nm", "peak_abs_gear_torque_Nm"} <= set(knee["quantity"])
    envelope = pd.read_csv(out / "requirements.csv")
    assert (envelope["case"] == "sim.fall_tilt=1.0").all() and (envelope["cases"] == 1).all()
    for name in ("peak_torque.png", "peak_speed.png", "peak_power.png", "torque_speed.png"):
        assert (out / name).stat().st_size > 0
