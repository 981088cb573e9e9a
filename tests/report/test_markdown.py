from __future__ import annotations

import numpy as np
import pytest

from runpattern.analysis import RunData, steady_state_window
from runpattern.analysis.window import SOURCE_FALLBACK
from runpattern.report import FALLEN_LABEL, report_markdown, requirements_table
from runpattern.report.markdown import BELOW_FLOOR, NOT_PERIODIC_LABEL, format_number


def _report(make_run, run=None, **kwargs):
    run = run or make_run(scale=3.0, mass_kg=120.0)
    walk = make_run(gait="walk", name="baseline", mass_kg=120.0, dt_s=0.5e-3)
    windows = steady_state_window(run), steady_state_window(walk)
    table = requirements_table(run, walk, *windows, **kwargs)
    return report_markdown(table, run, walk, *windows), windows


def _line(text, start):
    lines = [line for line in text.splitlines() if line.startswith(start)]
    assert len(lines) == 1, start
    return lines[0]


def test_three_tables_and_header(make_run):
    text, (window_run, window_walk) = _report(make_run)
    for heading in ("## Table 2", "## Table 3", "## Table 4", "## All joints"):
        assert heading in text
    assert _line(text, "| robot |") == "| robot | synthetic | synthetic |"
    assert _line(text, "| robot mass [kg] |") == "| robot mass [kg] | 120.0 | 120.0 |"
    assert "configs/synthetic_run.yaml" in _line(text, "| spec |")
    assert "paper_pd" in _line(text, "| controller mode |")
    assert _line(text, "| achieved mean speed [m/s] |").count("2.700") == 2
    assert window_run.describe() in text and window_walk.describe() in text
    assert _line(text, "| step size dt [ms] |") == "| step size dt [ms] | 1 | 0.5 |"
    assert FALLEN_LABEL not in text
    assert text.endswith("\n")


def test_ours_beside_the_paper(make_run):
    text, _ = _report(make_run)
    table2, table3 = text.split("## Table 3")
    speed2 = _line(table2, "| speed, peak of abs. [rad/s] |")
    # ours: crotch left peak 3 × 1.2 × 3 = 10.8 rad/s, 3 × the walk; paper 10.4 (3.1)
    assert speed2.split(" | ")[1:3] == ["10.8 (3.0)", "10.4 (3.1)"]
    assert "1940 (9.2)" in _line(table2, "| torque, peak of abs. [N·m] |")
    speed3 = _line(table3, "| speed, peak of abs. [rad/s] |")
    assert speed3.split(" | ")[1:3] == ["3.60", "3.37"]
    assert "3.20" in _line(text, "| paper: human, 79 kg, 2.72 m/s |")
    assert "38.9" in _line(text, "| paper: HRP1 at 2.9 m/s |")


def test_fallen_run_is_labelled_at_the_top(make_run):
    fallen = make_run(scale=3.0, fell=True, fall_time_s=2.6)
    text, _ = _report(make_run, run=fallen, allow_fallen=True)
    first_lines = text.splitlines()[:3]
    assert any(FALLEN_LABEL in line and "2.600 s" in line for line in first_lines)
    assert _line(text, "| fell |") == "| fell | fell at t = 2.600 s | no |"


@pytest.mark.parametrize(
    ("value", "ratio", "text"),
    [
        (8.634, False, "8.63"),
        (1940.4, False, "1940"),
        (3.0, True, "3.0"),
        (56.2, True, "56"),
        (float("nan"), False, "–"),
    ],
)
def test_number_format(value, ratio, text):
    assert format_number(value, ratio=ratio) == text


def test_null_summary_speed_prints_a_dash(make_run):
    run = make_run(scale=3.0)
    summary = {**run.summary, "mean_speed_m_s": None}
    run = RunData.from_frames(run.log, summary)
    text, _ = _report(make_run, run=run)
    assert (
        _line(text, "| achieved mean speed [m/s] |") == "| achieved mean speed [m/s] | – | 2.700 |"
    )


def _with_columns(run, columns):
    log = run.log.copy()
    for name, values in columns.items():
        log[name] = values
    return RunData.from_frames(log, dict(run.summary), name=run.name)


def _report_with(run, walk):
    windows = steady_state_window(run), steady_state_window(walk)
    table = requirements_table(run, walk, *windows)
    return report_markdown(table, run, walk, *windows)


def test_the_window_criterion_and_the_halves_check_are_stated(make_run):
    text, (window_run, _) = _report(make_run)
    section = text.split("## Statistics window")[1].split("## Table 2")[0]
    for words in ("stride speed 3%", "flight time per stride 10%", "10% (relative", "4 strides"):
        assert words in section
    assert window_run.describe() in _line(section, "| window |")
    # the synthetic run is periodic from the target speed: both halves give the same peaks
    assert "largest difference 0.0% (within 10%)" in _line(section, "| peaks over the two halves |")
    assert NOT_PERIODIC_LABEL not in text


