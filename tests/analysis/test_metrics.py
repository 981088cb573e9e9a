from __future__ import annotations

import math

import numpy as np
import pytest

from runpattern.analysis import (
    GEAR_QUANTITIES,
    METRIC_QUANTITIES,
    OPTIONAL_QUANTITIES,
    STOP_QUANTITIES,
    STOP_TORQUE_THRESHOLD_NM,
    halves_agreement,
    joint_metrics,
    metrics_frame,
    quantity_floor,
    steady_state_window,
    stop_contacts,
)
from runpattern.errors import ReportError

AMPLITUDE_RAD = 0.5
FREQUENCY_HZ = 2.0
TORQUE_AMPLITUDE_NM = 100.0
MASS_KG = 80.0
PEAK_SPEED_RAD_S = AMPLITUDE_RAD * 2 * math.pi * FREQUENCY_HZ
DT_S = 0.5e-3  # puts t = 1/16 s (peak of sin·cos at 2 Hz) on the grid


def _sine(torque_in_phase: bool):
    def signals(time_s):
        phase = 2 * np.pi * FREQUENCY_HZ * time_s
        dq = PEAK_SPEED_RAD_S * np.cos(phase)  # q = A sin(2πft)
        wave = np.cos(phase) if torque_in_phase else np.sin(phase)
        return dq, TORQUE_AMPLITUDE_NM * wave

    return signals


def _metrics_of(make_run, signals, window_s=(0.0, 2.0)):
    run = make_run(signals=signals, dt_s=DT_S, mass_kg=MASS_KG)
    return joint_metrics(run, steady_state_window(run, override_s=window_s))[0]


def test_torque_in_phase_with_speed(make_run):
    m = _metrics_of(make_run, _sine(torque_in_phase=True))
    peak_power_W = PEAK_SPEED_RAD_S * TORQUE_AMPLITUDE_NM
    # the grid holds t = 0, a peak of every signal: exact to rounding
    assert m.peak_abs_speed_rad_s == pytest.approx(PEAK_SPEED_RAD_S, rel=1e-12)
    assert m.peak_abs_torque_Nm == pytest.approx(TORQUE_AMPLITUDE_NM, rel=1e-12)
    assert m.peak_abs_power_W == pytest.approx(peak_power_W, rel=1e-12)
    # mean cos² over whole periods = 1/2, exact for uniform samples up to rounding
    assert m.mean_abs_power_W == pytest.approx(peak_power_W / 2, rel=1e-9)
    assert m.rms_torque_Nm == pytest.approx(TORQUE_AMPLITUDE_NM / math.sqrt(2), rel=1e-9)
    assert m.peak_power_per_kg_W_kg == pytest.approx(peak_power_W / MASS_KG, rel=1e-12)


def test_torque_in_quadrature_with_speed(make_run):
    m = _metrics_of(make_run, _sine(torque_in_phase=False))
    product_W = PEAK_SPEED_RAD_S * TORQUE_AMPLITUDE_NM
    # P = product·sin·cos = product/2 · sin(4πft): peak product/2, on the grid
    assert m.peak_abs_power_W == pytest.approx(product_W / 2, rel=1e-12)
    # mean |sin·cos| = 1/π; the rectangle rule on |sin| with kinks on the grid errs by
    # about (π/250)²/12 ≈ 1.3e-5 relative at 250 samples per half period
    assert m.mean_abs_power_W == pytest.approx(product_W / math.pi, rel=1e-4)
    assert m.rms_torque_Nm == pytest.approx(TORQUE_AMPLITUDE_NM / math.sqrt(2), rel=1e-9)


def test_torque_step(make_run):
    step_Nm = 300.0

    def signals(time_s):
        return np.zeros_like(time_s), np.where(time_s >= 1.0, step_Nm, 0.0)

    m = _metrics_of(make_run, signals, window_s=(0.5, 1.5))
    # half the window at 0, half at step_Nm: rms = step·√(1/2), exact on the grid
    assert m.rms_torque_Nm == pytest.approx(step_Nm * math.sqrt(0.5), rel=1e-9)
    assert m.peak_abs_torque_Nm == step_Nm
    assert m.peak_abs_power_W == 0.0
    assert m.mean_abs_power_W == 0.0


def test_window_limits_the_samples(make_run):
    def signals(time_s):
        return np.where(time_s >= 1.0, 7.0, 1.0), np.ones_like(time_s)

    assert _metrics_of(make_run, signals, window_s=(0.0, 1.0)).peak_abs_speed_rad_s == 1.0
    assert _metrics_of(make_run, signals, window_s=(0.0, 1.001)).peak_abs_speed_rad_s == 7.0


def test_time_average_weights_uneven_samples(make_run):
    run = make_run(duration_s=1.0)
    # keep every sample of [0, 0.5) s and only every 10th of [0.5, 1) s
    keep = (run.time_s < 0.5) | (np.arange(len(run.time_s)) % 10 == 0)
    log = run.log[keep].copy()
    joint = run.joints[0]
    log[f"power_{joint.name}"] = np.where(log["t"] < 0.45, 2.0, 4.0)  # [W]
    uneven = type(run).from_frames(log, dict(run.summary))
    m = joint_metrics(uneven, steady_state_window(uneven, override_s=(0.0, 0.9)))[0]
    # 0.45 s at 2 W, 0.45 s at 4 W (450 samples at 2 W against 90 at 4 W):
    # 3 W, whatever the sample counts (exact to rounding)
    assert m.mean_abs_power_W == pytest.approx(3.0, rel=1e-12)


