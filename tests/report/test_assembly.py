from collections.abc import Callable

import pandas as pd
import pytest

from runpattern.analysis import RunData
from runpattern.errors import ReportError
from runpattern.report import REQUIREMENTS_FLOAT_FORMAT, build_report
from runpattern.report.requirements import requirements_table

FILES = [
    "requirements.csv",
    "report.md",
    "speed.png",
    "joint_speed.png",
    "joint_torque.png",
    "joint_power.png",
    "torque_speed.png",
]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def runs(make_run: Callable[..., RunData]) -> tuple[RunData, RunData]:
    return make_run(gait="run", scale=3.0), make_run(gait="walk", speed_m_s=0.5, name="walk")


def test_the_report_is_its_table_its_text_and_its_figures(runs: tuple[RunData, RunData]) -> None:
    built = build_report(*runs)
    assert list(built.files) == FILES
    assert built.regression is None
    csv = built.table.to_csv(index=False, float_format=REQUIREMENTS_FLOAT_FORMAT)
    assert built.files["requirements.csv"].decode() == csv
    assert built.files["report.md"].decode().startswith("#")
    for name in FILES[2:]:
        assert built.files[name].startswith(PNG_SIGNATURE), name


def test_a_given_window_is_the_statistics_window(runs: tuple[RunData, RunData]) -> None:
    from runpattern.analysis import steady_state_window

    run, walk = runs
    built = build_report(run, walk, window_start_s=1.0, window_end_s=2.0)
    expected = requirements_table(
        run, walk, steady_state_window(run, (1.0, 2.0)), steady_state_window(walk)
    )
    pd.testing.assert_frame_equal(built.table, expected)


def test_the_reference_check_travels_with_the_report(runs: tuple[RunData, RunData]) -> None:
    table = build_report(*runs).table
    assert build_report(*runs, reference=table, rtol=1e-9).regression.ok  # type: ignore[union-attr]
    moved = table.copy()
    moved.loc[0, "value"] = moved.loc[0, "value"] * 1.5 + 1.0
    result = build_report(*runs, reference=moved, rtol=0.05).regression
    assert result is not None and not result.ok


def test_a_baseline_that_is_not_a_walk_is_refused(runs: tuple[RunData, RunData]) -> None:
    with pytest.raises(ReportError):
        build_report(runs[0], runs[0])
