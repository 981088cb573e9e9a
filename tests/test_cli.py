import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from runpattern.cli import app, main

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
SPEC = CONFIGS / "hrp1_run.yaml"
runner = CliRunner()

JSON_KEYS = {
    "alpha_m",
    "omega_rad_s",
    "phi_A_s",
    "zdot_A_m_s",
    "T_flight_s",
    "T_support_s",
    "phi_delay_s",
    "k_xdot",
    "step_eigenvalue",
    "k_xdot_stable_range",
    "steady_speed_m_s",
    "touchdown_x_m",
    "peak_force_over_mg",
}


def _short_spec(tmp_path: Path, **gait: object) -> Path:
    doc = yaml.safe_load(SPEC.read_text())
    doc.pop("robot")  # pattern-only: the robot path is relative to configs/
    doc["gait"].update(gait)
    doc["pattern"].update({"ramp_steps": 2, "hold_steps": 2})
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_solve_prints_a_table() -> None:
    result = runner.invoke(app, ["solve", str(SPEC)])
    assert result.exit_code == 0
    assert "omega_rad_s" in result.stdout and "24.16" in result.stdout


def test_solve_json_has_the_contract_keys() -> None:
    result = runner.invoke(app, ["solve", str(SPEC), "--json"])
    assert result.exit_code == 0
    data = json.loads(result.stdout)
    assert set(data) >= JSON_KEYS
    assert data["alpha_m"] == pytest.approx(0.0296, abs=5e-5)
    assert data["k_xdot_stable_range"][0] < data["k_xdot"] < data["k_xdot_stable_range"][1]


def test_out_writes_pattern_files(tmp_path: Path) -> None:
    spec = _short_spec(tmp_path)
    out = tmp_path / "out"
    result = runner.invoke(app, ["solve", str(spec), "--out", str(out), "--quiet"])
    assert result.exit_code == 0 and result.stdout == ""
    assert sorted(p.name for p in out.iterdir()) == ["pattern.csv", "pattern.png", "solution.json"]
    header = (out / "pattern.csv").read_text().splitlines()[0].split(",")
    for column in (
        "t",
        "com_x",
        "com_y",
        "com_z",
        "foot_left_x",
        "foot_right_z",
        "phase",
        "wrist_left_x",
    ):
        assert column in header
    assert (out / "pattern.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_same_spec_same_csv_bytes(tmp_path: Path) -> None:
    spec = _short_spec(tmp_path)
    for name in ("a", "b"):
        assert (
            runner.invoke(app, ["solve", str(spec), "--out", str(tmp_path / name), "-q"]).exit_code
            == 0
        )
    assert (tmp_path / "a" / "pattern.csv").read_bytes() == (
        tmp_path / "b" / "pattern.csv"
    ).read_bytes()


@pytest.mark.parametrize(
    ("gait", "needle"),
    [
        ({"suport_time": 0.18}, "gait.suport_time"),
        ({"support_time": -0.18}, "gait.support_time = -0.18"),
        ({"speed_gain": 0.9}, "gait.speed_gain = 0.9"),
        ({"speed": 9.0}, "gait.speed = 9.0"),
        ({"step_eigenvalue": 0.1}, "exactly one"),
    ],
)
def test_bad_spec_exits_2_names_the_field_and_writes_nothing(
    tmp_path: Path, gait: dict, needle: str
) -> None:
    spec = _short_spec(tmp_path, **gait)
    out = tmp_path / "out"
    result = runner.invoke(app, ["solve", str(spec), "--out", str(out)])
    assert result.exit_code == 2
    assert needle in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert "Traceback" not in result.output
    assert not out.exists()


def test_missing_spec_file(tmp_path: Path) -> None:
    result = runner.invoke(app, ["solve", str(tmp_path / "nope.yaml")])
    assert result.exit_code == 2 and "nope.yaml" in result.stderr


def test_solve_imports_neither_pybullet_nor_pinocchio(tmp_path: Path) -> None:
    spec = _short_spec(tmp_path)
    code = (
        "import sys\n"
        "from runpattern.cli import main\n"
        "try:\n"
        f"    main(['solve', {str(spec)!r}, '--out', {str(tmp_path / 'o')!r}, '-q'])\n"
        "except SystemExit:\n"
        "    pass\n"
        "heavy = sorted(m for m in sys.modules if m.split('.')[0] in ('pybullet', 'pinocchio'))\n"
        "print(heavy)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    assert (tmp_path / "o" / "pattern.csv").exists()


def test_solve_walk_writes_zmp_reference(tmp_path: Path) -> None:
    doc = yaml.safe_load((CONFIGS / "hrp1_walk.yaml").read_text())
    doc.pop("robot")
    doc["gait"]["steps"] = 4
    doc["pattern"].update({"start_time": 1.0, "sample_rate": 200})
    spec = tmp_path / "walk.yaml"
    spec.write_text(yaml.safe_dump(doc))
    out = tmp_path / "w"
    result = runner.invoke(app, ["solve", str(spec), "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["gait"] == "walk" and data["step_length_m"] == pytest.approx(0.3)
    header = (out / "pattern.csv").read_text().splitlines()[0].split(",")
    assert "zmp_x" in header and "zmp_y" in header


def _walk_spec(tmp_path: Path, section: str, **values: object) -> Path:
    doc = yaml.safe_load((CONFIGS / "hrp1_walk.yaml").read_text())
    doc.pop("robot", None)
    doc[section].update(values)
    path = tmp_path / "walk.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_a_bad_walk_exits_2_with_the_key_value_message(tmp_path: Path) -> None:
    """A pattern-stage error (preview window shorter than a step) names the walk's spec key."""
    spec = _walk_spec(tmp_path, "preview", window=0.3)
    out = tmp_path / "out"
    result = runner.invoke(app, ["solve", str(spec), "--out", str(out)])
    assert result.exit_code == 2
    assert result.stderr.strip() == "error: preview.window = 0.3: must be ≥ step_period_s = 0.6 s"
    assert not out.exists()


def test_main_runs_a_command_from_an_argument_list(tmp_path: Path) -> None:
    spec = _short_spec(tmp_path)
    with pytest.raises(SystemExit) as info:
        main(["solve", str(spec), "--out", str(tmp_path / "o"), "-q"])
    assert info.value.code == 0
    assert (tmp_path / "o" / "solution.json").is_file()