def test_frame_has_one_row_per_joint(make_run):
    run = make_run()
    frame = metrics_frame(joint_metrics(run, steady_state_window(run)))
    assert list(frame.columns) == ["joint", "role", "side", *METRIC_QUANTITIES]
    assert frame["joint"].tolist() == [joint.name for joint in run.joints]


def test_window_of_another_run_is_refused(make_run):
    long_run, short_run = make_run(duration_s=3.0), make_run(duration_s=1.0)
    window = steady_state_window(long_run, override_s=(2.0, 2.5))
    with pytest.raises(ReportError, match="fewer than 2"):
        joint_metrics(short_run, window)


def _with_columns(run, columns):
    """The run with extra log columns (name → values)."""
    log = run.log.copy()
    for name, values in columns.items():
        log[name] = values
    return type(run).from_frames(log, dict(run.summary), name=run.name)


def test_old_logs_have_no_gear_or_stop_metrics(make_run):
    run = make_run()
    m = joint_metrics(run, steady_state_window(run, override_s=(0.0, 2.0)))[0]
    for quantity in OPTIONAL_QUANTITIES:
        assert not m.has(quantity) and math.isnan(m.value(quantity))


def test_gear_and_stop_torque_peak_and_rms(make_run):
    run = make_run(dt_s=DT_S)
    time_s = run.time_s
    gear_amplitude_Nm = 250.0
    stop_Nm = 40.0
    knee = run.joint("knee", "left")
    assert knee is not None
    run = _with_columns(
        run,
        {
            f"tau_gear_{knee.name}": gear_amplitude_Nm * np.cos(2 * np.pi * FREQUENCY_HZ * time_s),
            # on the stop for the first quarter of every second: 40 N·m
            f"tau_stop_{knee.name}": np.where(np.mod(time_s, 1.0) < 0.25, -stop_Nm, 0.0),
        },
    )
    by_joint = {m.joint: m for m in joint_metrics(run, steady_state_window(run, (0.0, 2.0)))}
    m = by_joint[knee.name]
    assert m.peak_abs_gear_torque_Nm == pytest.approx(gear_amplitude_Nm, rel=1e-12)
    assert m.rms_gear_torque_Nm == pytest.approx(gear_amplitude_Nm / math.sqrt(2), rel=1e-9)
    assert m.peak_abs_stop_torque_Nm == pytest.approx(stop_Nm, rel=1e-12)
    # a quarter of the time at 40 N·m: rms = 40·√(1/4) = 20 N·m, exact on the grid
    assert m.rms_stop_torque_Nm == pytest.approx(stop_Nm / 2, rel=1e-9)
    other = by_joint[run.joints[0].name]
    assert not other.has(GEAR_QUANTITIES[0]) and not other.has(STOP_QUANTITIES[0])

    contacts = stop_contacts(run, steady_state_window(run, (0.0, 2.0)))
    assert [contact.joint for contact in contacts] == [knee.name]
    contact = contacts[0]
    assert contact.duration_s == pytest.approx(0.5, abs=1e-9)  # 2 × 0.25 s
    assert contact.fraction == pytest.approx(0.25, abs=1e-9)
    assert contact.peak_abs_torque_Nm == stop_Nm


def test_a_stop_torque_at_the_threshold_is_no_contact(make_run):
    run = make_run()
    joint = run.joints[0]
    run = _with_columns(
        run, {f"tau_stop_{joint.name}": np.full(len(run.log), STOP_TORQUE_THRESHOLD_NM)}
    )
    assert stop_contacts(run, steady_state_window(run, (0.0, 2.0))) == ()


def test_halves_of_a_periodic_run_agree_and_of_a_growing_one_do_not(make_run):
    run = make_run()
    window = steady_state_window(run, (0.5, 2.5))
    agreement = halves_agreement(run, window)
    assert agreement.worst_relative_difference == pytest.approx(0.0, abs=1e-9)
    assert agreement.within_tolerance

    def growing(time_s):
        amplitude = np.where(time_s < 1.5, 1.0, 1.2)  # 20 % more in the second half
        return amplitude * np.cos(2 * np.pi * time_s), 100.0 * amplitude * np.sin(
            2 * np.pi * time_s
        )

    grown = make_run(signals=growing)
    agreement = halves_agreement(grown, steady_state_window(grown, (0.5, 2.5)))
    # peaks 1 vs 1.2 (speed, torque): |1.2 − 1| / 1.2; power 1 vs 1.44: 0.44 / 1.44
    assert agreement.worst_relative_difference == pytest.approx(0.44 / 1.44, rel=1e-6)
    assert agreement.quantity == "peak_abs_power_W" and not agreement.within_tolerance


def test_floors_per_quantity():
    assert quantity_floor("peak_abs_speed_rad_s", 100.0) == 0.1  # [rad/s]
    assert quantity_floor("rms_gear_torque_Nm", 100.0) == 1.0  # [N·m]
    assert quantity_floor("mean_abs_power_W", 100.0) == 1.0  # [W]
    assert quantity_floor("peak_power_per_kg_W_kg", 100.0) == pytest.approx(0.01)  # [W/kg]
