"""Load sharing of the walking stabiliser: foot-force difference control in double support."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from runpattern.errors import SimulationError
from runpattern.robot.gains import nominal_stance_configuration
from runpattern.robot.model import BASE_NQ, RobotModel
from runpattern.robot.roles import find_joint_roles
from runpattern.sim.backend import BaseState, ContactReading, FootContacts, SoleRectangle
from runpattern.sim.controllers.base import Controller, JointReferences
from runpattern.sim.controllers.factory import sole_lift_rad_m
from runpattern.sim.controllers.walking import LegJoints, StanceBody, WalkStabiliser
from runpattern.sim.controllers.walking import WalkStabiliserSettings as Settings
from runpattern.sim.controllers.walking.load_sharing import (
    DEFAULT_LOAD_SHARING_SPEED_M_S,
    MIN_TIME_CONSTANT_STEPS,
    FootLift,
    LoadSharePlan,
    LoadSharing,
    double_support_left_share,
    load_sharing_damping_Ns_m,
    planned_left_share,
)
from runpattern.spec import SimSpec

ROOT = Path(__file__).resolve().parents[4]
DT_S = 1e-3
WEIGHT_N = 1000.0
LEFT = ("l_hip_pitch", "l_knee", "l_ankle_pitch")
RIGHT = ("r_hip_pitch", "r_knee", "r_ankle_pitch")
JOINTS = LEFT + RIGHT
# Torque per metre of lift [N·m/m] on (hip pitch, knee, ankle pitch), each leg.
LIFT_STIFFNESS = (100.0, -2000.0, 1000.0)
LIFTS = (FootLift(LEFT, LIFT_STIFFNESS), FootLift(RIGHT, LIFT_STIFFNESS))


def _sharing(share: float, speed_m_s: float = 0.05, stiffness_N_m: float = 0.0) -> LoadSharing:
    """Load sharing over a 1 s plan with the left share ``share`` throughout (NaN: single)."""
    plan = LoadSharePlan(0.0, DT_S, np.full(1001, share))
    sharing = LoadSharing(plan, LIFTS, WEIGHT_N, stiffness_N_m, speed_m_s, release_s=0.2)
    sharing.reset(JOINTS, DT_S)
    return sharing


def test_share_is_the_zmp_place_between_the_feet_on_a_hand_case():
    left = np.array([[0.0, 0.1], [0.0, 0.1], [0.0, 0.1], [0.0, 0.1]])
    right = np.array([[0.2, -0.1], [0.2, -0.1], [0.2, -0.1], [0.2, -0.1]])
    zmp = np.array([[0.1, 0.0], [0.0, 0.1], [-0.1, 0.3], [0.15, -0.05]])
    both = np.ones(4, dtype=bool)
    share = double_support_left_share(left, right, zmp, both, both)
    # Midpoint 0.5, on the left foot 1, beyond it clipped to 1, a quarter from the right 0.25.
    np.testing.assert_allclose(share, [0.5, 1.0, 1.0, 0.25], atol=1e-12)
    single = double_support_left_share(left, right, zmp, both, np.array([1, 0, 1, 1], bool))
    assert np.isnan(single[1]) and not np.isnan(single[0])


def test_damping_is_the_weight_over_the_speed_or_the_ground_loops_bound():
    # 1000 N at 0.05 m/s: 20 000 N·s/m; a leg of 1e7 N/m needs 1e7 · 5 · 1 ms = 50 000.
    assert load_sharing_damping_Ns_m(WEIGHT_N, 0.05, 1e6, DT_S) == pytest.approx(2e4)
    assert load_sharing_damping_Ns_m(WEIGHT_N, 0.05, 1e7, DT_S) == pytest.approx(
        1e7 * MIN_TIME_CONSTANT_STEPS * DT_S
    )


def test_a_foot_short_of_its_share_is_lowered_and_the_other_raised():
    sharing = _sharing(0.5)
    tau = np.zeros(len(JOINTS))
    # The left foot carries nothing of a planned half: z falls at W / D = 0.05 m/s.
    sharing.add_torques(0.0, (0.0, WEIGHT_N), tau)
    z_m = -WEIGHT_N / sharing.damping_Ns_m * DT_S
    assert sharing.height_difference_m == pytest.approx(z_m, abs=1e-15)
    assert z_m == pytest.approx(-DEFAULT_LOAD_SHARING_SPEED_M_S * DT_S)
    # Left lifted by z / 2 (< 0: lowered), right by −z / 2; tolerance: round-off.
    np.testing.assert_allclose(tau[:3], np.array(LIFT_STIFFNESS) * 0.5 * z_m, atol=1e-12)
    np.testing.assert_allclose(tau[3:], np.array(LIFT_STIFFNESS) * -0.5 * z_m, atol=1e-12)


def test_loads_in_their_planned_ratio_leave_the_feet_alone():
    sharing = _sharing(0.25)
    tau = np.zeros(len(JOINTS))
    for k in range(100):
        sharing.add_torques(k * DT_S, (0.25 * WEIGHT_N, 0.75 * WEIGHT_N), tau)
    assert sharing.height_difference_m == 0.0
    np.testing.assert_array_equal(tau, np.zeros(len(JOINTS)))


def test_in_single_support_the_stance_foot_has_the_whole_share():
    left = np.zeros((4, 2))
    right = np.tile([0.2, -0.1], (4, 1))
    zmp = np.tile([0.1, -0.05], (4, 1))  # midway between the feet
    contact_left = np.array([1, 1, 0, 0], bool)
    contact_right = np.array([1, 0, 1, 0], bool)
    share = planned_left_share(left, right, zmp, contact_left, contact_right)
    # Double support: the ZMP's place (midway, 0.5); left support 1; right support 0;
    # no foot planned down: NaN.
    np.testing.assert_allclose(share[:3], [0.5, 1.0, 0.0], atol=1e-12)
    assert np.isnan(share[3])


def test_a_swing_foot_landing_early_is_raised_by_its_load():
    # Left support (share 1): the right swing foot touches with 200 N, the left carries
    # 800 N. ż = ((800 − 200) − (2·1 − 1)(1000)) / D = −400 / D = −2 · 200 / D.
    sharing = _sharing(1.0)
    tau = np.zeros(len(JOINTS))
    sharing.add_torques(0.0, (800.0, 200.0), tau)
    z_m = -2.0 * 200.0 / sharing.damping_Ns_m * DT_S
    assert sharing.height_difference_m == pytest.approx(z_m, abs=1e-15)
    # The right sole is raised by −z / 2 > 0, the left lowered by z / 2 (round-off).
    np.testing.assert_allclose(tau[3:], np.array(LIFT_STIFFNESS) * -0.5 * z_m, atol=1e-12)
    np.testing.assert_allclose(tau[:3], np.array(LIFT_STIFFNESS) * 0.5 * z_m, atol=1e-12)
    # A swing foot off the ground leaves the stance foot's load out of it: z only relaxes.
    sharing = _sharing(1.0)
    sharing.height_difference_m = 0.01
    sharing.add_torques(0.0, (1000.0, 0.0), np.zeros(len(JOINTS)))
    assert sharing.height_difference_m == pytest.approx(0.01 * (1.0 - DT_S / 0.2), abs=1e-15)


def test_with_no_foot_planned_down_the_difference_relaxes_with_its_time_constant():
    sharing = _sharing(np.nan)
    sharing.height_difference_m = 0.01
    tau = np.zeros(len(JOINTS))
    # No share (no foot planned on the ground), whatever the loads: z ← z (1 − dt / T).
    sharing.add_torques(0.0, (WEIGHT_N, 0.0), tau)
    assert sharing.height_difference_m == pytest.approx(0.01 * (1.0 - DT_S / 0.2), abs=1e-15)


def test_on_a_spring_ground_the_loop_settles_where_the_hand_computation_says():
    # Two feet on ground springs k = 1e6 N/m under the weight; the left sole starts
    # 2 mm higher: alone it would carry nothing (2 mm > W / 2k = 0.5 mm). With
    # ΔF = f_L − f_R = −k (z + gap), the loop's steady state ΔF / D = z / T gives
    # ΔF = −k gap / (1 + k T / D): the leak T leaves part of the gap.
    sharing = _sharing(0.5)
    k_N_m, gap_m = 1e6, 0.002
    for k in range(1000):  # 1 s ≫ the loop's 1 / (1 / T + k / D) = 18 ms
        z = sharing.height_difference_m
        left_sole, right_sole = gap_m + 0.5 * z, -0.5 * z
        body = (WEIGHT_N / k_N_m + left_sole + right_sole) / 2.0
        left_N = k_N_m * max(body - left_sole, 0.0)
        right_N = WEIGHT_N - left_N
        sharing.add_torques(k * DT_S, (left_N, right_N), np.zeros(len(JOINTS)))
    difference_N = -k_N_m * gap_m / (1.0 + k_N_m * 0.2 / sharing.damping_Ns_m)
    # Tolerance 1e-6 N: converged to round-off (1 s is 55 time constants).
    assert left_N - right_N == pytest.approx(difference_N, abs=1e-6)
    assert left_N > 0.4 * WEIGHT_N  # 409 N of the planned 500, against 0 without the loop


def test_the_stabiliser_adds_the_torques_before_its_cop_bound():
    class _Zero(Controller):
        name = "zero"

        def reset(self, references: JointReferences, dt_s: float) -> None:
            pass

        def torques(self, t, q, dq, base_state, contacts):
            return np.zeros(len(JOINTS) + 2)

    joints = (*JOINTS, "l_hip_roll", "l_ankle_roll")
    legs = (
        LegJoints("l_hip_roll", "l_hip_pitch", "l_ankle_pitch", "l_ankle_roll"),
        LegJoints("l_hip_roll", "l_hip_pitch", "l_ankle_pitch", "l_ankle_roll"),
    )
    sole = SoleRectangle(0.0, 0.0, 0.1, 0.05)
    body = StanceBody(100.0, 9.81, 0.7, (1e4, 1e4))
    settings = Settings(attitude_kp_Nm_rad=0.0, attitude_kv_Nms_rad=0.0, cop_margin_m=0.09)
    sharing = _sharing(0.5)
    stabiliser = WalkStabiliser(_Zero(), legs, (sole, sole), body, settings, sharing)
    refs = JointReferences.constant(joints, np.zeros(len(joints)), (0.0, 0.0, 0.7), 0.01, DT_S)
    stabiliser.reset(refs, DT_S)
    sharing.height_difference_m = 10.0  # a huge ankle torque: the bound must clip it
    state = BaseState(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), np.zeros(3), np.zeros(3),
                      np.zeros(3))  # fmt: skip
    contacts = FootContacts(ContactReading(500.0, True), ContactReading(500.0, True))
    tau = stabiliser.torques(0.0, np.zeros(len(joints)), np.zeros(len(joints)), state, contacts)
    # The CoP may sit 0.01 m from the ankle: |τ_ankle| ≤ 0.01 m · 500 N = 5 N·m.
    assert abs(tau[joints.index("l_ankle_pitch")]) <= 5.0 + 1e-9
    assert abs(tau[joints.index("l_knee")]) > 1e3  # the knee's share is not bounded


@pytest.mark.parametrize("robot_dir", ["hrp1", "icub"])
def test_sole_lift_rates_raise_the_sole_straight_up_without_turning_it(robot_dir):
    robot = RobotModel.load(ROOT / "robots" / robot_dir / "robot.yaml")
    roles = find_joint_roles(robot)
    q = nominal_stance_configuration(robot, roles)
    step_m = 1e-5
    for leg in robot.description.legs:
        rates = sole_lift_rad_m(robot, roles, leg.side)
        moved = q.copy()
        for name, rate in rates.items():
            moved[BASE_NQ + robot.joint_index(name)] += step_m * rate
        before = robot.frame_pose(q, leg.sole.name)
        after = robot.frame_pose(moved, leg.sole.name)
        # Tolerance 1e-9 m and 1e-7 rad: second order in the 1e-5 m step.
        shift = after.position_in_world - before.position_in_world
        np.testing.assert_allclose(shift, [0.0, 0.0, step_m], atol=1e-9)
        turn = after.rotation_in_world @ before.rotation_in_world.T
        assert np.linalg.norm(turn - np.eye(3)) < 1e-7


def test_the_spec_key_sets_the_speed_zero_turns_it_off_negative_is_refused():
    assert SimSpec().to_settings().controller.walk.load_sharing_speed_m_s == pytest.approx(
        DEFAULT_LOAD_SHARING_SPEED_M_S
    )
    off = SimSpec(walk_load_sharing_speed=0.0).to_settings().controller.walk
    assert off.load_sharing_speed_m_s == 0.0
    with pytest.raises(ValidationError, match="walk_load_sharing_speed"):
        SimSpec(walk_load_sharing_speed=-0.1)


def test_bad_sizes_are_refused_with_the_name():
    plan = LoadSharePlan(0.0, DT_S, np.zeros(3))
    with pytest.raises(SimulationError, match="speed_m_s"):
        LoadSharing(plan, LIFTS, WEIGHT_N, 0.0, speed_m_s=0.0)
    with pytest.raises(SimulationError, match="lifts"):
        LoadSharing(plan, LIFTS[:1], WEIGHT_N, 0.0)
    sharing = LoadSharing(plan, LIFTS, WEIGHT_N, 0.0)
    with pytest.raises(SimulationError, match="r_knee"):
        sharing.reset(LEFT, DT_S)
