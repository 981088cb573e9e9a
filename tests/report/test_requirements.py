from __future__ import annotations

import io
import math

import numpy as np
import pandas as pd
import pytest

from runpattern.analysis import (
    GEAR_QUANTITIES,
    METRIC_QUANTITIES,
    OPTIONAL_QUANTITIES,
    STOP_QUANTITIES,
    RunData,
    steady_state_window,
)
from runpattern.analysis.floors import POWER_FLOOR_W, SPEED_FLOOR_RAD_S, TORQUE_FLOOR_NM
from runpattern.errors import ReportError
from runpattern.report import REQUIREMENT_COLUMNS, requirements_table
from runpattern.report.requirements import ratio

ROLE_ORDER = ["crotch", "knee", "ankle_pitch", "ankle_roll", "hip_roll", "hip_yaw"]
RUN_SCALE = 3.0  # run joint speeds and torques are 3 × the walk's


def _table(make_run, run=None, baseline=None, **kwargs):
    run = run or make_run(scale=RUN_SCALE, mass_kg=120.0)
    baseline = baseline or make_run(gait="walk", name="baseline", mass_kg=120.0)
    return requirements_table(
        run, baseline, steady_state_window(run), steady_state_window(baseline), **kwargs
    )


def _row(table, role, side, quantity):
    row = table[(table["role"] == role) & (table["side"] == side) & (table["quantity"] == quantity)]
    assert len(row) == 1
    return row.iloc[0]


def test_columns_and_row_order(make_run):
    table = _table(make_run)
    assert list(table.columns) == list(REQUIREMENT_COLUMNS)
    assert len(table) == len(ROLE_ORDER) * 3 * len(METRIC_QUANTITIES)
    expected = [
        (role, side, quantity)
        for role in ROLE_ORDER
        for side in ("left", "right", "max")
        for quantity in METRIC_QUANTITIES
    ]
    assert list(table[["role", "side", "quantity"]].itertuples(index=False, name=None)) == expected
    assert table.equals(_table(make_run))  # deterministic
    from_csv = pd.read_csv(io.StringIO(table.to_csv(index=False)))
    assert list(from_csv.columns) == list(REQUIREMENT_COLUMNS)
    assert from_csv["quantity"].tolist() == table["quantity"].tolist()


def test_values_ratios_and_units(make_run):
    table = _table(make_run)
    # knee is joint 4 of the builder: left peak speed 4 × 1.2 × 3 rad/s
    left = _row(table, "knee", "left", "peak_abs_speed_rad_s")
    assert left["joint"] == "l_knee"
    assert left["unit"] == "rad/s"
    assert left["value"] == pytest.approx(14.4, rel=1e-12)
    assert left["baseline"] == pytest.approx(4.8, rel=1e-12)
    assert left["ratio"] == pytest.approx(RUN_SCALE, rel=1e-12)
    # power is speed × torque: the ratio squares
    assert _row(table, "knee", "right", "peak_abs_power_W")["ratio"] == pytest.approx(9.0)
    assert _row(table, "knee", "right", "mean_abs_power_W")["ratio"] == pytest.approx(9.0)
    assert _row(table, "knee", "right", "peak_abs_torque_Nm")["unit"] == "N·m"
    per_kg = _row(table, "knee", "left", "peak_power_per_kg_W_kg")
    power = _row(table, "knee", "left", "peak_abs_power_W")
    assert per_kg["value"] == pytest.approx(power["value"] / 120.0, rel=1e-12)


def test_max_row_is_max_over_sides(make_run):
    table = _table(make_run)
    for quantity in METRIC_QUANTITIES:
        maximum = _row(table, "crotch", "max", quantity)
        sides = [_row(table, "crotch", side, quantity)["value"] for side in ("left", "right")]
        assert maximum["value"] == max(sides)
    assert _row(table, "crotch", "max", "rms_torque_Nm")["joint"] == "l_hip_pitch|r_hip_pitch"


def test_paper_numbers_only_on_max_rows_of_the_three_joints(make_run):
    table = _table(make_run)
    crotch = _row(table, "crotch", "max", "peak_abs_speed_rad_s")
    assert (crotch["paper"], crotch["paper_ratio"]) == (10.4, 3.1)
    ankle = _row(table, "ankle_pitch", "max", "peak_power_per_kg_W_kg")
    assert ankle["paper"] == 64.1 and math.isnan(ankle["paper_ratio"])
    assert math.isnan(_row(table, "knee", "max", "rms_torque_Nm")["paper"])
    assert math.isnan(_row(table, "knee", "left", "peak_abs_torque_Nm")["paper"])
    assert table[table["role"] == "hip_roll"]["paper"].isna().all()
    assert table["paper"].notna().sum() == 3 * 5


def test_baseline_without_a_joint_gives_nan(make_run):
    walk = make_run(gait="walk", name="baseline")
    log = walk.log.drop(columns=[c for c in walk.log.columns if c.endswith("_hip_yaw")])
    roles = {k: v for k, v in walk.summary["joint_roles"].items() if not k.endswith("hip_yaw")}
    baseline = RunData.from_frames(log, {**walk.summary, "joint_roles": roles}, name="baseline")
    table = _table(make_run, baseline=baseline)
    hip_yaw = table[table["role"] == "hip_yaw"]
    assert hip_yaw["baseline"].isna().all() and hip_yaw["ratio"].isna().all()
    assert hip_yaw["value"].notna().all()


def test_baseline_must_be_a_walk(make_run):
    with pytest.raises(ReportError, match="baseline must be gait 'walk'"):
        _table(make_run, baseline=make_run(name="baseline"))


