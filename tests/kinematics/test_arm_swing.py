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


def test_table_of_a_tilted_swing_axis_stays_within_its_reach() -> None:
    """A shoulder-pitch axis turned about z (Romeo's: 0.42 rad off y) moves the wrist's x
    over less than the lever's length: the table spans 95 % of that x extent, and its
    angles put the wrist where it says (Rodrigues' rotation, to 1e-9 m)."""
    from runpattern.kinematics.arm_swing import ARM_REACH_FRACTION, ArmSwingTable

    tilt_rad = 0.42
    axis = np.array([np.sin(tilt_rad), np.cos(tilt_rad), 0.0])
    shoulder = np.array([0.0, 0.2, 0.4])  # [m]
    wrist = shoulder + np.array([0.03, 0.08, -0.38])  # hanging, a little forward [m]
    arm = ArmSwing("left", "left_arm", 0, 1.6, axis, shoulder, wrist)
    table = ArmSwingTable.from_arm(arm)  # raised ReachError when spanning the lever

    def wrist_x_m(angle_rad: float) -> float:
        u = wrist - shoulder
        c, s = np.cos(angle_rad), np.sin(angle_rad)
        turned = u * c + np.cross(axis, u) * s + axis * (axis @ u) * (1.0 - c)
        return float((shoulder + turned)[0])

    # The wrist's x over a full turn: its half-range is the x reach [m].
    sweep_m = [wrist_x_m(angle) for angle in np.linspace(-np.pi, np.pi, 20001)]
    reach_m = (max(sweep_m) - min(sweep_m)) / 2.0
    centre_m = (max(sweep_m) + min(sweep_m)) / 2.0 - wrist[0]
    assert reach_m < 0.98 * np.linalg.norm(wrist - shoulder)  # the tilt costs reach
    assert table.displacement_m[-1] - centre_m == pytest.approx(
        ARM_REACH_FRACTION * reach_m, rel=1e-6
    )
    assert centre_m - table.displacement_m[0] == pytest.approx(
        ARM_REACH_FRACTION * reach_m, rel=1e-6
    )
    for d, angle in zip(table.displacement_m[::50], table.angle_rad_table[::50], strict=True):
        assert wrist_x_m(angle - arm.nominal_angle_rad) - wrist[0] == pytest.approx(d, abs=1e-9)
