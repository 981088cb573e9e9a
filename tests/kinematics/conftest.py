"""Robots and a synthetic pattern shared by the kinematics tests."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from runpattern.pattern.trajectory import GaitKind, Pattern
from runpattern.robot.model import RobotModel

REPO = Path(__file__).resolve().parents[2]

G1_YAML = """
name: g1
urdf: {package_share: example-robot-data, path: robots/g1_description/urdf/g1_29dof_rev_1_0.urdf}
body_frame: pelvis
legs:
  left:
    joints: [left_hip_pitch_joint, left_hip_roll_joint, left_hip_yaw_joint,
             left_knee_joint, left_ankle_pitch_joint, left_ankle_roll_joint]
    sole_frame: {parent: left_ankle_roll_link, offset_m: [0.035, 0.0, -0.035]}
  right:
    joints: [right_hip_pitch_joint, right_hip_roll_joint, right_hip_yaw_joint,
             right_knee_joint, right_ankle_pitch_joint, right_ankle_roll_joint]
    sole_frame: {parent: right_ankle_roll_link, offset_m: [0.035, 0.0, -0.035]}
arms:
  left:
    joints: [left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint,
             left_elbow_joint, left_wrist_roll_joint, left_wrist_pitch_joint, left_wrist_yaw_joint]
    swing_joints: [left_shoulder_pitch_joint, left_elbow_joint]
    wrist_frame: left_wrist_yaw_link
  right:
    joints: [right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint,
             right_elbow_joint, right_wrist_roll_joint, right_wrist_pitch_joint,
             right_wrist_yaw_joint]
    swing_joints: [right_shoulder_pitch_joint, right_elbow_joint]
    wrist_frame: right_wrist_yaw_link
stance: {foot_spacing_m: 0.23, knee_bend_rad: 0.6}
pendulum: {height_offset_m: 0.10}
"""


@pytest.fixture(scope="session")
def hrp1() -> RobotModel:
    return RobotModel.load(REPO / "robots" / "hrp1" / "robot.yaml")


@pytest.fixture(scope="session")
def talos() -> RobotModel:
    return RobotModel.load(REPO / "robots" / "talos" / "robot.yaml")


@pytest.fixture(scope="session")
def g1(tmp_path_factory: pytest.TempPathFactory) -> RobotModel:
    path = tmp_path_factory.mktemp("g1") / "robot.yaml"
    path.write_text(G1_YAML, encoding="utf-8")
    return RobotModel.load(path)


def synthetic_pattern(
    n_samples: int = 150,
    dt_s: float = 0.01,
    mass_height_m: float = 0.52,
    foot_spacing_m: float = 0.2,
    speed_m_s: float = 0.3,
    stride_m: float = 0.08,
    k_arm: float = -0.6,
) -> Pattern:
    """CoM moving forward with a sinusoidal height and sway; feet stepping in antiphase."""
    t = np.arange(n_samples) * dt_s
    phase = 2.0 * np.pi * t  # one stride per second
    com = np.stack(
        [speed_m_s * t, 0.02 * np.sin(phase), mass_height_m + 0.015 * np.sin(2.0 * phase)], axis=1
    )
    lift = 0.03
    left = np.stack(
        [
            speed_m_s * t + stride_m * np.sin(phase),
            np.full(n_samples, foot_spacing_m / 2.0),
            lift * np.maximum(np.sin(phase), 0.0),
        ],
        axis=1,
    )
    right = np.stack(
        [
            speed_m_s * t - stride_m * np.sin(phase),
            np.full(n_samples, -foot_spacing_m / 2.0),
            lift * np.maximum(-np.sin(phase), 0.0),
        ],
        axis=1,
    )
    zeros = np.zeros((n_samples, 3))
    return Pattern(
        kind=GaitKind.RUN,
        time_s=t,
        mass_position_in_world=com,
        mass_velocity_in_world=np.gradient(com, t, axis=0),
        mass_acceleration_in_world=zeros,
        left_foot_position_in_world=left,
        right_foot_position_in_world=right,
        left_foot_velocity_in_world=np.gradient(left, t, axis=0),
        right_foot_velocity_in_world=np.gradient(right, t, axis=0),
        contact_left=left[:, 2] == 0.0,
        contact_right=right[:, 2] == 0.0,
        phase=np.zeros(n_samples, dtype=np.int64),
        left_wrist_x_in_waist=k_arm * (left[:, 0] - com[:, 0]),
        right_wrist_x_in_waist=k_arm * (right[:, 0] - com[:, 0]),
        target_speed_m_s=np.full(n_samples, speed_m_s),
    )


@pytest.fixture(scope="session")
def make_pattern() -> Callable[..., Pattern]:
    return synthetic_pattern
