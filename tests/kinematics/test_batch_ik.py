"""The batched IK (leg closed form on N poses, CoM of N configurations, the whole-body
iteration on every sample at once) against the per-sample path and pinocchio."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runpattern.errors import KinematicsError, ReachError
from runpattern.kinematics.analytic import AnalyticLegIK
from runpattern.kinematics.centre_of_mass import BatchCentreOfMass
from runpattern.kinematics.leg_ik import LegChain, make_leg_ik
from runpattern.kinematics.whole_body import WholeBodyKinematics
from runpattern.robot.model import IDENTITY_QUATERNION_XYZW, RobotModel

SIDES = ("left", "right")
N_POSES = 300
# Batched and per-sample angles of the same pose and reference: the same to 1e-9 rad.
SAME_ANGLES_RAD = 1e-9
# FK(IK(x)) = x: sole position to 1e-9 m, orientation (log of the rotation error) to 1e-9 rad.
POSITION_TOL_M = 1e-9
ANGLE_TOL_RAD = 1e-9
# Batched CoM against pinocchio's centerOfMass: round-off of a sum of ~30 bodies, 1e-12 m.
COM_ROUNDOFF_M = 1e-12
# Whole body: both paths iterate the CoM to 1e-12 m; angles then agree to 1e-9 rad and the
# body position to 1e-9 m (about 10 rad/m of leg sensitivity times the tolerance, and margin).
TIGHT_COM_TOL_M = 1e-12
SAME_BASE_M = 1e-9


def _random_angles(chain: LegChain, rng: np.random.Generator, n: int) -> np.ndarray:
    """Angles inside the middle 60 % of each joint's range, knee bent (reachable poses)."""
    low, high = chain.lower_limits_rad, chain.upper_limits_rad
    angles = low + (high - low) * rng.uniform(0.2, 0.8, (n, chain.n_joints))
    angles[:, 3] = np.maximum(angles[:, 3], 0.3)
    return angles


