"""Swing paths of the stabilised controller: boundary conditions and re-planning."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runpattern.errors import SimulationError
from runpattern.sim.controllers.running.swing import SwingLeg, SwingSettings, SwingTarget
from runpattern.sim.controllers.running.swing_planner import HermitePoint, advance, hermite

ROBOT_YAML = Path(__file__).resolve().parents[4] / "robots" / "hrp1" / "robot.yaml"
P0, V0 = np.array([-0.3, 0.1]), np.array([-3.3, 0.2])
P1, V1 = np.array([0.28, 0.12]), np.array([-1.6, -0.1])
DURATION_S = 0.42


def test_hermite_meets_both_ends() -> None:
    start = hermite(P0, V0, P1, V1, DURATION_S, 0.0)
    end = hermite(P0, V0, P1, V1, DURATION_S, DURATION_S)
    # Exact polynomial identities; round-off 1e-12.
    np.testing.assert_allclose(start.position_m, P0, atol=1e-12)
    np.testing.assert_allclose(start.velocity_m_s, V0, atol=1e-12)
    np.testing.assert_allclose(end.position_m, P1, atol=1e-12)
    np.testing.assert_allclose(end.velocity_m_s, V1, atol=1e-12)


def test_hermite_derivatives_match_finite_differences() -> None:
    h = 1e-6
    for s in (0.05, 0.2, 0.37):
        before = hermite(P0, V0, P1, V1, DURATION_S, s - h)
        after = hermite(P0, V0, P1, V1, DURATION_S, s + h)
        here = hermite(P0, V0, P1, V1, DURATION_S, s)
        # Central differences of a cubic: error from round-off only, ~1e-8.
        np.testing.assert_allclose(
            (after.position_m - before.position_m) / (2 * h), here.velocity_m_s, atol=1e-6
        )
        np.testing.assert_allclose(
            (after.velocity_m_s - before.velocity_m_s) / (2 * h), here.acceleration_m_s2, atol=1e-5
        )


def test_hermite_needs_a_positive_duration() -> None:
    with pytest.raises(SimulationError, match="duration_s"):
        hermite(P0, V0, P1, V1, 0.0, 0.0)


def test_replanning_at_a_fixed_target_follows_the_original_cubic() -> None:
    dt = 1e-3
    state = HermitePoint(P0, V0, np.zeros(2))
    n_steps = round(DURATION_S / dt) - 10
    for k in range(n_steps):
        state = advance(state, P1, V1, DURATION_S - k * dt, dt, min_remaining_s=0.005)
    planned = hermite(P0, V0, P1, V1, DURATION_S, n_steps * dt)
    # Re-planning from the reference state along an unchanged target is the same cubic (1e-9 m).
    np.testing.assert_allclose(state.position_m, planned.position_m, atol=1e-9)
    np.testing.assert_allclose(state.velocity_m_s, planned.velocity_m_s, atol=1e-7)


@pytest.fixture(scope="module")
def left_leg_ik():
    from runpattern.kinematics.leg_ik import make_leg_ik
    from runpattern.robot.model import RobotModel

    return make_leg_ik(RobotModel.load(ROBOT_YAML), "left")


def _swing(ik, lift_speed_m_s: float = 1.0, min_horizon_s: float = 0.02) -> SwingLeg:
    settings = SwingSettings(
        clearance_m=0.1,
        descent_s=0.12,
        approach_s=0.03,
        touchdown_vertical_speed_m_s=0.3,
        min_horizon_s=min_horizon_s,
        relative_to_pelvis=True,
        match_velocity=True,
        gain_ramp_s=0.02,
        lift_speed_m_s=lift_speed_m_s,
    )
    return SwingLeg(ik, settings, np.full(6, 1e4), np.full(6, 100.0))


def test_swing_starts_at_the_measured_foot_state(left_leg_ik) -> None:
    swing = _swing(left_leg_ik)
    sole = np.array([-0.25, 0.1, 0.0])
    sole_velocity = np.array([0.05, 0.02, 0.3])
    pelvis = np.array([0.05, 0.0, 0.73])
    pelvis_velocity = np.array([3.3, 0.2, 0.6])
    swing.lift_off(1.0, sole, sole_velocity, pelvis, pelvis_velocity, left_leg_ik.chain.seed_rad)
    np.testing.assert_allclose(swing.sole_reference_in_world(pelvis), sole, atol=1e-12)
    np.testing.assert_allclose(
        swing.horizontal_reference.velocity_m_s, (sole_velocity - pelvis_velocity)[:2], atol=1e-12
    )
    # Rising slower than lift_speed: the path starts at the least lift speed (1 m/s).
    assert swing.vertical_reference.velocity_m_s[0] == pytest.approx(1.0)


def test_swing_ends_with_the_commanded_relative_velocity(left_leg_ik) -> None:
    # Shortest horizon one step, so the last step lands exactly on the target.
    swing = _swing(left_leg_ik, min_horizon_s=1e-3)
    pelvis = np.array([0.0, 0.0, 0.73])
    swing.lift_off(
        0.0, np.array([-0.3, 0.1, 0.0]), np.zeros(3), pelvis, np.array([3.3, 0.0, 0.0]),
        left_leg_ik.chain.seed_rad,
    )  # fmt: skip
    relative_end = np.array([-1.65, 0.0])
    dt, duration = 1e-3, 0.4
    for k in range(round(duration / dt)):
        target = SwingTarget(
            time_to_touchdown_s=duration - k * dt,
            foot_in_world=np.array([1.6, 0.12, 0.0]),
            origin_at_touchdown_in_world=np.array([1.32, 0.0, 0.7]),
            relative_velocity_m_s=relative_end,
        )
        swing.step(target, dt)
    # At the touchdown time: relative place (0.28, 0.12) m and velocity (−1.65, 0) m/s
    # (polynomial identities, round-off 1e-9).
    np.testing.assert_allclose(swing.horizontal_reference.position_m, [0.28, 0.12], atol=1e-9)
    np.testing.assert_allclose(swing.horizontal_reference.velocity_m_s, relative_end, atol=1e-9)
    # The sole reaches the ground moving down at the touchdown speed (0.3 m/s).
    assert swing.vertical_reference.position_m[0] == pytest.approx(0.0, abs=1e-9)
    assert swing.vertical_reference.velocity_m_s[0] == pytest.approx(-0.3, abs=1e-9)


def test_sole_reference_acceleration_adds_the_origin_acceleration(left_leg_ik) -> None:
    swing = _swing(left_leg_ik)
    pelvis = np.array([0.0, 0.0, 0.73])
    swing.lift_off(
        0.0, np.array([-0.3, 0.1, 0.0]), np.zeros(3), pelvis, np.array([3.3, 0.0, 0.0]),
        left_leg_ik.chain.seed_rad,
    )  # fmt: skip
    target = SwingTarget(0.3, np.array([1.0, 0.12, 0.0]), np.array([0.7, 0.0, 0.7]), np.zeros(2))
    swing.step(target, 1e-3)
    origin_acceleration = np.array([2.0, -1.0, -9.81])
    acceleration = swing.sole_reference_acceleration_m_s2(origin_acceleration)
    # Horizontal: the path's relative acceleration plus the pelvis's; vertical: the
    # path's own (world heights), whatever the pelvis does. Exact sums (1e-12 m/s²).
    relative = swing.horizontal_reference.acceleration_m_s2
    np.testing.assert_allclose(acceleration[:2], relative + origin_acceleration[:2], atol=1e-12)
    assert acceleration[2] == pytest.approx(swing.vertical_reference.acceleration_m_s2[0])
    assert np.linalg.norm(relative) > 1.0


def test_feedforward_is_ramped_with_the_gains(left_leg_ik) -> None:
    seed = left_leg_ik.chain.seed_rad
    pelvis = np.array([0.0, 0.0, 0.73])
    sole = np.array([0.0, 0.1, 0.0])
    feedforward = np.arange(1.0, 7.0)
    torques = []
    for ff in (None, feedforward):
        swing = _swing(left_leg_ik)
        swing.lift_off(0.0, sole, np.zeros(3), pelvis, np.zeros(3), seed)
        # 5 ms after liftoff with a 20 ms ramp: a quarter of PD and feedforward.
        torques.append(
            swing.torques(0.005, 1e-3, sole, np.eye(3), pelvis, np.eye(3), seed, np.zeros(6), ff)
        )
    np.testing.assert_allclose(torques[1] - torques[0], 0.25 * feedforward, atol=1e-9)


def _yaw_about_z(angle_rad: float) -> np.ndarray:
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_swing_sole_yaw_turns_smoothly_from_its_liftoff_yaw(left_leg_ik) -> None:
    """The sole's yaw starts where the stance left it and reaches the touchdown yaw at rest."""
    swing = _swing(left_leg_ik)
    touchdown = left_leg_ik.chain.sole_rotation_in_body
    spun_rad = 0.3  # the stance foot turned 17° on the ground
    pelvis = np.array([0.0, 0.0, 0.73])
    swing.lift_off(
        0.0, np.array([-0.3, 0.1, 0.0]), np.zeros(3), pelvis, np.zeros(3),
        left_leg_ik.chain.seed_rad, _yaw_about_z(spun_rad) @ touchdown,
    )  # fmt: skip
    dt, duration = 1e-3, 0.4  # the approach (0.03 s) starts at 0.37 s
    yaws = []
    for k in range(round(duration / dt) + 1):
        target = SwingTarget(
            time_to_touchdown_s=duration - k * dt,
            foot_in_world=np.array([0.3, 0.1, 0.0]),
            origin_at_touchdown_in_world=pelvis,
            relative_velocity_m_s=np.zeros(2),
        )
        swing.step(target, dt)
        rotation = swing.sole_rotation_in_world(touchdown, k * dt)
        relative = rotation @ touchdown.T
        # Only the yaw turns: the relative rotation is about z (round-off, 1e-12).
        np.testing.assert_allclose(relative[2], [0.0, 0.0, 1.0], atol=1e-12)
        yaws.append(np.arctan2(relative[1, 0], relative[0, 0]))
    yaw = np.array(yaws)
    assert yaw[0] == pytest.approx(spun_rad, abs=1e-12)
    # From the approach on, the touchdown yaw exactly.
    np.testing.assert_allclose(yaw[370:], 0.0, atol=1e-12)
    # Monotone, and at rest in yaw at both ends: the quintic's slope there is
    # O(u²), under 1e-4 of the mean rate 0.3 rad / 0.37 s one step from either end.
    assert np.all(np.diff(yaw[:371]) <= 0.0)
    mean_rate = spun_rad / 0.37
    assert abs(yaw[1] - yaw[0]) / dt < 1e-4 * mean_rate
    assert abs(yaw[370] - yaw[369]) / dt < 1e-4 * mean_rate


def test_swing_without_a_measured_rotation_ends_at_the_touchdown_yaw(left_leg_ik) -> None:
    swing = _swing(left_leg_ik)
    touchdown = left_leg_ik.chain.sole_rotation_in_body
    swing.lift_off(
        0.0, np.array([-0.3, 0.1, 0.0]), np.zeros(3), np.zeros(3), np.zeros(3),
        left_leg_ik.chain.seed_rad,
    )  # fmt: skip
    np.testing.assert_array_equal(swing.sole_rotation_in_world(touchdown, 0.0), touchdown)
