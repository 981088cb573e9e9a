from __future__ import annotations

import numpy as np
import pytest

from runpattern.errors import SimulationError
from runpattern.pattern.trajectory import Phase
from runpattern.sim.backend import BaseState, ContactReading, FootContacts
from runpattern.sim.recorder import Recorder, SlipRecorder, log_columns

JOINTS = ("l_knee", "r_knee")


def test_columns_are_exactly_the_contract():
    expected = [
        "t", "base_x", "base_y", "base_z", "base_roll", "base_pitch", "base_yaw",
        "base_vx", "base_vy", "base_vz",
        "q_l_knee", "q_r_knee", "dq_l_knee", "dq_r_knee",
        "tau_l_knee", "tau_r_knee", "power_l_knee", "power_r_knee",
        "tau_stop_l_knee", "tau_stop_r_knee", "tau_gear_l_knee", "tau_gear_r_knee",
        "fz_left", "fz_right", "contact_left", "contact_right",
        "q_ref_l_knee", "q_ref_r_knee", "dq_ref_l_knee", "dq_ref_r_knee",
        "base_x_ref", "base_y_ref", "base_z_ref", "base_vx_ref", "base_vy_ref", "base_vz_ref",
        "phase",
    ]  # fmt: skip
    assert log_columns(JOINTS) == expected


def _row(recorder: Recorder, t: float) -> int:
    base = BaseState(
        position_in_world=np.array([1.0, 2.0, 3.0]),
        orientation_xyzw=np.array([0.0, 0.0, 0.0, 1.0]),
        rpy_rad=np.array([0.1, 0.2, 0.3]),
        linear_velocity_in_world=np.array([4.0, 5.0, 6.0]),
        angular_velocity_in_world=np.zeros(3),
    )
    contacts = FootContacts(ContactReading(800.0, True), ContactReading(0.0, False))
    return recorder.record(
        t, base, np.array([0.5, 0.6]), np.array([2.0, -3.0]), np.array([100.0, 10.0]),
        np.array([0.0, -7.0]), contacts, np.array([0.55, 0.65]), np.array([2.5, -3.5]),
        np.array([1.1, 2.1, 3.1, 4.1, 5.1, 6.1]), int(Phase.LEFT_SUPPORT),
    )  # fmt: skip


def test_rows_hold_the_values_and_power_is_torque_times_velocity():
    recorder = Recorder(JOINTS, capacity_rows=5)
    assert _row(recorder, 0.0) == 0
    assert _row(recorder, 0.001) == 1
    recorder.set_gear_torque(0, np.array([90.0, 9.0]))
    frame = recorder.to_dataframe()
    assert len(frame) == 2
    assert list(frame.columns) == log_columns(JOINTS)
    row = frame.iloc[1]
    assert row["t"] == 0.001
    assert (row["base_x"], row["base_yaw"], row["base_vz"]) == (1.0, 0.3, 6.0)
    assert (row["q_r_knee"], row["dq_l_knee"], row["tau_r_knee"]) == (0.6, 2.0, 10.0)
    # power = τ·q̇: 100·2 = 200 W and 10·(−3) = −30 W.
    assert (row["power_l_knee"], row["power_r_knee"]) == (200.0, -30.0)
    assert (row["tau_stop_l_knee"], row["tau_stop_r_knee"]) == (0.0, -7.0)
    # The gearbox torque is known one step later: filled for row 0, not yet for row 1.
    assert (frame["tau_gear_l_knee"][0], frame["tau_gear_r_knee"][0]) == (90.0, 9.0)
    assert np.isnan(row["tau_gear_l_knee"]) and np.isnan(row["tau_gear_r_knee"])
    assert (row["fz_left"], row["fz_right"]) == (800.0, 0.0)
    assert frame["contact_left"].dtype == bool and row["contact_left"] and not row["contact_right"]
    assert (row["q_ref_l_knee"], row["dq_ref_r_knee"]) == (0.55, -3.5)
    assert (row["base_x_ref"], row["base_vz_ref"]) == (1.1, 6.1)
    assert row["phase"] == "left_support"


def test_full_recorder_refuses_rows():
    recorder = Recorder(JOINTS, capacity_rows=1)
    _row(recorder, 0.0)
    with pytest.raises(SimulationError, match="full"):
        _row(recorder, 0.001)
    with pytest.raises(SimulationError, match="row 1"):
        recorder.set_gear_torque(1, np.zeros(2))


def test_slip_is_foot_travel_between_touchdown_and_liftoff():
    positions = {0: np.array([0.0, 0.0]), 1: np.array([1.0, 0.0])}
    slips = SlipRecorder()
    slips.update((True, False), positions.__getitem__)  # left touches down at (0, 0)
    positions[0] = np.array([0.03, 0.04])
    slips.update((True, False), positions.__getitem__)  # still in contact: no query
    slips.update((False, True), positions.__getitem__)  # left lifts off 5 cm away
    positions[1] = np.array([1.0, 0.01])
    slips.update((False, False), positions.__getitem__)  # right lifts off 1 cm away
    assert slips.slips_m == pytest.approx([0.05, 0.01])
