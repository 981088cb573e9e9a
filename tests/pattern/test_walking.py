"""Walking pattern by ZMP preview control: speed, rest, feet, ZMP in the support polygon."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from runpattern.errors import ParameterError, PatternError
from runpattern.pattern.trajectory import GaitKind, Pattern, Phase
from runpattern.pattern.walking import (
    WalkingParameters,
    correct_walking_pattern,
    footstep_plan,
    generate_walking_pattern,
    zmp_tracking,
)

# Sole rectangle around the sole centre, 0.24 m long and 0.14 m wide.
SOLE_HALF_SIZE_M = np.array([0.12, 0.07])
# Slack of the polygon test for round-off, in [m].
POLYGON_TOLERANCE_M = 1e-9


@pytest.fixture(scope="module")
def params() -> WalkingParameters:
    return WalkingParameters()


@pytest.fixture(scope="module")
def pattern(params: WalkingParameters) -> Pattern:
    return generate_walking_pattern(params)


def _sole_corners(centre: np.ndarray) -> np.ndarray:
    signs = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]])
    return centre[:2] + signs * SOLE_HALF_SIZE_M


def _inside_support_polygon(pattern: Pattern, zmp: np.ndarray) -> np.ndarray:
    inside = np.empty(pattern.n_samples, dtype=bool)
    for i in range(pattern.n_samples):
        corners = []
        if pattern.contact_left[i]:
            corners.append(_sole_corners(pattern.left_foot_position_in_world[i]))
        if pattern.contact_right[i]:
            corners.append(_sole_corners(pattern.right_foot_position_in_world[i]))
        hull = ConvexHull(np.vstack(corners))
        inside[i] = np.all(hull.equations @ np.append(zmp[i], 1.0) <= POLYGON_TOLERANCE_M)
    return inside


def test_pattern_is_a_walk_with_its_reference(pattern: Pattern) -> None:
    assert pattern.kind is GaitKind.WALK
    assert pattern.zmp_reference_in_world is not None
    assert pattern.dt_s == pytest.approx(0.005)
    assert set(np.unique(pattern.phase)) == {
        int(Phase.DOUBLE_SUPPORT),
        int(Phase.LEFT_SUPPORT),
        int(Phase.RIGHT_SUPPORT),
    }


def test_speed_over_the_steady_steps(pattern: Pattern, params: WalkingParameters) -> None:
    # Average CoM speed over each stride (two steps) of steps 3..7 of 10: 0.5 m/s to 1 %.
    # Measured: 0.4974, 0.4997, 0.49996, 0.499995, 0.4990 m/s.
    plan = footstep_plan(params)
    x = pattern.mass_position_in_world[:, 0]
    for k in range(2, 7):
        start = plan.walk_start_time_s + k * params.step_period_s
        i, j = (
            round(t / params.sample_period_s) for t in (start, start + 2 * params.step_period_s)
        )
        speed = (x[j] - x[i]) / (pattern.time_s[j] - pattern.time_s[i])
        assert speed == pytest.approx(params.speed_m_s, rel=0.01)


def test_starts_and_ends_at_rest(pattern: Pattern, params: WalkingParameters) -> None:
    velocity = pattern.mass_velocity_in_world
    acceleration = pattern.mass_acceleration_in_world
    # The preview sees the first reference change only within its window: exact rest before.
    still = pattern.time_s < params.stand_time_s - params.preview_window_s
    assert np.any(still)
    np.testing.assert_array_equal(velocity[still], 0.0)
    np.testing.assert_array_equal(acceleration[still], 0.0)
    # After 2 s of standing, measured |v| = 0.12 mm/s, |a| = 0.40 mm/s²; bounds 0.5 mm/s,
    # 2 mm/s².
    assert np.linalg.norm(velocity[-1]) < 5e-4
    assert np.linalg.norm(acceleration[-1]) < 2e-3
    # It ends between the feet, which stand side by side (1 mm).
    plan = footstep_plan(params)
    np.testing.assert_allclose(
        pattern.mass_position_in_world[-1, :2],
        [(params.n_steps - 1) * plan.step_length_m, 0.0],
        atol=1e-3,
    )
    final_x = (params.n_steps - 1) * plan.step_length_m
    for feet in (pattern.left_foot_position_in_world, pattern.right_foot_position_in_world):
        np.testing.assert_allclose(feet[[0, -1], 0], [0.0, final_x], atol=1e-12)
    np.testing.assert_allclose(pattern.left_foot_velocity_in_world[[0, -1]], 0.0)
    np.testing.assert_allclose(pattern.right_foot_velocity_in_world[[0, -1]], 0.0)


def test_target_speed_is_zero_while_standing(pattern: Pattern, params: WalkingParameters) -> None:
    plan = footstep_plan(params)
    slack_s = 1e-6  # far below the 5 ms sample period, far above round-off
    standing = (pattern.time_s < plan.walk_start_time_s - slack_s) | (
        pattern.time_s > plan.walk_end_time_s + slack_s
    )
    np.testing.assert_array_equal(pattern.target_speed_m_s[standing], 0.0)
    np.testing.assert_array_equal(pattern.target_speed_m_s[~standing], params.speed_m_s)


def test_com_height_is_the_pendulum_coordinate() -> None:
    params = WalkingParameters(com_height_m=0.8, height_offset_m=0.279)
    pattern = generate_walking_pattern(params)
    np.testing.assert_allclose(pattern.mass_position_in_world[:, 2], 0.521, atol=1e-15)
    np.testing.assert_array_equal(pattern.mass_velocity_in_world[:, 2], 0.0)
    np.testing.assert_array_equal(pattern.ground_force_over_mg(params.gravity_m_s2), 1.0)


def test_swing_feet_at_rest_at_lift_off_and_touch_down(pattern: Pattern) -> None:
    # Last sample on the ground: v = 0. First sample in the air, s = 5 ms / 0.48 s: the
    # min-jerk profile gives |v| ≈ 30 s² · 0.6 m / 0.48 s with the bump ≈ 4.5 mm/s
    # (measured 4.50 mm/s, 2.88 mm/s for the half swings), below 1 % of the peak swing
    # speed (2.34 m/s); a profile with non-zero acceleration at the ends (cubic
    # smoothstep) would give ≈ 4 %.
    for contact, velocity in (
        (pattern.contact_left, pattern.left_foot_velocity_in_world),
        (pattern.contact_right, pattern.right_foot_velocity_in_world),
    ):
        change = np.flatnonzero(np.diff(contact.astype(int)))
        assert change.size == 2 * 5  # five swings per foot, lift-off and touch-down each
        on_ground = np.where(contact[change], change, change + 1)
        in_air = np.where(contact[change], change + 1, change)
        speed = np.linalg.norm(velocity, axis=1)
        np.testing.assert_array_equal(speed[on_ground], 0.0)
        assert np.all(speed[in_air] > 0.0)  # the first airborne sample is s = dt / T_ss
        assert np.all(speed[in_air] < 0.01 * speed.max())


def test_zmp_of_generated_com_tracks_the_reference(
    pattern: Pattern, params: WalkingParameters
) -> None:
    tracking = zmp_tracking(pattern, params)
    # Measured: max 8.5 mm (at the corners of the reference), rms 1.3 mm.
    assert tracking.max_error_m < 0.015
    assert tracking.rms_error_m < 0.003
    # The ZMP is the cart-table formula applied to the stored CoM (hand check, one sample).
    i = pattern.n_samples // 2
    expected = (
        pattern.mass_position_in_world[i, :2]
        - params.com_height_m / params.gravity_m_s2 * pattern.mass_acceleration_in_world[i, :2]
    )
    np.testing.assert_allclose(tracking.zmp_in_world[i], expected, atol=1e-15)


def test_zmp_stays_in_the_support_polygon(pattern: Pattern, params: WalkingParameters) -> None:
    tracking = zmp_tracking(pattern, params)
    inside = _inside_support_polygon(pattern, tracking.zmp_in_world)
    assert np.mean(inside) >= 0.99  # measured: 100 % of the samples
    reference_inside = _inside_support_polygon(pattern, tracking.zmp_reference_in_world)
    assert np.all(reference_inside)


def test_arm_swing_follows_eq_24(pattern: Pattern, params: WalkingParameters) -> None:
    relative = pattern.left_foot_position_in_world[:, 0] - pattern.mass_position_in_world[:, 0]
    np.testing.assert_allclose(pattern.left_wrist_x_in_waist, params.arm_swing_gain * relative)


def test_zmp_tracking_needs_a_reference(pattern: Pattern, params: WalkingParameters) -> None:
    bare = dataclasses.replace(pattern, zmp_reference_in_world=None)
    with pytest.raises(PatternError, match="ZMP reference"):
        zmp_tracking(bare, params)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("speed_m_s", -0.5),
        ("step_period_s", 0.0),
        ("double_support_ratio", 1.0),
        ("double_support_ratio", 0.0),
        ("step_width_m", -0.2),
        ("swing_height_m", 0.0),
        ("n_steps", 1),
        ("n_steps", 4.5),
        ("com_height_m", float("nan")),
        ("height_offset_m", 0.8),
        ("preview_window_s", 0.3),
        ("weight_zmp_error", 0.0),
        ("weight_jerk", -1.0),
        ("sample_period_s", 0.1),
        ("stand_time_s", 0.0),
        ("arm_swing_gain", float("inf")),
        ("gravity_m_s2", 0.0),
        ("speed_m_s", "fast"),
        ("n_steps", True),
    ],
)
def test_bad_parameters_raise_parameter_error_naming_the_field(field: str, value: Any) -> None:
    params = dataclasses.replace(WalkingParameters(), **{field: value})
    with pytest.raises(ParameterError) as caught:
        generate_walking_pattern(params)
    assert caught.value.parameter == field
    assert field in str(caught.value)


def _synthetic_multibody_zmp(pattern: Pattern, params: WalkingParameters) -> np.ndarray:
    """A robot with heavy legs, made up: the cart-table ZMP plus a swing-driven offset.

    The offset (up to 123 mm) follows the feet, not the CoM, as a swing leg's
    angular momentum does: −(mass ratio 0.2)·(height 0.4 m)/g times the feet's
    summed horizontal acceleration, differenced on the pattern's grid.
    """
    period_s = params.sample_period_s
    feet = pattern.left_foot_position_in_world[:, :2] + pattern.right_foot_position_in_world[:, :2]
    feet_acceleration = np.gradient(np.gradient(feet, period_s, axis=0), period_s, axis=0)
    offset = -0.2 * 0.4 / params.gravity_m_s2 * feet_acceleration
    return zmp_tracking(pattern, params).zmp_in_world + offset


def test_correction_takes_out_a_multibody_zmp_error(
    pattern: Pattern, params: WalkingParameters
) -> None:
    reference = pattern.zmp_reference_in_world
    assert reference is not None
    before = np.max(np.linalg.norm(_synthetic_multibody_zmp(pattern, params) - reference, axis=1))
    corrected = pattern
    errors_m = []
    for _ in range(2):
        error = reference - _synthetic_multibody_zmp(corrected, params)
        corrected = correct_walking_pattern(corrected, params, error)
        errors_m.append(
            np.max(np.linalg.norm(_synthetic_multibody_zmp(corrected, params) - reference, axis=1))
        )
    # Measured: 123 mm before, 4.6 / 3.9 mm after one / two corrections (the cart
    # table's own tracking error, 8.5 mm at the reference's corners, is taken out too).
    assert before > 0.1
    assert errors_m[0] < 0.006
    assert errors_m[1] <= errors_m[0]
    # Only the CoM moves, horizontally; feet and reference are kept.
    np.testing.assert_array_equal(
        corrected.left_foot_position_in_world, pattern.left_foot_position_in_world
    )
    np.testing.assert_array_equal(corrected.zmp_reference_in_world, reference)
    np.testing.assert_array_equal(
        corrected.mass_position_in_world[:, 2], pattern.mass_position_in_world[:, 2]
    )


def test_correction_refuses_an_error_of_the_wrong_shape(
    pattern: Pattern, params: WalkingParameters
) -> None:
    with pytest.raises(PatternError, match="zmp_error_m"):
        correct_walking_pattern(pattern, params, np.zeros((pattern.n_samples, 3)))
