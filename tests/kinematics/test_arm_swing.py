from __future__ import annotations

import numpy as np
import pytest

from runpattern.errors import ReachError
from runpattern.kinematics.arm_swing import ArmSwing
from runpattern.kinematics.whole_body import WholeBodyKinematics
from runpattern.robot.model import IDENTITY_QUATERNION_XYZW, RobotModel


@pytest.mark.parametrize("robot_name", ["hrp1", "talos", "g1"])
@pytest.mark.parametrize("side", ["left", "right"])
def test_wrist_reaches_the_asked_displacement(robot_name: str, side: str, request):
    robot: RobotModel = request.getfixturevalue(robot_name)
    nominal = WholeBodyKinematics(robot).nominal_rad
    swing = ArmSwing.from_robot(robot, side, nominal)
    displacement = np.linspace(-0.08, 0.08, 9)
    angles = swing.swing_angles_rad(displacement, np.zeros(9))
    wrist = robot.wrist_frame(side)
    base = np.array([0.3, -0.2, 0.9])  # the body anywhere: the displacement is waist-relative
    for d, angle in zip(displacement, angles, strict=True):
        joints = nominal.copy()
        joints[swing.joint_index] = angle
        q = robot.q_from(base, IDENTITY_QUATERNION_XYZW, joints)
        x_in_waist = robot.frame_pose(q, wrist).position_in_world[0] - base[0]
        assert x_in_waist - swing.wrist_in_body[0] == pytest.approx(d, abs=1e-12)  # m
    # Zero displacement is the nominal pose; the roots chosen stay on one branch.
    assert angles[4] == pytest.approx(swing.nominal_angle_rad, abs=1e-12)
    assert np.all(np.abs(np.diff(angles)) < 0.3)


def test_too_large_swing_raises_reach_error(hrp1: RobotModel):
    swing = ArmSwing.from_robot(hrp1, "left", WholeBodyKinematics(hrp1).nominal_rad)
    radius = np.linalg.norm(np.cross(swing.axis_in_body, swing.wrist_in_body - swing.point_in_body))
    with pytest.raises(ReachError) as caught:
        swing.swing_angles_rad(np.array([0.0, 5.0 * radius]), np.array([0.0, 0.7]))
    assert caught.value.limb == "left_arm"
    assert caught.value.time_s == 0.7
    assert caught.value.excess_m > 0.0


def test_tabulated_arm_swing_matches_eq_24(hrp1: RobotModel) -> None:
    from runpattern.kinematics.arm_swing import ArmSwingTable

    arm = ArmSwing.from_robot(hrp1, "left", WholeBodyKinematics(hrp1).nominal_rad)
    table = ArmSwingTable.from_arm(arm)
    displacements = np.linspace(-0.3, 0.3, 7)
    direct = arm.swing_angles_rad(displacements, np.zeros(7))
    tabulated = [table.angle_rad(d) for d in displacements]
    # Linear interpolation on a 401-point table: error below 1e-4 rad.
    np.testing.assert_allclose(tabulated, direct, atol=1e-4)
    # Beyond the reach the angle is held at the reach's end, not extrapolated.
    assert table.angle_rad(10.0) == pytest.approx(table.angle_rad_table[-1])
    assert table.nominal_rad == arm.nominal_angle_rad


def test_tabulated_rate_is_the_derivative_of_eq_24(hrp1: RobotModel) -> None:
    """dθ/dx of the table against central differences of the closed-form solve."""
    from runpattern.kinematics.arm_swing import ArmSwingTable

    arm = ArmSwing.from_robot(hrp1, "left", WholeBodyKinematics(hrp1).nominal_rad)
    table = ArmSwingTable.from_arm(arm)
    step_m = 1e-6
    for x in np.linspace(-0.2, 0.2, 5):
        ahead, behind = arm.swing_angles_rad(np.array([x + step_m, x - step_m]), np.zeros(2))
        # Interpolated gradient of a 401-point table: within 1 % of the derivative [rad/m].
        assert table.rate_rad_per_m(x) == pytest.approx((ahead - behind) / (2 * step_m), rel=1e-2)
    assert table.rate_rad_per_m(10.0) == 0.0
