"""A swing foot turns with the shank where a flat sole would pass its ankle-pitch limit.

iCub (icub-models) has a ±35° ankle pitch: lifting a flat foot 5 cm would ask
46°. Its run spec solves only with the rule of :mod:`runpattern.kinematics.whole_body`;
checked here by forward kinematics: the stance feet stay on the pattern's
footholds and flat, a turned swing foot has its ankle-pitch axis where the flat
foot would have put it, and the whole-body CoM stays on the pattern.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runpattern.kinematics.whole_body import SwingAnkle, WholeBodyKinematics
from runpattern.robot.model import RobotModel
from runpattern.robot.roles import find_joint_roles
from runpattern.spec import load_spec

REPO = Path(__file__).resolve().parents[2]

#: FK against the pattern's footholds, in [m] (the leg IK converges to 1e-13).
POSITION_TOLERANCE_M = 1e-6
#: Sole orientation against flat, in [rad].
ANGLE_TOLERANCE_RAD = 1e-6
#: Whole-body CoM against the pattern, in [m] (the iteration stops at 1e-9 m).
COM_TOLERANCE_M = 1e-6


def test_clamp_keeps_angles_inside_bit_for_bit_and_stops_others_at_the_limit():
    ankle = SwingAnkle(joint_index=0, lower_rad=-0.6109, upper_rad=0.6109)
    inside = np.array([-0.6109, -0.3, 0.0, 0.123456789, 0.6109])
    assert np.array_equal(ankle.clamp(inside), inside)
    assert np.array_equal(ankle.clamp(np.array([-0.9, 0.7])), np.array([-0.6109, 0.6109]))


@pytest.fixture(scope="module")
def icub_run():
    pytest.importorskip("icub_models")
    spec = load_spec(REPO / "configs" / "icub_run.yaml", ["pattern.hold_steps=2"])
    robot = RobotModel.load(REPO / "robots" / "icub" / "robot.yaml")
    solution = spec.solve_gait(robot.description.pendulum.height_offset_m)
    trajectory = WholeBodyKinematics(robot).solve(solution.pattern)
    return robot, solution.pattern, trajectory


def _rotation_angle_rad(a: np.ndarray, b: np.ndarray) -> float:
    cosine = (np.trace(a.T @ b) - 1.0) / 2.0
    return float(np.arccos(np.clip(cosine, -1.0, 1.0)))


def test_icub_run_solves_within_limits_with_the_swing_ankles_at_their_stop(icub_run):
    robot, pattern, trajectory = icub_run
    roles = find_joint_roles(robot)
    q_zero = robot.zero_configuration()
    assert trajectory.com_error_m.max() < COM_TOLERANCE_M
    turned_somewhere = False
    for side, foot, contact in (
        ("left", pattern.left_foot_position_in_world, pattern.contact_left),
        ("right", pattern.right_foot_position_in_world, pattern.contact_right),
    ):
        sole = robot.sole_frame(side)
        ankle = roles.joint_of(side, "ankle_pitch")
        j = robot.joint_index(ankle)
        flat = robot.frame_pose(q_zero, sole)
        ankle_above_sole = robot.joint_axis(q_zero, ankle).origin_in_world - flat.position_in_world
        at_stop = np.isclose(trajectory.q_ref_rad[:, j], robot.lower_limits_rad[j], atol=0.0) | (
            np.isclose(trajectory.q_ref_rad[:, j], robot.upper_limits_rad[j], atol=0.0)
        )
        assert not np.any(at_stop & contact), f"{side}: a foot on the ground was turned"
        for k in range(0, pattern.n_samples, 7):
            q = trajectory.configuration(k)
            pose = robot.frame_pose(q, sole)
            turn = _rotation_angle_rad(pose.rotation_in_world, flat.rotation_in_world)
            if not at_stop[k]:
                # A flat sole on the pattern's foot position (stance and most of the swing).
                assert np.allclose(pose.position_in_world, foot[k], atol=POSITION_TOLERANCE_M)
                assert turn < ANGLE_TOLERANCE_RAD
                continue
            turned_somewhere = True
            # The ankle-pitch axis where the flat foot puts it; the foot turned about it.
            axis = robot.joint_axis(q, ankle)
            assert np.allclose(
                axis.origin_in_world, foot[k] + ankle_above_sole, atol=POSITION_TOLERANCE_M
            )
            relative = flat.rotation_in_world.T @ pose.rotation_in_world
            turn_axis = np.array(
                [relative[2, 1] - relative[1, 2], relative[0, 2] - relative[2, 0], 0.0]
            )
            assert abs(turn_axis[0]) < 1e-6 and abs(turn_axis[1]) > 0.0  # about y (pitch)
    assert turned_somewhere, "the spec never needed the rule: the test checks nothing"
    lower = robot.lower_limits_rad - 1e-9
    upper = robot.upper_limits_rad + 1e-9
    assert np.all((trajectory.q_ref_rad >= lower) & (trajectory.q_ref_rad <= upper))
