"""`runpattern simulate`: the run directory contract, and a fall reported as a fall."""

import json
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from runpattern.analysis import read_log
from runpattern.cli import app

ROOT = Path(__file__).resolve().parents[1]
runner = CliRunner()
SUMMARY_KEYS = {
    "fell",
    "fall_time_s",
    "steps",
    "steps_with_flight",
    "mean_speed_m_s",
    "planned_speed_m_s",
    "heading_drift_deg",
    "heading_peak_deg",
    "mean_flight_time_s",
    "mean_support_time_s",
    "grf_mean_over_mg",
    "slip_m",
    "robot_mass_kg",
    "dt_s",
    "log_rows",
    "mode",
    "gait",
    "joint_roles",
    "target_reached_time_s",
    "steps_after_target",
    "min_flight_time_after_target_s",
}


def _spec(tmp_path: Path, **sim: object) -> Path:
    doc = yaml.safe_load((ROOT / "configs" / "hrp1_run.yaml").read_text())
    doc["robot"] = str(ROOT / "robots" / "hrp1" / "robot.yaml")
    doc["gait"]["speed"] = 0.0  # hopping in place
    doc["pattern"].update({"ramp_steps": 1, "hold_steps": 1})
    doc["sim"] = {"controller": "paper_pd", "duration": 0.4, "snapshots": 2, "gif_frames": 3, **sim}
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_run_directory_contract(tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = runner.invoke(app, ["simulate", str(_spec(tmp_path)), "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary) >= SUMMARY_KEYS
    # Wall-clock numbers differ run to run: beside the summary, never in it.
    assert not {"wall_time_s", "sim_steps_per_s"} & set(summary)
    timing = json.loads((out / "timing.json").read_text())
    assert set(timing) == {"wall_time_s", "sim_steps", "sim_steps_per_s"}
    assert timing["sim_steps"] == 400
    assert summary["fell"] is False and summary["mode"] == "paper_pd"
    assert abs(summary["robot_mass_kg"] - 117.0) < 0.5
    log = read_log(out)
    assert len(log) == 400  # 0.4 s at 1 kHz
    assert summary["log_rows"] == len(log)
    for column in (
        "t",
        "base_x",
        "base_pitch",
        "base_vx",
        "fz_left",
        "contact_right",
        "phase",
        "target_speed",
    ):
        assert column in log.columns
    for prefix in ("q_", "dq_", "tau_", "power_", "q_ref_", "dq_ref_"):
        assert f"{prefix}l_knee" in log.columns
    assert len(list((out / "frames").glob("*.png"))) == 2
    assert (out / "run.gif").read_bytes()[:6] == b"GIF89a"


def test_a_fall_exits_1_and_keeps_the_log(tmp_path: Path) -> None:
    limp = {"gains": {role: {"kp": 0.0, "kv": 0.0} for role in ("hip", "knee", "ankle")}}
    out = tmp_path / "fell"
    spec = _spec(tmp_path, duration=2.0, **limp)
    result = runner.invoke(app, ["simulate", str(spec), "--out", str(out), "-q"])
    assert result.exit_code == 1
    assert "fell at t =" in result.stderr and str(out) in result.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fell"] is True and summary["fall_time_s"] < 2.0
    log = read_log(out)
    assert log["t"].iloc[-1] <= summary["fall_time_s"] + 1e-9


def test_simulate_without_a_robot_is_bad_input(tmp_path: Path) -> None:
    doc = yaml.safe_load(_spec(tmp_path).read_text())
    del doc["robot"]
    spec = tmp_path / "norobot.yaml"
    spec.write_text(yaml.safe_dump(doc))
    result = runner.invoke(app, ["simulate", str(spec), "--out", str(tmp_path / "x")])
    assert result.exit_code == 2 and "robot" in result.stderr
    assert not (tmp_path / "x").exists()


def test_same_spec_same_log_and_summary_bytes(tmp_path: Path) -> None:
    spec = _spec(tmp_path, duration=0.2, snapshots=0, gif_frames=0)
    for name in ("a", "b"):
        result = runner.invoke(app, ["simulate", str(spec), "--out", str(tmp_path / name), "-q"])
        assert result.exit_code == 0, result.output
    for file in ("log.parquet", "summary.json"):
        assert (tmp_path / "a" / file).read_bytes() == (tmp_path / "b" / file).read_bytes(), file


def test_set_overrides_the_spec(tmp_path: Path) -> None:
    spec = _spec(tmp_path, snapshots=0, gif_frames=0)
    out = tmp_path / "o"
    args = ["simulate", str(spec), "--set", "sim.duration=0.1", "--set", "sim.friction=0.7"]
    result = runner.invoke(app, [*args, "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    assert len(read_log(out)) == 100
    assert json.loads((out / "summary.json").read_text())["friction"] == 0.7
    bad = runner.invoke(app, ["simulate", str(spec), "--set", "sim.frction=1", "--out", str(out)])
    assert bad.exit_code == 2 and "sim.frction" in bad.stderr


def test_torque_limits_clip_the_applied_torque(tmp_path: Path) -> None:
    # Unclipped, this hop asks the knees for 6 kN·m from 0.45 s on (limit 320 N·m).
    spec = _spec(tmp_path, duration=0.7, snapshots=0, gif_frames=0, torque_limits=True)
    out = tmp_path / "limited"
    result = runner.invoke(app, ["simulate", str(spec), "--out", str(out), "-q"])
    assert result.exit_code in (0, 1), result.output  # it may fall: the limits bite
    log = read_log(out)
    actuators = yaml.safe_load((ROOT / "robots" / "hrp1" / "actuators.yaml").read_text())
    for joint, drive in actuators.items():
        assert log[f"tau_{joint}"].abs().max() <= drive["torque_limit_Nm"] + 1e-9  # [N·m]
    knee_limit = actuators["l_knee"]["torque_limit_Nm"]
    assert log["tau_l_knee"].abs().max() == pytest.approx(knee_limit, abs=1e-6)  # saturated
    assert json.loads((out / "summary.json").read_text())["torque_limits"] is True