def _poses(chain: LegChain, angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    poses = [chain.sole_pose_in_body(a) for a in angles]
    return np.array([p for p, _ in poses]), np.array([r for _, r in poses])


def _pinocchio_sole(robot: RobotModel, chain: LegChain, angles: np.ndarray):
    q = robot.zero_configuration()
    q[[7 + i for i in chain.joint_indices]] = angles
    return robot.frame_pose(q, robot.sole_frame(chain.side))


@pytest.mark.parametrize("side", SIDES)
@pytest.mark.parametrize("robot_name", ["hrp1", "talos"])
def test_batched_closed_form_matches_per_sample(robot_name: str, side: str, request):
    import pinocchio as pin

    robot: RobotModel = request.getfixturevalue(robot_name)
    solver = make_leg_ik(robot, side)
    assert isinstance(solver, AnalyticLegIK)
    chain = solver.chain
    rng = np.random.default_rng(12)
    truth = _random_angles(chain, rng, N_POSES)
    positions, rotations = _poses(chain, truth)
    reference = truth + rng.normal(0.0, 0.5, truth.shape)  # far off: no warm start needed
    time_s = np.arange(N_POSES) * 1e-3
    batched = solver.solve_batch(time_s, positions, rotations, reference)
    per_sample = np.array(
        [solver.solve(positions[k], rotations[k], reference[k], time_s[k]) for k in range(N_POSES)]
    )
    assert np.max(np.abs(batched - per_sample)) < SAME_ANGLES_RAD
    # FK(IK(x)) = x on both paths, FK by pinocchio (not the chain's own product of exponentials).
    for angles in (batched, per_sample):
        for k in range(0, N_POSES, 10):
            reached = _pinocchio_sole(robot, chain, angles[k])
            assert np.linalg.norm(reached.position_in_world - positions[k]) < POSITION_TOL_M
            error = reached.rotation_in_world.T @ rotations[k]
            assert np.linalg.norm(pin.log3(error)) < ANGLE_TOL_RAD


def test_batched_closed_form_one_rotation_for_all(hrp1: RobotModel):
    solver = make_leg_ik(hrp1, "left")
    chain = solver.chain
    rng = np.random.default_rng(3)
    truth = _random_angles(chain, rng, 50)
    truth[:, [0, 1]] = 0.0  # hip yaw and roll 0 ...
    truth[:, 5] = 0.0
    truth[:, 4] = -truth[:, 2] - truth[:, 3]  # ... and the ankle pitch cancelling: sole flat
    positions, rotations = _poses(chain, truth)
    assert np.allclose(rotations, chain.sole_rotation_in_body, atol=1e-12)
    time_s = np.zeros(50)
    one = solver.solve_batch(time_s, positions, chain.sole_rotation_in_body, truth)
    each = solver.solve_batch(time_s, positions, rotations, truth)
    assert np.max(np.abs(one - each)) < SAME_ANGLES_RAD
    assert np.max(np.abs(one - truth)) < SAME_ANGLES_RAD


def test_numeric_batch_is_the_per_sample_solve(g1: RobotModel):
    solver = make_leg_ik(g1, "right")
    assert not isinstance(solver, AnalyticLegIK)
    chain = solver.chain
    rng = np.random.default_rng(5)
    truth = _random_angles(chain, rng, 10)
    positions, rotations = _poses(chain, truth)
    reference = truth + rng.normal(0.0, 0.05, truth.shape)
    time_s = np.zeros(10)
    batched = solver.solve_batch(time_s, positions, rotations, reference)
    per_sample = np.array(
        [solver.solve(positions[k], rotations[k], reference[k], 0.0) for k in range(10)]
    )
    assert np.array_equal(batched, per_sample)


def _too_far(solver: AnalyticLegIK) -> np.ndarray:
    """A sole 50 mm beyond the straight leg, below the hip."""
    leg_length_m = np.linalg.norm(solver.hip_in_body - solver.ankle_in_body)
    ankle_to_sole = solver.chain.sole_position_in_body - solver.ankle_in_body
    return solver.hip_in_body + ankle_to_sole + np.array([0.0, 0.0, -(leg_length_m + 0.05)])


def test_batched_reach_error_is_the_per_sample_one(hrp1: RobotModel):
    solver = make_leg_ik(hrp1, "right")
    assert isinstance(solver, AnalyticLegIK)
    chain = solver.chain
    reachable = chain.sole_pose_in_body(chain.seed_rad)[0]
    positions = np.array([reachable, reachable, _too_far(solver), _too_far(solver)])
    time_s = np.array([1.0, 1.125, 1.25, 1.375])
    reference = np.tile(chain.seed_rad, (4, 1))
    with pytest.raises(ReachError) as per_sample:
        solver.solve(positions[2], chain.sole_rotation_in_body, chain.seed_rad, 1.25)
    with pytest.raises(ReachError) as batched:
        solver.solve_batch(time_s, positions, chain.sole_rotation_in_body, reference)
    assert str(batched.value) == str(per_sample.value)
    assert "right_leg" in str(batched.value) and "1.2500 s" in str(batched.value)
    # Clamped, the batch reports each sample's shortfall instead (m).
    _, shortfall = solver.solve_batch_clamped(
        time_s, positions, chain.sole_rotation_in_body, reference
    )
    assert np.allclose(shortfall.excess_m, [0.0, 0.0, 0.05, 0.05], atol=1e-9)


def test_batched_subproblem_2_shortfall_is_the_per_sample_one():
    # The ankle and hip steps (subproblem 2) fail only when p and q cannot be matched by
    # the two rotations: here q lies farther from the meeting point than p.
    from runpattern.kinematics.analytic import _subproblem_2_batch, subproblem_2

    rng = np.random.default_rng(9)
    axis_1, axis_2 = np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0])
    meet = np.array([0.1, -0.2, 0.3])
    p_points = meet + rng.normal(0.0, 0.3, (20, 3))
    q_points = meet + rng.normal(0.0, 0.3, (20, 3))
    theta_1, theta_2, shortfall = _subproblem_2_batch(axis_1, axis_2, meet, p_points, q_points)
    for k in range(20):
        solutions, expected = subproblem_2(axis_1, axis_2, meet, p_points[k], q_points[k])
        assert shortfall[k] == pytest.approx(expected, abs=1e-12)  # m
        assert (shortfall[k] > 0.0) == (not solutions)
        for column, (first, second) in enumerate(solutions):
            assert theta_1[k, column] == pytest.approx(first, abs=SAME_ANGLES_RAD)
            assert theta_2[k, column] == pytest.approx(second, abs=SAME_ANGLES_RAD)
    assert np.any(shortfall > 0.0) and np.any(shortfall == 0.0)


