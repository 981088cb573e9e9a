from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from runpattern.sim.falls import Fall, FallReason
from runpattern.sim.recorder import log_columns
from runpattern.sim.summary import (
    CONTACT_FORCE_THRESHOLD_N,
    MIN_AIR_GAP_S,
    MIN_CONTACT_S,
    RunInfo,
    foot_on_ground,
    summarize,
)

DT = 0.01  # s per log row
MASS = 100.0  # kg
G = 10.0  # m/s²
SUPPORT = 18  # rows = 0.18 s
FLIGHT = 12  # rows = 0.12 s
N_STEPS = 25
SPEED = 3.0  # m/s measured
PLANNED = 3.3  # m/s planned
STANCE_FORCE = 2.5 * MASS * G  # N, constant during each stance


def _synthetic_log() -> pd.DataFrame:
    """10 rows double support, then 25 × (flight, single support), alternating right/left."""
    left = [True] * 10
    right = [True] * 10
    for step in range(N_STEPS):
        right_stance = step % 2 == 0
        left += [False] * FLIGHT + [not right_stance] * SUPPORT
        right += [False] * FLIGHT + [right_stance] * SUPPORT
    n = len(left)
    t = np.arange(n) * DT
    frame = pd.DataFrame(0.0, index=range(n), columns=log_columns(["j"]))
    frame["t"] = t
    frame["contact_left"] = left
    frame["contact_right"] = right
    frame["fz_left"] = np.where(left, STANCE_FORCE, 0.0)
    frame["fz_right"] = np.where(right, STANCE_FORCE, 0.0)
    frame["base_x"] = SPEED * t
    frame["base_x_ref"] = PLANNED * t
    frame["base_yaw"] = np.linspace(0.0, -0.1, n)  # rad
    return frame


def _info(fall: Fall | None = None) -> RunInfo:
    return RunInfo(fall, (0.01, 0.03), MASS, G, 1e-3, 8000, "paper_pd")


def test_summary_of_synthetic_contacts():
    summary = summarize(_synthetic_log(), _info())
    # Hand counts: 25 touchdowns, each after a 12-row flight.
    assert summary.steps == N_STEPS
    assert summary.steps_with_flight == N_STEPS
    assert summary.mean_flight_time_s == pytest.approx(FLIGHT * DT, abs=1e-12)
    # 24 complete single supports (the first double support starts at row 0 and the
    # last stance runs to the end of the log; neither counts), each 0.18 s.
    assert summary.mean_support_time_s == pytest.approx(SUPPORT * DT, abs=1e-12)
    assert summary.mean_speed_m_s == pytest.approx(SPEED, rel=1e-12)
    assert summary.planned_speed_m_s == pytest.approx(PLANNED, rel=1e-12)
    # Over whole strides the feet push 18 of every 30 rows at 2.5 m·g: 1.5 m·g.
    assert summary.grf_mean_over_mg == pytest.approx(2.5 * SUPPORT / (SUPPORT + FLIGHT), rel=1e-12)
    # Yaw falls linearly by 0.1 rad over the log: that is its peak; the stride-mean
    # yaw falls by the slope times the 9 strides (540 rows) from the window's first
    # stride to its last.
    n = len(_synthetic_log())
    assert summary.heading_peak_deg == pytest.approx(math.degrees(0.1), rel=1e-9)
    assert summary.heading_drift_deg == pytest.approx(
        math.degrees(-0.1 / (n - 1) * 9 * 2 * (FLIGHT + SUPPORT)), rel=1e-9
    )
    assert summary.slip_m == pytest.approx(0.02)
    assert not summary.fell and summary.fall_reason is None
    assert summary.to_dict()["fall_time_s"] is None


def test_summary_of_a_fall_with_no_steps():
    log = _synthetic_log().iloc[:15]
    summary = summarize(log, _info(Fall(0.14, FallReason.TRUNK_TILT, "tilt")))
    assert summary.fell and summary.fall_time_s == 0.14 and summary.fall_reason == "trunk_tilt"
    assert summary.steps == 0 and summary.steps_with_flight == 0
    assert summary.to_dict()["mean_speed_m_s"] is None
    assert math.isnan(summary.mean_flight_time_s)


