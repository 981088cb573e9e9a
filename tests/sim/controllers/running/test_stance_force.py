"""Stance-force helpers and the pinocchio Jacobians they rely on (stabilised controller)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runpattern.sim.backend import BaseState
from runpattern.sim.controllers.running.estimate import StateEstimator, rotation_from_xyzw
from runpattern.sim.controllers.running.stance_force import (
    SoleLimits,
    clip_moment_to_sole,
    clip_to_friction_cone,
    joint_torques_from_wrench,
    leg_joint_accelerations,
    planted_leg_rates,
    tilt_for_moment,
)

ROBOT_YAML = Path(__file__).resolve().parents[4] / "robots" / "hrp1" / "robot.yaml"
LIMITS = SoleLimits(
    half_length_m=0.1, half_width_m=0.05, friction_coefficient=0.5, torsion_radius_m=0.04
)


@pytest.fixture(scope="module")
def robot():
    from runpattern.robot.model import RobotModel

    return RobotModel.load(ROBOT_YAML)


def _random_state(robot, rng: np.random.Generator) -> tuple[BaseState, np.ndarray]:
    quaternion = rng.normal(size=4)
    quaternion /= np.linalg.norm(quaternion)
    q = np.clip(
        rng.normal(scale=0.4, size=robot.n_joints), robot.lower_limits_rad, robot.upper_limits_rad
    )
    base = BaseState(
        position_in_world=rng.normal(size=3),
        orientation_xyzw=quaternion,
        rpy_rad=np.zeros(3),
        linear_velocity_in_world=np.zeros(3),
        angular_velocity_in_world=np.zeros(3),
    )
    return base, q


def _rotation_log(rotation: np.ndarray) -> np.ndarray:
    """Rotation vector of a small rotation (first order is enough for the step used)."""
    return 0.5 * np.array(
        [
            rotation[2, 1] - rotation[1, 2],
            rotation[0, 2] - rotation[2, 0],
            rotation[1, 0] - rotation[0, 1],
        ]
    )


def test_quaternion_matrix_is_a_rotation() -> None:
    rng = np.random.default_rng(3)
    quaternion = rng.normal(size=4)
    matrix = rotation_from_xyzw(quaternion / np.linalg.norm(quaternion))
    # Orthonormal with determinant +1 to round-off (1e-12).
    assert np.allclose(matrix @ matrix.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(matrix) == pytest.approx(1.0, abs=1e-12)


def test_leg_jacobians_match_finite_differences_of_the_sole_pose(robot) -> None:
    rng = np.random.default_rng(20261212)
    estimator = StateEstimator(robot, robot.joint_names)
    step_rad = 1e-6
    for _ in range(3):
        base, q = _random_state(robot, rng)
        state = estimator.measure(base, q, np.zeros(robot.n_joints))
        for leg, side in enumerate(("left", "right")):
            frame = robot.sole_frame(side)
            numeric = np.zeros((6, 6))
            for column, joint in enumerate(estimator.leg_array_indices[leg]):
                poses = []
                for sign in (1.0, -1.0):
                    shifted = q.copy()
                    shifted[joint] += sign * step_rad
                    config, _ = estimator.configuration(base, shifted, np.zeros(robot.n_joints))
                    poses.append(robot.frame_pose(config, frame))
                numeric[:3, column] = (poses[0].position_in_world - poses[1].position_in_world) / (
                    2 * step_rad
                )
                relative = poses[0].rotation_in_world @ poses[1].rotation_in_world.T
                numeric[3:, column] = _rotation_log(relative) / (2 * step_rad)
            # Central differences at 1e-6 rad: truncation ~1e-12, round-off ~1e-10 m/rad.
            np.testing.assert_allclose(state.leg_jacobians[leg], numeric, atol=1e-7)


def test_sole_velocity_is_the_jacobian_times_the_measured_rates(robot) -> None:
    rng = np.random.default_rng(7)
    estimator = StateEstimator(robot, robot.joint_names)
    base, q = _random_state(robot, rng)
    dq = rng.normal(size=robot.n_joints)
    step_s = 1e-6
    moved = estimator.measure(base, q + step_s * dq, np.zeros(robot.n_joints))
    back = estimator.measure(base, q - step_s * dq, np.zeros(robot.n_joints))
    state = estimator.measure(base, q, dq)
    numeric = (moved.sole_position_in_world - back.sole_position_in_world) / (2 * step_s)
    # Fixed base, joints moving: finite difference of FK to 1e-7 m/s.
    np.testing.assert_allclose(state.sole_velocity_in_world, numeric, atol=1e-7)


def test_joint_torques_do_the_virtual_work_of_the_wrench() -> None:
    rng = np.random.default_rng(11)
    jacobian = rng.normal(size=(6, 6))
    wrench = rng.normal(size=6) * 100.0
    tau = joint_torques_from_wrench(jacobian, wrench)
    rates = rng.normal(size=6)
    # The leg does work τ·q̇ = −W·(J q̇) on the ground (power balance of a massless leg).
    assert tau @ rates == pytest.approx(-(wrench @ (jacobian @ rates)), rel=1e-12)


def test_moment_clipped_to_the_sole_by_hand() -> None:
    # F_z = 1000 N: |M_x| ≤ 1000·0.05 = 50, |M_y| ≤ 1000·0.1 = 100, |M_z| ≤ 0.5·1000·0.04 = 20 N·m.
    clipped = clip_moment_to_sole(np.array([80.0, -30.0, -35.0]), 1000.0, np.eye(3), LIMITS)
    np.testing.assert_allclose(clipped, [50.0, -30.0, -20.0], atol=1e-12)


def test_moment_clipped_in_the_axes_of_a_turned_sole() -> None:
    # Sole turned 90° about z: its x axis is the world y axis, so a world-y moment
    # is an across-the-sole moment, bounded by F_z·w/2 = 50 N·m.
    turned = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    clipped = clip_moment_to_sole(np.array([0.0, 80.0, 0.0]), 1000.0, turned, LIMITS)
    np.testing.assert_allclose(clipped, [0.0, 50.0, 0.0], atol=1e-12)


def test_no_moment_without_normal_force() -> None:
    clipped = clip_moment_to_sole(np.array([5.0, 5.0, 5.0]), -10.0, np.eye(3), LIMITS)
    np.testing.assert_allclose(clipped, 0.0, atol=0.0)


def test_friction_cone_by_hand() -> None:
    # |F_xy| = 500 N > μ F_z = 0.4·1000: scaled by 0.8 to (240, 320).
    np.testing.assert_allclose(
        clip_to_friction_cone(np.array([300.0, 400.0, 1000.0]), 0.4), [240.0, 320.0, 1000.0]
    )
    np.testing.assert_allclose(
        clip_to_friction_cone(np.array([30.0, 40.0, 1000.0]), 0.4), [30.0, 40.0, 1000.0]
    )
    np.testing.assert_allclose(clip_to_friction_cone(np.array([30.0, 40.0, -5.0]), 0.4), 0.0)


def test_tilt_makes_the_wanted_moment_about_the_com() -> None:
    sole_to_com = np.array([0.05, -0.08, 0.8])  # c − p
    wanted = np.array([12.0, -30.0, 0.0])
    tilt = tilt_for_moment(wanted, sole_to_com)
    moment = np.cross(-sole_to_com, tilt)  # (p − c) × ΔF
    assert tilt[2] == 0.0
    # Roll and pitch exactly (1e-12 N·m); yaw is a side effect r_x ΔF_y − r_y ΔF_x.
    np.testing.assert_allclose(moment[:2], wanted[:2], atol=1e-12)


def _moving_state(robot, estimator, rng: np.random.Generator):
    """A random pose, base twist and joint rates with the left sole at rest."""
    base, q = _random_state(robot, rng)
    leg = estimator.leg_array_indices[0]
    # A running leg: hip pitch, knee, ankle pitch bent (a straight knee is singular).
    q[leg] = np.array([0.0, 0.0, -0.5, 1.0, -0.5, 0.0]) + rng.normal(scale=0.1, size=6)
    base = BaseState(
        position_in_world=base.position_in_world,
        orientation_xyzw=base.orientation_xyzw,
        rpy_rad=base.rpy_rad,
        linear_velocity_in_world=rng.normal(size=3),
        angular_velocity_in_world=rng.normal(size=3),
    )
    dq = rng.normal(size=robot.n_joints)
    state = estimator.measure(base, q, dq)
    _, v = estimator.configuration(base, q, dq)
    dq[leg] = planted_leg_rates(state.leg_jacobians[0], state.base_jacobians[0], v[:6])
    return base, q, dq


def _sole_positions(robot, config, v, a, step_s: float) -> list[np.ndarray]:
    """Left sole positions at −h, 0, h along q(t) = q ⊕ (t·v + t²·a/2) (second order)."""
    from runpattern.robot.model import import_pinocchio

    pin = import_pinocchio()
    return [
        robot.frame_pose(
            pin.integrate(robot.model, config, h * v + 0.5 * h * h * a), "l_sole"
        ).position_in_world
        for h in (-step_s, 0.0, step_s)
    ]


def test_leg_accelerations_give_the_wanted_sole_acceleration(robot) -> None:
    from runpattern.robot.model import BASE_NV

    rng = np.random.default_rng(20261213)
    estimator = StateEstimator(robot, robot.joint_names)
    leg = estimator.leg_array_indices[0]
    step_s = 1e-3
    for _ in range(3):
        base, q, dq = _moving_state(robot, estimator, rng)
        state = estimator.measure(base, q, dq)
        config, v = estimator.configuration(base, q, dq)
        a = rng.normal(size=robot.model.nv)
        for wanted in (np.zeros(3), rng.normal(size=3)):
            ddq = leg_joint_accelerations(
                state.leg_jacobians[0],
                state.base_jacobians[0],
                a[:BASE_NV],
                state.sole_drift_acceleration_in_world[0],
                np.concatenate((wanted, np.zeros(3))),
            )
            a[BASE_NV + estimator.to_model[leg]] = ddq
            p = _sole_positions(robot, config, v, a, step_s)
            acceleration = (p[0] - 2.0 * p[1] + p[2]) / step_s**2
            # Second difference at 1 ms: truncation ∝ h², measured ≤ 1.3e-4 m/s².
            np.testing.assert_allclose(acceleration, wanted, atol=1e-3)
            # The planted rates keep the sole still: central difference, ≤ 3e-5 m/s.
            np.testing.assert_allclose((p[2] - p[0]) / (2 * step_s), 0.0, atol=1e-3)
        # Without the drift term J̇·v the sole would accelerate (≥ 2 m/s² here).
        assert np.linalg.norm(state.sole_drift_acceleration_in_world[0, :3]) > 1.0
