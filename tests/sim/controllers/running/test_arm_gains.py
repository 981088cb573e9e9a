"""Arm gains from inertia: the closed loop they give, and the discrete bound they respect."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from runpattern.errors import SimulationError
from runpattern.sim.controllers.running.arm_gains import (
    ARM_BANDWIDTH_PER_STRIDE,
    ARM_DAMPING_RATIO,
    arm_gains,
    arm_inertias_kgm2,
    stride_angular_frequency_rad_s,
)

ROBOT_YAML = Path(__file__).resolve().parents[4] / "robots" / "hrp1" / "robot.yaml"
DT_S = 1e-3


def test_gains_give_the_natural_frequency_and_damping_ratio() -> None:
    omega = 60.0
    gains = arm_gains({"a": 0.02, "b": 1.5}, omega, DT_S)
    for name, inertia in (("a", 0.02), ("b", 1.5)):
        kp, kv = gains[name].kp_Nm_rad, gains[name].kv_Nms_rad
        assert math.sqrt(kp / inertia) == pytest.approx(omega, rel=1e-12)
        assert kv / (2.0 * math.sqrt(kp * inertia)) == pytest.approx(ARM_DAMPING_RATIO, rel=1e-12)
    assert ARM_DAMPING_RATIO >= 0.7


def test_a_bandwidth_beyond_the_discrete_bound_is_refused() -> None:
    # b = 2ζ·ω_n·dt ≥ 2 diverges under semi-implicit Euler.
    with pytest.raises(SimulationError, match="unstable"):
        arm_gains({"l_wrist_pitch": 0.01}, 2.0 / (2.0 * ARM_DAMPING_RATIO * DT_S), DT_S)


def test_hrp1_arm_inertias_include_the_rotors_and_the_default_is_stable() -> None:
    from runpattern.robot.model import RobotModel

    robot = RobotModel.load(ROBOT_YAML)
    posture = robot.neutral_joint_angles_rad()
    names = [n for arm in robot.description.arms or () for n in arm.joint_names]
    inertias = arm_inertias_kgm2(robot, posture, names)
    rotors = dict(zip(robot.joint_names, robot.armature_kgm2, strict=True))
    for name in names:
        assert inertias[name] > rotors[name]
    # Table 1's stride: 2·(0.18 + 0.12) s; ω_n at least four times its 10.5 rad/s.
    stride = stride_angular_frequency_rad_s(0.18, 0.12)
    assert stride == pytest.approx(2.0 * np.pi / 0.6)
    assert ARM_BANDWIDTH_PER_STRIDE >= 4.0
    arm_gains(inertias, ARM_BANDWIDTH_PER_STRIDE * stride, DT_S)
