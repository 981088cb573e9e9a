"""The multibody ZMP of joint trajectories against the ZMP of simple motions worked by hand."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from runpattern.errors import KinematicsError
from runpattern.kinematics.multibody_zmp import multibody_motion, multibody_zmp_in_world
from runpattern.kinematics.whole_body import JointTrajectory
from runpattern.robot.model import IDENTITY_QUATERNION_XYZW, RobotModel, import_pinocchio

GRAVITY_M_S2 = 9.81
#: Sample period of the synthetic trajectories in [s].
PERIOD_S = 0.005
N_SAMPLES = 21
#: Sample period of the inverse-dynamics comparison in [s].
FINE_PERIOD_S = 0.001
#: Angular acceleration of the swinging hip in [rad/s²].
HIP_ACCELERATION_RAD_S2 = 20.0


def _trajectory(
    robot: RobotModel, base: np.ndarray, angles: np.ndarray, period_s: float = PERIOD_S
) -> JointTrajectory:
    """A trajectory through the base positions (N, 3) with the angles (n,) held."""
    n = base.shape[0]
    time_s = np.arange(n) * period_s
    q = np.tile(angles, (n, 1))
    com = np.array(
        [robot.com_in_world(robot.q_from(b, IDENTITY_QUATERNION_XYZW, angles)) for b in base]
    )
    return JointTrajectory(
        time_s=time_s,
        joint_names=robot.joint_names,
        q_ref_rad=q,
        dq_ref_rad_s=np.zeros_like(q),
        base_position_in_world=base,
        base_velocity_in_world=np.gradient(base, time_s, axis=0, edge_order=2),
        base_quaternion_xyzw=np.tile(IDENTITY_QUATERNION_XYZW, (n, 1)),
        com_target_in_world=com,
        com_error_m=np.zeros(n),
    )


def _bent_pose(robot: RobotModel) -> np.ndarray:
    """Neutral angles with every joint turned 0.1 rad toward the middle of its range."""
    angles = robot.neutral_joint_angles_rad()
    middle = 0.5 * (robot.lower_limits_rad + robot.upper_limits_rad)
    return np.asarray(angles + 0.1 * np.sign(middle - angles), dtype=float)


@pytest.mark.parametrize("robot_name", ["hrp1", "talos"])
def test_static_pose_zmp_is_com_ground_projection(robot_name: str, request) -> None:
    robot: RobotModel = request.getfixturevalue(robot_name)
    base = np.tile([0.3, -0.2, 0.75], (N_SAMPLES, 1))
    trajectory = _trajectory(robot, base, _bent_pose(robot))
    zmp = multibody_zmp_in_world(robot, trajectory, GRAVITY_M_S2)
    com = multibody_motion(robot, trajectory).com_in_world
    assert np.ptp(com[:, 0]) < 1e-12  # at rest
    np.testing.assert_allclose(zmp, com[:, :2], rtol=0.0, atol=1e-9)


def test_translating_rigid_robot_has_the_point_mass_zmp(talos: RobotModel) -> None:
    # Joints held, body accelerating at a (x) and b (y): no angular momentum about the
    # CoM, so p = c − c_z·c̈/g; a quadratic's second difference is exact.
    accel = np.array([1.5, -0.8])
    time_s = np.arange(N_SAMPLES) * PERIOD_S
    base = np.zeros((N_SAMPLES, 3))
    base[:, :2] = 0.5 * np.outer(time_s**2, accel)
    base[:, 2] = 0.8
    trajectory = _trajectory(talos, base, _bent_pose(talos))
    motion = multibody_motion(talos, trajectory)
    np.testing.assert_allclose(motion.angular_momentum_kg_m2_s, 0.0, atol=1e-9)
    zmp = motion.zmp_in_world(GRAVITY_M_S2, ground_height_m=0.1)
    c = motion.com_in_world
    expected = c[:, :2] - np.outer(c[:, 2] - 0.1, accel) / GRAVITY_M_S2
    np.testing.assert_allclose(zmp, expected, rtol=0.0, atol=1e-9)


def test_swinging_leg_zmp_matches_inverse_dynamics(talos: RobotModel) -> None:
    # A hip swinging at constant angular acceleration with the base held: the ZMP of
    # the ground wrench that pinocchio's inverse dynamics (RNEA) asks of the free
    # flyer, against the centroidal formula with its finite differences.
    pin = import_pinocchio()
    gravity_m_s2 = -float(talos.model.gravity.linear[2])
    n_samples = 41
    time_s = np.arange(n_samples) * FINE_PERIOD_S
    angles = np.tile(_bent_pose(talos), (n_samples, 1))
    hip = talos.joint_index(talos.leg("left").joint_names[0])
    angles[:, hip] += 0.5 * HIP_ACCELERATION_RAD_S2 * time_s**2
    base = np.tile([0.0, 0.0, 0.8], (n_samples, 1))
    held = _trajectory(talos, base, angles[0], FINE_PERIOD_S)
    trajectory = dataclasses.replace(
        held,
        q_ref_rad=angles,
        dq_ref_rad_s=HIP_ACCELERATION_RAD_S2 * _hip_column(time_s, hip, angles),
    )
    zmp = multibody_zmp_in_world(talos, trajectory, gravity_m_s2)
    acceleration = np.zeros(talos.model.nv)
    acceleration[6 + hip] = HIP_ACCELERATION_RAD_S2
    expected = np.empty((n_samples, 2))
    for k in range(n_samples):
        velocity = np.zeros(talos.model.nv)
        velocity[6:] = trajectory.dq_ref_rad_s[k]
        wrench = pin.rnea(
            talos.model, talos.data, trajectory.configuration(k), velocity, acceleration
        )
        force, moment = wrench[:3], wrench[3:6]  # on the base, about its origin, world axes
        origin = base[k]
        expected[k, 0] = origin[0] - (moment[1] + origin[2] * force[0]) / force[2]
        expected[k, 1] = origin[1] + (moment[0] - origin[2] * force[1]) / force[2]
    shift_m = np.max(np.abs(zmp[:, 0] - multibody_motion(talos, trajectory).com_in_world[:, 0]))
    assert shift_m > 0.002  # measured 3.4 mm: the swing moves the ZMP off the CoM projection
    # Finite differences of a smooth motion at 1 ms: inside, agreement to 0.01 mm; the
    # ends' one-sided differences to 0.02 mm (measured 17 µm).
    np.testing.assert_allclose(zmp[1:-1], expected[1:-1], rtol=0.0, atol=1e-5)
    np.testing.assert_allclose(zmp, expected, rtol=0.0, atol=2e-5)


def _hip_column(time_s: np.ndarray, hip: int, angles: np.ndarray) -> np.ndarray:
    """Joint rates (N, n) per unit hip acceleration: t in the hip's column, 0 elsewhere."""
    rates = np.zeros_like(angles)
    rates[:, hip] = time_s
    return rates


def test_non_uniform_grid_is_refused(hrp1: RobotModel) -> None:
    trajectory = _trajectory(hrp1, np.tile([0.0, 0.0, 0.7], (3, 1)), _bent_pose(hrp1))
    motion = dataclasses.replace(
        multibody_motion(hrp1, trajectory), time_s=np.array([0.0, 0.1, 0.3])
    )
    with pytest.raises(KinematicsError, match="uniform"):
        motion.zmp_in_world(GRAVITY_M_S2)