def test_a_window_that_is_not_periodic_is_labelled_at_the_top(make_run):
    short = make_run(scale=3.0, duration_s=1.9)  # 2 strides after the target speed
    text, (window_run, _) = _report(make_run, run=short)
    assert window_run.source == SOURCE_FALLBACK
    assert any(NOT_PERIODIC_LABEL in line for line in text.splitlines()[:3])
    assert window_run.note in text


def test_a_ratio_against_a_negligible_baseline_prints_a_dash(make_run):
    run = make_run(scale=3.0, mass_kg=120.0)
    walk = make_run(gait="walk", name="baseline", mass_kg=120.0)
    quiet = 0.05 * np.cos(2 * np.pi * walk.time_s)  # 0.05 rad/s < 0.1 rad/s
    walk = _with_columns(walk, {f"dq_{s}_hip_yaw": quiet for s in ("l", "r")})
    text = _report_with(run, walk)
    cells = _line(text.split("## All joints")[1], "| hip_yaw |").split(" | ")
    # speed: 3 × 1 × 1.2 = 3.60 rad/s over a 0.05 rad/s baseline: no ratio; torque keeps one
    assert cells[1] == f"3.60 ({BELOW_FLOOR})"
    assert cells[2] == "36.0 (3.0)"
    assert "speed 0.1 rad/s, torque 1 N·m, power 1 W" in text


def test_gear_and_stop_torque_and_the_joints_on_their_stop(make_run):
    run = make_run(scale=3.0, mass_kg=120.0, dt_s=0.5e-3)
    walk = make_run(gait="walk", name="baseline", mass_kg=120.0)
    time_s = run.time_s
    extra = {f"tau_gear_{j.name}": 2.0 * run.column("tau_", j) for j in run.joints}
    extra |= {f"tau_stop_{j.name}": np.zeros(len(time_s)) for j in run.joints}
    # the left ankle leans on its stop with 300 N·m for the first 0.1 s of every 0.5 s
    on_stop = np.mod(np.arange(len(time_s)), 1000) < 200  # 1000 samples of 0.5 ms: 0.5 s
    extra["tau_stop_l_ankle_pitch"] = np.where(on_stop, -300.0, 0.0)
    run = _with_columns(run, extra)
    text = _report_with(run, walk)
    gear = text.split("## Gearbox and joint-stop torque")[1].split("## Joint stops")[0]
    assert "gearbox torque, peak of abs. [N·m]" in gear
    # knee gear torque 2 × 10 × 4 × 1.2 × 3 N·m; the old-format walk has no gear torque
    assert _line(gear, "| knee |").split(" | ")[1] == "288"
    stops = text.split("## Joint stops in the window")[1]
    window = steady_state_window(run)
    # the window 0.5–2.5 s holds 4 periods of 0.5 s: 0.4 s on the stop, 20 %
    assert (window.start_s, window.end_s) == (0.5, 2.5)
    assert "1 joint(s) touched their stop (|stop torque| > 1 N·m)" in stops
    assert _line(stops, "| l_ankle_pitch |") == (
        "| l_ankle_pitch | ankle_pitch | left | 0.400 | 20.0 | 300 |"
    )


def test_old_logs_say_what_they_lack(make_run):
    text, _ = _report(make_run)
    assert "records neither gearbox-side torque" in text
    assert "Not known: the run's log has no stop torque" in text


def test_stops_logged_but_never_touched(make_run):
    run = make_run(scale=3.0)
    run = _with_columns(run, {f"tau_stop_{j.name}": np.full(len(run.log), 0.5) for j in run.joints})
    text = _report_with(run, make_run(gait="walk", name="baseline"))
    assert "No joint touched its stop (|stop torque| > 1 N·m) in the window." in text


def test_a_pipe_in_a_cell_is_escaped(make_run):
    def growing(time_s):
        amplitude = 1.2 ** (time_s / 0.5)  # 20 % more every stride: never periodic
        wave = np.cos(4 * np.pi * time_s)
        return amplitude * wave, 10 * amplitude * wave

    run = make_run(signals=growing)
    text, (window_run, _) = _report(make_run, run=run)
    assert window_run.source == SOURCE_FALLBACK and "peak |" in window_run.note
    line = _line(text, "| how it was found |")
    assert "peak \\|" in line
    assert line.replace("\\|", "").count("|") == 4  # three cells


def test_same_inputs_give_the_same_text(make_run):
    assert _report(make_run)[0] == _report(make_run)[0]