def test_run_must_be_a_run(make_run):
    with pytest.raises(ReportError, match="gait 'run'"):
        _table(make_run, run=make_run(gait="walk"))


def test_fallen_run_is_refused_unless_allowed(make_run):
    fallen = make_run(fell=True, fall_time_s=2.4, scale=RUN_SCALE)
    with pytest.raises(ReportError, match=r"fell at t = 2\.400 s.*allow_fallen"):
        _table(make_run, run=fallen)
    table = _table(make_run, run=fallen, allow_fallen=True)
    assert table["from_fallen_run"].all()
    assert table.attrs == {"run_fell": True, "baseline_fell": False}
    csv = table.to_csv(index=False)
    assert pd.read_csv(io.StringIO(csv))["from_fallen_run"].all()


def test_fallen_baseline_is_refused(make_run):
    baseline = make_run(gait="walk", name="baseline", fell=True, fall_time_s=2.4)
    with pytest.raises(ReportError, match="baseline: the robot fell"):
        _table(make_run, baseline=baseline)


def test_standing_run_labels_nothing(make_run):
    assert not _table(make_run)["from_fallen_run"].any()


def _with_columns(run, columns):
    """The run with log columns added or replaced (name → values)."""
    log = run.log.copy()
    for name, values in columns.items():
        log[name] = values
    return RunData.from_frames(log, dict(run.summary), name=run.name)


def _quiet_hip_yaw_walk(make_run, peak_rad_s):
    """A walk whose hip yaw joints peak at peak_rad_s [rad/s]."""
    walk = make_run(gait="walk", name="baseline", mass_kg=120.0)
    wave = np.cos(2 * np.pi * walk.time_s)
    return _with_columns(walk, {f"dq_{s}_hip_yaw": peak_rad_s * wave for s in ("l", "r")})


def test_a_ratio_against_a_baseline_below_its_floor_is_empty(make_run):
    below = SPEED_FLOOR_RAD_S / 2  # 0.05 rad/s
    table = _table(make_run, baseline=_quiet_hip_yaw_walk(make_run, below))
    for side in ("left", "right", "max"):
        row = _row(table, "hip_yaw", side, "peak_abs_speed_rad_s")
        assert math.isnan(row["ratio"])
        assert row["baseline"] == pytest.approx(below, rel=1e-12)  # both raw numbers kept
        assert row["value"] > 0.0
    # the same joint's torque baseline is far above 1 N·m: its ratio stays
    assert _row(table, "hip_yaw", "left", "peak_abs_torque_Nm")["ratio"] == pytest.approx(3.0)
    # the CSV writes the empty ratio as an empty field and reads back NaN
    csv = table.to_csv(index=False)
    back = pd.read_csv(io.StringIO(csv))
    hip_yaw = back[(back["role"] == "hip_yaw") & (back["quantity"] == "peak_abs_speed_rad_s")]
    assert hip_yaw["ratio"].isna().all() and hip_yaw["baseline"].notna().all()


def test_a_baseline_at_its_floor_gives_a_ratio(make_run):
    table = _table(make_run, baseline=_quiet_hip_yaw_walk(make_run, SPEED_FLOOR_RAD_S))
    row = _row(table, "hip_yaw", "left", "peak_abs_speed_rad_s")
    # run: hip yaw (joint 0) left peak 3 × 1 × 1.2 = 3.6 rad/s over 0.1 rad/s
    assert row["ratio"] == pytest.approx(3.6 / SPEED_FLOOR_RAD_S, rel=1e-12)


def test_ratio_floors_per_kind_of_quantity():
    assert math.isnan(ratio(5.0, 0.99, TORQUE_FLOOR_NM))
    assert ratio(5.0, 1.0, TORQUE_FLOOR_NM) == 5.0
    assert math.isnan(ratio(5.0, -0.5, POWER_FLOOR_W))
    assert math.isnan(ratio(5.0, math.nan, POWER_FLOOR_W))


def test_gear_and_stop_rows_when_the_log_has_them(make_run):
    run = make_run(scale=RUN_SCALE, mass_kg=120.0)
    knee_wave = np.cos(2 * np.pi * run.time_s)
    extra = {}
    for joint in run.joints:
        extra[f"tau_gear_{joint.name}"] = 2.0 * run.column("tau_", joint)
        extra[f"tau_stop_{joint.name}"] = np.zeros(len(run.log))
    extra["tau_stop_l_knee"] = np.where(knee_wave > 0.99, 50.0, 0.0)
    table = _table(make_run, run=_with_columns(run, extra))
    quantities = list(dict.fromkeys(table["quantity"]))
    assert quantities == [*METRIC_QUANTITIES, *OPTIONAL_QUANTITIES]
    assert all("gear" in q for q in GEAR_QUANTITIES) and all("stop" in q for q in STOP_QUANTITIES)
    gear = _row(table, "knee", "left", "peak_abs_gear_torque_Nm")
    # gear torque 2 × tau: 2 × 10 × 4 × 1.2 × 3 N·m; the old-format walk has none
    assert gear["value"] == pytest.approx(288.0, rel=1e-12) and gear["unit"] == "N·m"
    assert math.isnan(gear["baseline"]) and math.isnan(gear["ratio"])
    assert _row(table, "knee", "max", "peak_abs_stop_torque_Nm")["value"] == 50.0
    assert _row(table, "knee", "right", "rms_stop_torque_Nm")["value"] == 0.0
    assert set(table["mode"]) == {"paper_pd"}


def test_an_old_log_has_no_gear_or_stop_rows(make_run):
    table = _table(make_run)
    assert not table["quantity"].str.contains("gear|stop").any()