def test_summary_fields_are_the_contract():
    fields = set(summarize(_synthetic_log(), _info()).to_dict())
    assert fields == {
        "fell", "fall_time_s", "fall_reason", "steps", "steps_with_flight",
        "mean_speed_m_s", "planned_speed_m_s", "heading_drift_deg", "heading_peak_deg",
        "mean_flight_time_s", "mean_support_time_s", "grf_mean_over_mg", "slip_m",
        "robot_mass_kg", "dt_s", "controller",
    }  # fmt: skip


def test_contact_flags_without_force_are_no_contact():
    # The engine flags a sole grazing the ground at a few newtons: not a support.
    log = _synthetic_log()
    log["fz_left"] = np.where(log["contact_left"], 0.5 * CONTACT_FORCE_THRESHOLD_N, 0.0)
    summary = summarize(log, _info())
    # Only the right foot's 13 touchdowns remain (every second step); with the left
    # foot never down, each of the right foot's 13 air gaps is a flight.
    assert summary.steps == 13
    assert summary.steps_with_flight == 13


DT_FINE = 1e-3  # s per log row


def _fz(pattern: list[tuple[int, float]]) -> np.ndarray:
    """A force signal from (rows, force [N]) pieces at 1 ms rows."""
    return np.concatenate([np.full(rows, force) for rows, force in pattern])


def test_a_bounce_at_touchdown_is_one_landing_from_the_first_touch():
    # 100 ms in the air, a 3 ms first touch, a 14 ms bounce, then 154 ms of stance.
    fz = _fz([(100, 0.0), (3, 7000.0), (14, 0.0), (154, 3000.0), (100, 0.0)])
    on = foot_on_ground(fz, DT_FINE)
    assert np.flatnonzero(on)[[0, -1]].tolist() == [100, 100 + 3 + 14 + 154 - 1]
    # A 30 ms gap is a real lift: two contacts.
    fz = _fz([(100, 0.0), (50, 3000.0), (round(MIN_AIR_GAP_S / DT_FINE), 0.0), (50, 3000.0)])
    on = foot_on_ground(fz, DT_FINE)
    assert on.sum() == 100 and np.count_nonzero(np.diff(on.astype(int)) == 1) == 2


def test_a_brief_touch_is_not_a_step():
    touch_rows = round(MIN_CONTACT_S / DT_FINE) - 1  # 9 ms
    fz = _fz([(200, 0.0), (touch_rows, 2000.0), (200, 0.0), (150, 3000.0), (100, 0.0)])
    on = foot_on_ground(fz, DT_FINE)
    assert np.flatnonzero(on).tolist() == list(range(200 + touch_rows + 200, 550 + touch_rows))
    # Below the threshold nothing is contact, however long.
    assert not foot_on_ground(np.full(500, CONTACT_FORCE_THRESHOLD_N), DT_FINE).any()


def test_no_force_before_the_first_step_is_not_a_flight():
    # pybullet reports no contact force on the log's first row: a standing start is
    # on the ground from row 0, not a touchdown.
    fz = _fz([(1, 0.0), (500, 600.0)])
    assert foot_on_ground(fz, DT_FINE).all()


def test_heading_drift_is_the_stride_mean_and_peak_the_oscillation():
    log = _synthetic_log()
    t = log["t"].to_numpy()
    stride_s = 2 * (FLIGHT + SUPPORT) * DT
    drift_rad_s = -0.002
    # An oscillation of ±0.05 rad at stride frequency, whole periods between
    # touchdowns (they fall every FLIGHT + SUPPORT rows from row 10), on a slow turn.
    touchdown_s = 10 * DT + FLIGHT * DT
    log["base_yaw"] = 0.05 * np.sin(2 * np.pi * (t - touchdown_s) / stride_s) + drift_rad_s * t
    summary = summarize(log, _info())
    assert summary.heading_drift_deg == pytest.approx(
        math.degrees(drift_rad_s * 9 * stride_s), rel=1e-6
    )
    assert summary.heading_peak_deg > math.degrees(0.05)
