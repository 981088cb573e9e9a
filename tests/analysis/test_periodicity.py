"""The steady window on hand-built running logs: a transient, then a periodic run."""

from __future__ import annotations

import numpy as np
import pytest

from runpattern.analysis import airborne, steady_state_window, stride_table, touchdown_times_s
from runpattern.analysis.periodicity import (
    FLIGHT_TIME_TOLERANCE,
    PEAK_TOLERANCE,
    SPEED_TOLERANCE,
)
from runpattern.analysis.window import (
    MIN_STEADY_STRIDES,
    SOURCE_FALLBACK,
    SOURCE_STEADY_STATE,
)

ONSET_S = 3.5  # the transient ends here
SPEED_M_S = 3.0  # the builder's running speed [m/s]
STRIDE_S = 0.6  # the builder's stride [s]


def test_touchdowns_alternate_and_a_bounce_is_one_touchdown(make_running_log):
    for bounce in (False, True):
        run = make_running_log(duration_s=2.0, bounce=bounce)
        # right at 0.05 + 0.6 k s, left at 0.35 + 0.6 k s: exactly on the 1 ms grid
        expected = make_running_log.first_touchdown_s + make_running_log.step_s * np.arange(7)
        np.testing.assert_allclose(touchdown_times_s(run), expected, atol=1e-9)  # [s]


def test_flight_time_counts_a_bounce_gap(make_running_log):
    plain, bouncing = make_running_log(), make_running_log(bounce=True)
    table = stride_table(plain, 1.0, 8.0)
    flight = table.values[:, 1]
    # two flights of step − stance = 0.12 s per stride, to one sample
    step_s, stance_s = make_running_log.step_s, make_running_log.stance_s
    np.testing.assert_allclose(flight, 2 * (step_s - stance_s), atol=1e-9)  # [s]
    gap_s = 0.014  # per landing, two landings a stride
    np.testing.assert_allclose(stride_table(bouncing, 1.0, 8.0).values[:, 1], flight + 2 * gap_s)
    assert table.features[1].name == "flight time"
    assert airborne(plain).mean() == pytest.approx(0.4, abs=2e-3)  # 0.24 s of 0.6 s


def test_stride_features_are_hand_computed(make_running_log):
    table = stride_table(make_running_log(), 1.0, 8.0)
    # strides from the first touchdown at or after 1.0 s: 1.25, 1.85, ...
    assert table.bounds_s[0] == pytest.approx(1.25, abs=1e-9)
    np.testing.assert_allclose(np.diff(table.bounds_s), STRIDE_S, atol=1e-9)
    names = [feature.name for feature in table.features]
    assert names[:2] == ["stride speed", "flight time"]
    # knee (joint 1): peak |tau| = 2·100 N·m, peak |dq| = 2 rad/s; the elbow is not a key joint
    knee = names.index("peak |torque| l_knee")
    np.testing.assert_allclose(table.values[:, knee], 200.0, rtol=1e-4)  # grid within 1e-4
    assert not any("elbow" in name for name in names)
    np.testing.assert_allclose(table.values[:, 0], make_running_log.speed_m_s, rtol=1e-12)
    assert table.steady_changes().all()


def _transient_speed(time_s):
    """Speed rising to SPEED_M_S until ONSET_S, 20 %·e^(−t) ripple gone after it."""
    return np.where(time_s < ONSET_S, SPEED_M_S * (0.5 + 0.5 * time_s / ONSET_S), SPEED_M_S)


def _transient_amplitude(time_s):
    """Joint amplitudes 60 % larger at first, decaying, and constant from ONSET_S."""
    return np.where(time_s < ONSET_S, 1.0 + 0.6 * np.exp(-time_s / 1.5), 1.0)


@pytest.mark.parametrize("bounce", [False, True])
def test_window_starts_within_a_stride_of_the_onset(make_running_log, bounce):
    run = make_running_log(speed=_transient_speed, amplitude=_transient_amplitude, bounce=bounce)
    window = steady_state_window(run)
    assert window.source == SOURCE_STEADY_STATE
    assert abs(window.start_s - ONSET_S) <= STRIDE_S  # within one stride [s]
    assert window.start_s >= ONSET_S - STRIDE_S
    assert window.transient_strides > 0 and window.strides >= MIN_STEADY_STRIDES
    assert window.steps_from == "touchdowns"
    assert "transient" in window.note


def test_a_late_disturbance_moves_the_start_past_it(make_running_log):
    def late_kick(time_s):
        # one stride (from 6.05 s) with 30 % larger joint peaks
        return np.where((time_s >= 6.05) & (time_s < 6.65), 1.3, 1.0)

    window = steady_state_window(make_running_log(amplitude=late_kick, duration_s=11.0))
    # every later change must be steady: the window begins at the stride after the kick
    assert window.start_s == pytest.approx(6.65, abs=1e-9)
    assert "peak" in window.note


def test_a_never_periodic_run_falls_back_with_its_reason(make_running_log):
    def accelerating(time_s):
        return SPEED_M_S * 1.1 ** (time_s / STRIDE_S)  # 10 % faster every stride

    window = steady_state_window(make_running_log(speed=accelerating))
    assert window.source == SOURCE_FALLBACK
    assert window.start_s == 0.5  # the target speed time
    assert "stride speed" in window.note and "not periodic" in window.describe()


def test_too_few_strides_falls_back(make_running_log):
    window = steady_state_window(make_running_log(duration_s=3.0))
    assert window.source == SOURCE_FALLBACK
    assert f"fewer than {MIN_STEADY_STRIDES}" in window.note


def test_tolerances_and_builder_constants(make_running_log):
    assert (SPEED_TOLERANCE, FLIGHT_TIME_TOLERANCE, PEAK_TOLERANCE) == (0.03, 0.10, 0.10)
    assert (make_running_log.speed_m_s, make_running_log.stride_s) == (SPEED_M_S, STRIDE_S)