@pytest.mark.parametrize("robot_name", ["hrp1", "talos", "g1"])
def test_batched_com_is_pinocchios(robot_name: str, request):
    robot: RobotModel = request.getfixturevalue(robot_name)
    mass = BatchCentreOfMass(robot)
    rng = np.random.default_rng(7)
    low = np.maximum(robot.lower_limits_rad, -2.0)
    high = np.minimum(robot.upper_limits_rad, 2.0)
    angles = rng.uniform(low, high, (40, robot.n_joints))
    batched = mass.com_in_body(angles)
    for k in range(len(angles)):
        q = robot.q_from(np.zeros(3), IDENTITY_QUATERNION_XYZW, angles[k])
        assert np.linalg.norm(batched[k] - robot.com_in_world(q)) < COM_ROUNDOFF_M
    assert mass.total_mass_kg == pytest.approx(robot.total_mass_kg, rel=1e-12)


@pytest.mark.parametrize("robot_name", ["hrp1", "talos", "g1"])
def test_batched_whole_body_matches_per_sample(robot_name: str, request, make_pattern):
    robot: RobotModel = request.getfixturevalue(robot_name)
    # 150 samples: more than the coarse first pass needs, so it runs.
    pattern = make_pattern(foot_spacing_m=robot.description.stance.foot_spacing_m)
    kinematics = WholeBodyKinematics(robot)
    batched = kinematics.solve(pattern, tol_m=TIGHT_COM_TOL_M)
    per_sample = kinematics.solve_per_sample(pattern, tol_m=TIGHT_COM_TOL_M)
    assert np.max(np.abs(batched.q_ref_rad - per_sample.q_ref_rad)) < SAME_ANGLES_RAD
    difference = batched.base_position_in_world - per_sample.base_position_in_world
    assert np.max(np.abs(difference)) < SAME_BASE_M
    assert np.all(batched.com_error_m < TIGHT_COM_TOL_M)
    assert batched.joint_names == per_sample.joint_names


def test_whole_body_reach_error_on_both_paths(hrp1: RobotModel, make_pattern):
    pattern = make_pattern(n_samples=60, mass_height_m=1.2)
    kinematics = WholeBodyKinematics(hrp1)
    caught = []
    for solve in (kinematics.solve, kinematics.solve_per_sample):
        with pytest.raises(ReachError) as error:
            solve(pattern)
        caught.append(error.value)
    batched, per_sample = caught
    assert (
        (batched.time_s, batched.limb) == (per_sample.time_s, per_sample.limb) == (0.0, "left_leg")
    )
    # The per-sample path stops at its first guess, the batched one at the body the CoM
    # asks for: the same limb and time, the shortfall measured at different bodies.
    assert "hip-to-ankle distance" in str(batched) and "hip-to-ankle distance" in str(per_sample)
    assert batched.excess_m > 0.0 and per_sample.excess_m > 0.0


def test_whole_body_joint_limit_error_on_both_paths(make_pattern):
    robot = RobotModel.load(Path(__file__).resolve().parents[2] / "robots" / "hrp1" / "robot.yaml")
    knee = robot.joint_index("r_knee")
    # A knee that may not bend past 0.5 rad: the synthetic stance bends it further.
    robot.model.upperPositionLimit[7 + knee] = 0.5
    pattern = make_pattern(n_samples=60)
    kinematics = WholeBodyKinematics(robot)
    messages = []
    for solve in (kinematics.solve, kinematics.solve_per_sample):
        with pytest.raises(KinematicsError, match=r"'r_knee' at t = 0\.0000 s") as error:
            solve(pattern)
        messages.append(str(error.value))
    assert messages[0] == messages[1]
