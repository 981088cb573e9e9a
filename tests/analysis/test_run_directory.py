import json
from collections.abc import Callable
from pathlib import Path

import pandas as pd
import pytest

from runpattern.analysis import RunData, actuator_limits, read_log, read_run
from runpattern.errors import ReportError


def _write(run: RunData, folder: Path) -> Path:
    folder.mkdir()
    run.log.to_csv(folder / "log.csv", index=False)
    (folder / "summary.json").write_text(json.dumps(dict(run.summary)))
    return folder


def test_a_run_directory_reads_back_what_was_written(
    tmp_path: Path, make_run: Callable[..., RunData]
) -> None:
    run = make_run(gait="run", scale=3.0)
    back = read_run(_write(run, tmp_path / "run"), "run")
    assert back.name == "run"
    assert [j.name for j in back.joints] == [j.name for j in run.joints]
    pd.testing.assert_frame_equal(back.log, run.log, check_dtype=False, rtol=1e-12)
    assert read_log(tmp_path / "run").shape == run.log.shape


def test_missing_files_and_bad_json_name_the_path(
    tmp_path: Path, make_run: Callable[..., RunData]
) -> None:
    with pytest.raises(ReportError, match=r"baseline: .*log\.csv not found"):
        read_run(tmp_path, "baseline")
    folder = _write(make_run(gait="run"), tmp_path / "run")
    (folder / "summary.json").write_text("{not json")
    with pytest.raises(ReportError, match=r"summary\.json is not valid JSON"):
        read_run(folder, "run")
    with pytest.raises(ReportError, match=r"log\.csv not found"):
        read_log(tmp_path / "nowhere")


def test_actuator_limits_from_the_given_table_or_the_summarys(
    tmp_path: Path, make_run: Callable[..., RunData]
) -> None:
    run = make_run(gait="run")
    assert "actuators" not in run.summary
    assert actuator_limits(run, None) == {}
    table = tmp_path / "actuators.yaml"
    table.write_text(
        "l_knee: {gear_ratio: 160.0, rotor_inertia_kgm2: 1.35e-05,"
        " velocity_limit_rad_s: 4.97, torque_limit_Nm: 320.0}\n"
    )
    assert actuator_limits(run, table) == {"l_knee": (4.97, 320.0)}
    named = RunData.from_frames(run.log, {**run.summary, "actuators": str(table)}, name="run")
    assert actuator_limits(named, None) == {"l_knee": (4.97, 320.0)}
