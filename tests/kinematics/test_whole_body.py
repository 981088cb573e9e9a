from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from runpattern.errors import KinematicsError
from runpattern.kinematics.whole_body import (
    HELD_JOINT_LIMIT_MARGIN_RAD,
    WholeBodyKinematics,
    check_joint_limits,
    solve_whole_body,
)
from runpattern.robot.model import RobotModel

# The whole-body CoM must follow the pattern's mass to 1e-6 m (the iteration stops at 1e-9 m).
COM_TOL_M = 1e-6
# Soles on the pattern's foot positions, flat: 1e-9 m and 1e-9 (rotation-matrix entries).
SOLE_TOL_M = 1e-9


def _check_tracks_pattern(robot: RobotModel, pattern, trajectory):
    offset = robot.description.pendulum.height_offset_m
    for k in range(pattern.n_samples):
        q = trajectory.configuration(k)
        com = robot.com_in_world(q)
        wanted = pattern.mass_position_in_world[k] + np.array([0.0, 0.0, offset])
        assert np.linalg.norm(com - wanted) < COM_TOL_M
        feet = (pattern.left_foot_position_in_world[k], pattern.right_foot_position_in_world[k])
        for side, foot in zip(("left", "right"), feet, strict=True):
            sole = robot.frame_pose(q, robot.sole_frame(side))
            assert np.linalg.norm(sole.position_in_world - foot) < SOLE_TOL_M
            neutral = robot.frame_pose(robot.zero_configuration(), robot.sole_frame(side))
            assert np.allclose(sole.rotation_in_world, neutral.rotation_in_world, atol=1e-9)
    assert np.all(trajectory.com_error_m < COM_TOL_M)
    assert np.allclose(trajectory.base_quaternion_xyzw, [0.0, 0.0, 0.0, 1.0])


@pytest.mark.parametrize("robot_name", ["hrp1", "talos", "g1"])
def test_whole_body_com_follows_pattern(robot_name: str, request, make_pattern):
    robot: RobotModel = request.getfixturevalue(robot_name)
    pattern = make_pattern(foot_spacing_m=robot.description.stance.foot_spacing_m)
    trajectory = solve_whole_body(pattern, robot)
    _check_tracks_pattern(robot, pattern, trajectory)
    assert trajectory.q_ref_rad.shape == (pattern.n_samples, robot.n_joints)
    assert trajectory.joint_names == robot.joint_names
    # The references are smooth: no branch flip between 10 ms samples.
    assert np.max(np.abs(np.diff(trajectory.q_ref_rad, axis=0))) < 0.1


def test_whole_body_com_is_not_the_pelvis(hrp1: RobotModel, make_pattern):
    # With bent knees the whole-body CoM is not at a fixed point of the pelvis: the body
    # origin's offset from the CoM target changes as the legs move (mm scale).
    pattern = make_pattern()
    trajectory = solve_whole_body(pattern, hrp1)
    offset = trajectory.com_target_in_world - trajectory.base_position_in_world
    assert np.ptp(offset[:, 0]) > 1e-3


def test_rates_are_central_differences_of_angles(hrp1: RobotModel, make_pattern):
    pattern = make_pattern()
    trajectory = solve_whole_body(pattern, hrp1)
    dt = pattern.dt_s
    interior = (trajectory.q_ref_rad[2:] - trajectory.q_ref_rad[:-2]) / (2 * dt)
    assert np.allclose(trajectory.dq_ref_rad_s[1:-1], interior, atol=1e-9, rtol=0)  # rad/s
    # And consistent with the motion: integrating the rates (trapezoid) returns the angles
    # to O(dt²) · max|q'''| ~ 1e-3 rad over the run.
    integrated = trajectory.q_ref_rad[0] + np.concatenate(
        [
            np.zeros((1, hrp1.n_joints)),
            np.cumsum(
                0.5 * (trajectory.dq_ref_rad_s[1:] + trajectory.dq_ref_rad_s[:-1]) * dt, axis=0
            ),
        ]
    )
    assert np.max(np.abs(integrated - trajectory.q_ref_rad)) < 5e-3


def test_joint_limit_violation_names_joint_time_value(hrp1: RobotModel, make_pattern):
    pattern = make_pattern(n_samples=5)
    trajectory = WholeBodyKinematics(hrp1).solve(pattern)
    knee = hrp1.joint_index("l_knee")
    q = trajectory.q_ref_rad.copy()
    q[3, knee] = hrp1.upper_limits_rad[knee] + 0.1
    doctored = dataclasses.replace(trajectory, q_ref_rad=q)
    with pytest.raises(KinematicsError, match=r"'l_knee' at t = 0\.0300 s"):
        check_joint_limits(doctored, hrp1)


def test_pattern_out_of_reach_raises(hrp1: RobotModel, make_pattern):
    from runpattern.errors import ReachError

    pattern = make_pattern(n_samples=5, mass_height_m=1.2)
    with pytest.raises(ReachError) as caught:
        solve_whole_body(pattern, hrp1)
    assert caught.value.limb in ("left_leg", "right_leg")
    assert caught.value.time_s == 0.0


def test_robot_without_arms_solves(tmp_path, make_pattern):
    import yaml

    source = Path(__file__).resolve().parents[2] / "robots" / "hrp1" / "robot.yaml"
    data = yaml.safe_load(source.read_text(encoding="utf-8"))
    data["urdf"] = str(source.parent / data["urdf"])
    data.pop("actuators")
    data.pop("arms")
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    robot = RobotModel.load(path)
    pattern = make_pattern(n_samples=20)
    trajectory = solve_whole_body(pattern, robot)
    _check_tracks_pattern(robot, pattern, trajectory)


def test_held_joints_stay_off_their_stops(hrp1: RobotModel, make_pattern):
    # Arm joints other than the one that swings the arm (eq. 24) are held: HRP1's
    # straight elbow (0 rad) is its upper limit, so its reference sits the margin inside.
    pattern = make_pattern(foot_spacing_m=hrp1.description.stance.foot_spacing_m)
    trajectory = solve_whole_body(pattern, hrp1)
    held = [
        hrp1.joint_index(name)
        for arm in hrp1.description.arms or ()
        for name in arm.joint_names
        if name != arm.swing_joint_names[0]
    ]
    q = trajectory.q_ref_rad[:, held]
    lower, upper = hrp1.lower_limits_rad[held], hrp1.upper_limits_rad[held]
    tolerance_rad = 1e-12
    assert np.all(q >= lower + HELD_JOINT_LIMIT_MARGIN_RAD - tolerance_rad)
    assert np.all(q <= upper - HELD_JOINT_LIMIT_MARGIN_RAD + tolerance_rad)
    elbow = trajectory.joint_names.index("l_elbow")
    assert trajectory.q_ref_rad[0, elbow] == pytest.approx(
        hrp1.upper_limits_rad[hrp1.joint_index("l_elbow")] - HELD_JOINT_LIMIT_MARGIN_RAD
    )
