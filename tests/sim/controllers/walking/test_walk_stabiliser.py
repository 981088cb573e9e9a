from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runpattern.errors import SimulationError
from runpattern.sim.backend import (
    BaseState,
    ContactReading,
    FootContacts,
    RobotLoadSpec,
    SoleRectangle,
)
from runpattern.sim.controllers.base import Controller, JointReferences
from runpattern.sim.controllers.gains import PDGain
from runpattern.sim.controllers.paper import PaperPDController
from runpattern.sim.controllers.walking import (
    LegJoints,
    StanceBody,
    WalkStabiliser,
    WalkStabiliserSettings,
    attitude_stiffness_for_rocking_Nm_rad,
    cop_bounded_ankle_torques,
    loaded_ankle_damping_Nms_rad,
)
from runpattern.sim.loop import simulate
from runpattern.sim.pybullet_backend import PybulletBackend
from runpattern.sim.zmp import centre_of_pressure

ROOT = Path(__file__).resolve().parents[4]
HRP1_SOLE = SoleRectangle(0.0, 0.0, 0.12, 0.07)  # 0.24 × 0.14 m box under the ankle
SOLES = (HRP1_SOLE, HRP1_SOLE)
JOINTS = (
    "l_hip_roll", "l_hip_pitch", "l_ankle_pitch", "l_ankle_roll",
    "r_hip_roll", "r_hip_pitch", "r_ankle_pitch", "r_ankle_roll",
)  # fmt: skip
# HRP1's weight on its ankles: 117 kg, CoM 0.7 m above the ankle, walking ankle gains.
BODY = StanceBody(117.0, 9.81, 0.7, (1e5, 1e5))
LEGS = (
    LegJoints("l_hip_roll", "l_hip_pitch", "l_ankle_pitch", "l_ankle_roll"),
    LegJoints("r_hip_roll", "r_hip_pitch", "r_ankle_pitch", "r_ankle_roll"),
)


def test_torques_inside_the_sole_pass_unchanged():
    # |10| ≤ 0.10 · 1000 and |−5| ≤ 0.05 · 1000 N·m: the CoP stays 2 cm inside.
    assert cop_bounded_ankle_torques(10.0, -5.0, 1000.0, HRP1_SOLE, 0.02) == (10.0, -5.0)


def test_torques_are_clipped_to_the_sole_less_the_margin():
    # Hand case: (0.12 − 0.02) · 1000 = 100 N·m in pitch, (0.07 − 0.02) · 1000 = 50 in roll.
    # Tolerances 1e-9 N·m: round-off of 0.12 − 0.02.
    high = cop_bounded_ankle_torques(500.0, 500.0, 1000.0, HRP1_SOLE, 0.02)
    low = cop_bounded_ankle_torques(-500.0, -500.0, 1000.0, HRP1_SOLE, 0.02)
    assert high == pytest.approx((100.0, 50.0), abs=1e-9)
    assert low == pytest.approx((-100.0, -50.0), abs=1e-9)
    # A sole 3 cm ahead of the ankle: pitch ∈ [(0.03 − 0.10), (0.03 + 0.10)] · 1000 N·m.
    ahead = SoleRectangle(0.03, 0.0, 0.12, 0.07)
    assert cop_bounded_ankle_torques(500.0, 0.0, 1000.0, ahead, 0.02)[0] == pytest.approx(
        130.0, abs=1e-9
    )
    assert cop_bounded_ankle_torques(-500.0, 0.0, 1000.0, ahead, 0.02)[0] == pytest.approx(
        -70.0, abs=1e-9
    )
    # A sole 1 cm left of the ankle moves the CoP left: roll ∈ −(0.01 ± 0.05) · 1000 N·m.
    left = SoleRectangle(0.0, 0.01, 0.12, 0.07)
    assert cop_bounded_ankle_torques(0.0, -500.0, 1000.0, left, 0.02)[1] == pytest.approx(
        -60.0, abs=1e-9
    )
    assert cop_bounded_ankle_torques(0.0, 500.0, 1000.0, left, 0.02)[1] == pytest.approx(
        40.0, abs=1e-9
    )
    assert cop_bounded_ankle_torques(80.0, 30.0, 0.0, HRP1_SOLE, 0.02) == (0.0, 0.0)


class _Constant(Controller):
    """A stand-in inner controller returning fixed torques."""

    name = "constant"

    def __init__(self, tau: np.ndarray) -> None:
        self.tau = tau

    def reset(self, references: JointReferences, dt_s: float) -> None:
        self.references = references

    def torques(self, t, q, dq, base_state, contacts):
        return self.tau.copy()


def _base(roll: float = 0.0, pitch: float = 0.0, rate=(0.0, 0.0)) -> BaseState:
    return BaseState(
        position_in_world=np.zeros(3),
        orientation_xyzw=np.array([0.0, 0.0, 0.0, 1.0]),
        rpy_rad=np.array([roll, pitch, 0.0]),
        linear_velocity_in_world=np.zeros(3),
        angular_velocity_in_world=np.array([rate[0], rate[1], 0.0]),
    )


def _contacts(
    left_N: float, right_N: float, left_fx_N: float = 0.0, ankle_height_m: float = 0.0
) -> FootContacts:
    return FootContacts(
        ContactReading(left_N, left_N > 0.0, (left_fx_N, 0.0), ankle_height_m),
        ContactReading(right_N, right_N > 0.0, (0.0, 0.0), ankle_height_m),
    )


def _stabiliser(tau: np.ndarray, settings: WalkStabiliserSettings | None = None) -> WalkStabiliser:
    stabiliser = WalkStabiliser(_Constant(tau), LEGS, SOLES, BODY, settings)
    refs = JointReferences.constant(JOINTS, np.zeros(8), (0.0, 0.0, 0.7), 0.01, 1e-3)
    stabiliser.reset(refs, 1e-3)
    return stabiliser


def test_in_flight_and_upright_at_rest_the_inner_torques_pass():
    tau = np.arange(8.0)
    stabiliser = _stabiliser(tau)
    q = dq = np.zeros(8)
    np.testing.assert_array_equal(
        stabiliser.torques(0.0, q, dq, _base(0.3, 0.3), _contacts(0, 0)), tau
    )
    np.testing.assert_array_equal(stabiliser.torques(0.0, q, dq, _base(), _contacts(600, 600)), tau)


def test_trunk_attitude_feedback_goes_to_the_loaded_hips_by_load_share():
    settings = WalkStabiliserSettings(attitude_kp_Nm_rad=5e3, attitude_kv_Nms_rad=500.0)
    stabiliser = _stabiliser(np.zeros(8), settings)
    q = dq = np.zeros(8)
    # Roll 0.01 rad, pitch −0.02 rad, pitch rate 0.1 rad/s; 900 N left, 300 N right.
    tau = stabiliser.torques(0.0, q, dq, _base(0.01, -0.02, (0.0, 0.1)), _contacts(900, 300))
    roll_Nm, pitch_Nm = 5e3 * 0.01, 5e3 * -0.02 + 500.0 * 0.1
    np.testing.assert_allclose(tau[:2], [0.75 * roll_Nm, 0.75 * pitch_Nm], atol=1e-12)
    np.testing.assert_allclose(tau[4:6], [0.25 * roll_Nm, 0.25 * pitch_Nm], atol=1e-12)
    # Single support: a foot below min_load_N (30 < 50 N) gets nothing, the other all.
    tau = stabiliser.torques(0.0, q, dq, _base(0.01, 0.0), _contacts(1000, 30))
    assert tau[0] == pytest.approx(roll_Nm * 1000 / 1030, abs=1e-12) and tau[4] == 0.0


def test_stance_ankle_damping_on_the_body_rate_then_the_cop_bound():
    settings = WalkStabiliserSettings(stance_ankle_kv_Nms_rad=1e3, attitude_kp_Nm_rad=0.0)
    stabiliser = _stabiliser(np.zeros(8), settings)
    weight_N = 117.0 * 9.81
    # The body rocks forward at 0.02 rad/s and rolls at −0.5 rad/s over the left foot.
    base = _base(rate=(-0.5, 0.02))
    tau = stabiliser.torques(0.0, np.zeros(8), np.zeros(8), base, _contacts(weight_N, 0))
    # Pitch: 1e3 · 0.02 = 20 N·m (toes down, pushing the shank back), inside ±0.10·mg;
    # roll: 1e3 · −0.5 = −500 N·m clipped to −0.05·mg.
    np.testing.assert_allclose(tau[2:4], [20.0, -0.05 * weight_N], atol=1e-9)
    np.testing.assert_array_equal(tau[6:], [0.0, 0.0])
    # Half the weight on the foot: half the damping (10 N·m); above the weight, all of it.
    tau = stabiliser.torques(0.0, np.zeros(8), np.zeros(8), base, _contacts(0.5 * weight_N, 0))
    assert tau[2] == pytest.approx(10.0, abs=1e-9)
    tau = stabiliser.torques(0.0, np.zeros(8), np.zeros(8), base, _contacts(3.0 * weight_N, 0))
    assert tau[2] == pytest.approx(20.0, abs=1e-9)


def test_stance_ankle_damping_ignores_the_ankle_joints_own_rate():
    # The foot rattling under a body at rest (ankle rates 3 and −2 rad/s): no damping,
    # so the light foot's rate is never fed back (its explicit bound 2 I / Δt is far below
    # the loaded-ankle damping).
    settings = WalkStabiliserSettings(stance_ankle_kv_Nms_rad=1e3, attitude_kp_Nm_rad=0.0)
    stabiliser = _stabiliser(np.zeros(8), settings)
    dq = np.zeros(8)
    dq[2], dq[3] = 3.0, -2.0
    tau = stabiliser.torques(0.0, np.zeros(8), dq, _base(), _contacts(117.0 * 9.81, 0))
    np.testing.assert_array_equal(tau, np.zeros(8))


def test_stance_ankle_damping_takes_the_rate_in_the_foots_axes():
    # Trunk (and feet) yawed +90°: the world's −x is the foot's +y, so a world roll rate
    # of −0.02 rad/s is a pitch rate of +0.02 about the foot's axis: 20 N·m on the
    # ankle pitch, nothing on its roll (tolerance: round-off of cos 90°).
    settings = WalkStabiliserSettings(stance_ankle_kv_Nms_rad=1e3, attitude_kp_Nm_rad=0.0)
    stabiliser = _stabiliser(np.zeros(8), settings)
    base = BaseState(
        position_in_world=np.zeros(3),
        orientation_xyzw=np.array([0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]),
        rpy_rad=np.array([0.0, 0.0, np.pi / 2]),
        linear_velocity_in_world=np.zeros(3),
        angular_velocity_in_world=np.array([-0.02, 0.0, 0.0]),
    )
    tau = stabiliser.torques(0.0, np.zeros(8), np.zeros(8), base, _contacts(117.0 * 9.81, 0))
    np.testing.assert_allclose(tau[2:4], [20.0, 0.0], atol=1e-12)


def test_loaded_ankle_damping_on_a_hand_case():
    # kp 1e5 N·m/rad, 117 kg at 0.7 m, g 9.81: spring 1e5 − 803.439 = 99196.561 N·m/rad,
    # inertia 117 · 0.49 = 57.33 kg·m², √(99196.561 · 57.33) = 2384.730; ζ 0.2: × 0.4.
    expected = 0.4 * np.sqrt((1e5 - 117.0 * 9.81 * 0.7) * 117.0 * 0.7**2)
    assert expected == pytest.approx(953.892, abs=1e-3)  # N·m·s/rad, by hand
    assert loaded_ankle_damping_Nms_rad(1e5, 117.0, 9.81, 0.7, 0.2) == pytest.approx(
        expected, rel=1e-12
    )
    # It gives the pendulum m h² θ̈ = −(kp − m g h) θ − kv θ̇ the asked damping ratio.
    kp, m, h, zeta = 3e4, 90.3, 0.76, 0.35
    kv = loaded_ankle_damping_Nms_rad(kp, m, 9.81, h, zeta)
    stiffness, inertia = kp - m * 9.81 * h, m * h**2
    poles = np.roots([inertia, kv, stiffness])
    assert -poles[0].real / abs(poles[0]) == pytest.approx(zeta, rel=1e-9)
    # No stiffer than toppling: nothing to damp.
    assert loaded_ankle_damping_Nms_rad(500.0, 90.3, 9.81, 0.76, 0.35) == 0.0


def test_derived_stance_ankle_damping_is_used_when_none_is_given():
    stabiliser = _stabiliser(np.zeros(8), WalkStabiliserSettings(attitude_kp_Nm_rad=0.0))
    kv = loaded_ankle_damping_Nms_rad(1e5, 117.0, 9.81, 0.7, 0.2)
    assert stabiliser.stance_ankle_kv_Nms_rad == pytest.approx((kv, kv), rel=1e-12)
    base = _base(rate=(0.0, 0.01))  # rocking forward at 0.01 rad/s
    tau = stabiliser.torques(0.0, np.zeros(8), np.zeros(8), base, _contacts(117.0 * 9.81, 0))
    assert tau[2] == pytest.approx(0.01 * kv, rel=1e-12)


def test_attitude_stiffness_for_rocking_on_a_hand_case():
    # JVRC-1-like: 62.4 kg at 0.6 m, ankle 558 N·m/rad, ω 20 rad/s, g 9.81 m/s²:
    # m h² ω² = 62.4 · 0.36 · 400 = 8985.6, m g h = 367.2864, less the ankle's 558 N·m/rad.
    expected = 8985.6 + 367.2864 - 558.0
    assert expected == pytest.approx(8794.8864, abs=1e-9)  # N·m/rad, by hand
    k = attitude_stiffness_for_rocking_Nm_rad(558.0, 62.4, 9.81, 0.6, 20.0)
    assert k == pytest.approx(expected, rel=1e-12)
    # With the ankle's it gives m h² θ̈ = −(k_a + k − m g h) θ the asked ω (rad/s).
    omega = np.sqrt((558.0 + k - 62.4 * 9.81 * 0.6) / (62.4 * 0.6**2))
    assert omega == pytest.approx(20.0, rel=1e-12)
    # HRP1's walking ankle (1e5 N·m/rad, 117 kg, 0.7 m) alone rocks at 41.6 rad/s: none.
    assert attitude_stiffness_for_rocking_Nm_rad(1e5, 117.0, 9.81, 0.7, 20.0) == 0.0


def test_derived_attitude_stiffness_per_axis_when_none_is_given():
    # Ankle pitch 1e4, roll 5e3 N·m/rad under HRP1's body (117 kg, 0.7 m), ω 20 rad/s:
    # m h² ω² + m g h = 22932 + 803.439 = 23735.439 N·m/rad less each ankle's stiffness.
    body = StanceBody(117.0, 9.81, 0.7, (1e4, 5e3))
    settings = WalkStabiliserSettings(attitude_kv_Nms_rad=0.0)
    stabiliser = WalkStabiliser(_Constant(np.zeros(8)), LEGS, SOLES, body, settings)
    refs = JointReferences.constant(JOINTS, np.zeros(8), (0.0, 0.0, 0.7), 0.01, 1e-3)
    stabiliser.reset(refs, 1e-3)
    roll_kp, pitch_kp = 23735.439 - 5e3, 23735.439 - 1e4
    assert stabiliser.attitude_kp_Nm_rad == pytest.approx((roll_kp, pitch_kp), abs=1e-9)
    # Roll 0.01 rad, pitch −0.02 rad on the left foot alone: all of it on the left hips.
    tau = stabiliser.torques(
        0.0, np.zeros(8), np.zeros(8), _base(0.01, -0.02), _contacts(1000.0, 0.0)
    )
    np.testing.assert_allclose(tau[:2], [0.01 * roll_kp, -0.02 * pitch_kp], atol=1e-9)
    # A given stiffness replaces the rule on both axes.
    given = _stabiliser(np.zeros(8), WalkStabiliserSettings(attitude_kp_Nm_rad=3e3))
    assert given.attitude_kp_Nm_rad == (3e3, 3e3)


def test_cop_bound_with_the_horizontal_force_times_the_ankle_height():
    # Hand case: F_z 1000 N, ankle 0.1 m high, F_x = +200 N on the foot, HRP1's sole less
    # 2 cm: p_x − a_x = (τ − h·F_x)/F_z ∈ [−0.10, 0.10] m → τ ∈ [−100 + 20, 100 + 20] N·m.
    # Roll: p_y − a_y = −(τ + h·F_y)/F_z ∈ [−0.05, 0.05] m; F_y = −300 N → τ ∈ [−20, 80].
    high = cop_bounded_ankle_torques(500.0, 500.0, 1000.0, HRP1_SOLE, 0.02, (200.0, -300.0), 0.1)
    low = cop_bounded_ankle_torques(-500.0, -500.0, 1000.0, HRP1_SOLE, 0.02, (200.0, -300.0), 0.1)
    assert high == pytest.approx((120.0, 80.0), abs=1e-9)
    assert low == pytest.approx((-80.0, -20.0), abs=1e-9)
    # Through the stabiliser: the world force is turned into the foot's axes by the yaw.
    stabiliser = _stabiliser(np.full(8, 500.0), WalkStabiliserSettings(attitude_kp_Nm_rad=0.0))
    tau = stabiliser.torques(
        0.0, np.zeros(8), np.zeros(8), _base(), _contacts(1000.0, 0.0, 200.0, 0.1)
    )
    assert tau[2] == pytest.approx(120.0, abs=1e-9)
    turned = _base()
    turned.rpy_rad[2] = np.pi / 2  # facing +y: the world's +x force is the foot's −y
    tau = stabiliser.torques(
        0.0, np.zeros(8), np.zeros(8), turned, _contacts(1000.0, 0.0, 200.0, 0.1)
    )
    assert tau[2] == pytest.approx(100.0, abs=1e-9)
    # Roll: F_y = −200 N in the foot: τ ∈ [−50 + 20, 50 + 20] N·m, the asked 500 → 70.
    assert tau[3] == pytest.approx(70.0, abs=1e-9)


def _flipped(sign: float = -1.0) -> LegJoints:
    """The right leg with its hip roll, hip pitch and ankle roll turning about −x, −y, −x."""
    return LegJoints(
        "r_hip_roll", "r_hip_pitch", "r_ankle_pitch", "r_ankle_roll",
        axis_signs=(sign, sign, 1.0, sign),
    )  # fmt: skip


def _right_stance(legs, soles, inner_tau: np.ndarray, base: BaseState) -> np.ndarray:
    settings = WalkStabiliserSettings(
        attitude_kp_Nm_rad=5e3, attitude_kv_Nms_rad=0.0, stance_ankle_kv_Nms_rad=0.0
    )
    stabiliser = WalkStabiliser(_Constant(inner_tau), legs, soles, BODY, settings)
    refs = JointReferences.constant(JOINTS, np.zeros(8), (0.0, 0.0, 0.7), 0.01, 1e-3)
    stabiliser.reset(refs, 1e-3)
    return stabiliser.torques(0.0, np.zeros(8), np.zeros(8), base, _contacts(0.0, 1000.0))


def test_a_flipped_joint_axis_gets_the_mirrored_joint_torque():
    # Right foot alone, 1000 N; roll 0.01 rad, pitch −0.02 rad, attitude kp 5e3 N·m/rad:
    # about +x / +y the hips must give 50 and −100 N·m. A hip turning about −x / −y does
    # that with joint torques −50 and +100 N·m.
    inner = np.zeros(8)
    inner[7] = 500.0  # right ankle roll joint torque asked [N·m]
    sole = SoleRectangle(0.0, 0.01, 0.12, 0.07)  # 1 cm left of the ankle
    base = _base(0.01, -0.02)
    plain = _right_stance(LEGS, (sole, sole), inner, base)
    flipped = _right_stance((LEGS[0], _flipped()), (sole, sole), inner, base)
    np.testing.assert_allclose(plain[4:6], [50.0, -100.0], atol=1e-9)
    np.testing.assert_allclose(flipped[4:6], [-50.0, 100.0], atol=1e-9)
    # Ankle roll: the bound about +x is [−(0.01 + 0.05), −(0.01 − 0.05)] · 1000 = [−60, 40]
    # N·m. About +x the joint asks +500 → 40; about −x it asks −500 → −60, joint +60.
    assert plain[7] == pytest.approx(40.0, abs=1e-9)
    assert flipped[7] == pytest.approx(60.0, abs=1e-9)
    # The other leg and the unflipped ankle pitch are untouched.
    np.testing.assert_array_equal(flipped[:4], plain[:4])
    assert flipped[6] == plain[6] == 0.0


def test_a_flipped_ankle_roll_gets_the_rocking_damping_mirrored():
    # Right foot alone at the weight, the body rolling at 0.02 rad/s, damping 1e3:
    # 20 N·m about +x, which an ankle roll turning about −x gives as joint torque −20.
    settings = WalkStabiliserSettings(attitude_kp_Nm_rad=0.0, stance_ankle_kv_Nms_rad=1e3)
    contacts = _contacts(0.0, 117.0 * 9.81)
    refs = JointReferences.constant(JOINTS, np.zeros(8), (0.0, 0.0, 0.7), 0.01, 1e-3)
    rolls = []
    for legs in (LEGS, (LEGS[0], _flipped())):
        stabiliser = WalkStabiliser(_Constant(np.zeros(8)), legs, SOLES, BODY, settings)
        stabiliser.reset(refs, 1e-3)
        tau = stabiliser.torques(0.0, np.zeros(8), np.zeros(8), _base(rate=(0.02, 0.0)), contacts)
        rolls.append(tau[7])
    assert rolls == pytest.approx([20.0, -20.0], abs=1e-12)


def test_each_foot_has_its_own_off_centre_sole():
    # iCub-like: a 72 mm wide sole whose centre lies 5 mm outboard of the ankle (left foot
    # +5 mm, right −5 mm). With the 2 cm margin the CoP may go 0.005 ± 0.016 m, so on the
    # left foot roll ∈ [−0.021, 0.011] · 1000 N·m, on the right [−0.011, 0.021] · 1000.
    left = SoleRectangle(0.0, 0.005, 0.08, 0.036)
    right = SoleRectangle(0.0, -0.005, 0.08, 0.036)
    settings = WalkStabiliserSettings(attitude_kp_Nm_rad=0.0, stance_ankle_kv_Nms_rad=0.0)
    inner = np.zeros(8)
    inner[3], inner[7] = -500.0, 500.0  # both ankle rolls push the CoP outboard
    stabiliser = WalkStabiliser(_Constant(inner), LEGS, (left, right), BODY, settings)
    refs = JointReferences.constant(JOINTS, np.zeros(8), (0.0, 0.0, 0.7), 0.01, 1e-3)
    stabiliser.reset(refs, 1e-3)
    tau = stabiliser.torques(0.0, np.zeros(8), np.zeros(8), _base(), _contacts(1000.0, 1000.0))
    assert tau[3] == pytest.approx(-21.0, abs=1e-9)
    assert tau[7] == pytest.approx(21.0, abs=1e-9)
    # Inboard: 11 N·m each way, the narrow side.
    inner[3], inner[7] = 500.0, -500.0
    tau = stabiliser.torques(0.0, np.zeros(8), np.zeros(8), _base(), _contacts(1000.0, 1000.0))
    assert tau[3] == pytest.approx(11.0, abs=1e-9)
    assert tau[7] == pytest.approx(-11.0, abs=1e-9)


def test_bad_settings_and_unknown_joints_are_refused():
    with pytest.raises(SimulationError, match="cop_margin_m"):
        WalkStabiliser(_Constant(np.zeros(8)), LEGS, SOLES, BODY, WalkStabiliserSettings(-0.01))
    with pytest.raises(SimulationError, match=r"sole\.half_width_m"):
        WalkStabiliser(
            _Constant(np.zeros(8)), LEGS, (HRP1_SOLE, SoleRectangle(0.0, 0.0, 0.1, 0.0)), BODY
        )
    with pytest.raises(SimulationError, match="legs"):
        WalkStabiliser(_Constant(np.zeros(8)), LEGS[:1], SOLES, BODY)
    with pytest.raises(SimulationError, match="soles"):
        WalkStabiliser(_Constant(np.zeros(8)), LEGS, (HRP1_SOLE,), BODY)
    with pytest.raises(SimulationError, match="axis_signs"):
        WalkStabiliser(_Constant(np.zeros(8)), (LEGS[0], _flipped(0.5)), SOLES, BODY)
    with pytest.raises(SimulationError, match="stance_rocking_rad_s"):
        WalkStabiliser(
            _Constant(np.zeros(8)), LEGS, SOLES, BODY,
            WalkStabiliserSettings(stance_rocking_rad_s=-1.0),
        )  # fmt: skip
    with pytest.raises(SimulationError, match="com_height_above_ankle_m"):
        WalkStabiliser(
            _Constant(np.zeros(8)), LEGS, SOLES, StanceBody(117.0, 9.81, 0.0, (1e5, 1e5))
        )
    stabiliser = WalkStabiliser(_Constant(np.zeros(2)), LEGS, SOLES, BODY)
    refs = JointReferences.constant(("a", "b"), np.zeros(2), (0.0, 0.0, 0.7), 0.01, 1e-3)
    with pytest.raises(SimulationError, match="l_hip_roll"):
        stabiliser.reset(refs, 1e-3)


def test_sole_rectangles_of_the_test_biped_and_hrp1(make_biped):
    # The biped's foot box is 0.2 × 0.1 m, centred under the ankle (conftest).
    assert make_biped().sole_rectangle(0) == SoleRectangle(0.0, 0.0, 0.1, 0.05)
    backend = PybulletBackend()
    try:
        urdf = ROOT / "robots" / "hrp1" / "hrp1.urdf"
        backend.load_robot(RobotLoadSpec(urdf, ("l_knee",), "l_sole", "r_sole"))
        for foot in (0, 1):
            got = backend.sole_rectangle(foot)
            np.testing.assert_allclose(
                [got.center_x_m, got.center_y_m, got.half_length_m, got.half_width_m],
                [0.0, 0.0, 0.12, 0.07],
                atol=1e-12,
            )  # m, README's link table
    finally:
        backend.close()


class _Pushed(Controller):
    """The inner controller, with a constant horizontal push on the base every step."""

    name = "pushed"

    def __init__(self, inner: Controller, backend: PybulletBackend, force_N: float) -> None:
        self.inner, self.backend, self.force_N = inner, backend, force_N

    def reset(self, references: JointReferences, dt_s: float) -> None:
        self.inner.reset(references, dt_s)

    def torques(self, t, q, dq, base_state, contacts):
        p = self.backend._p
        p.applyExternalForce(
            self.backend.body_id, -1, (self.force_N, 0.0, 0.0), (0.0, 0.0, 0.0),
            p.LINK_FRAME, physicsClientId=self.backend.client_id,
        )  # fmt: skip
        return self.inner.torques(t, q, dq, base_state, contacts)


def test_ankle_pitch_torque_sets_the_cop_as_the_bound_assumes(make_biped, crouch):
    # Physics behind the CoP bound: a foot at rest balances its ankle torque with the
    # ground's moment, τ_pitch = (p_x − a_x)·F_z + h·F_x (h = 0.04 m ankle height).
    # A 20 N push forward on the standing biped makes each ankle hold about 6 N·m.
    backend = make_biped(rotors=True)
    q, height = crouch()
    refs = JointReferences.constant(backend.joint_names, q, (0.0, 0.0, height + 1e-3), 1.5, 1e-3)
    # HRP1's hand gains by role (its robot.yaml), for the test biped's joints.
    hand = {
        "hip_yaw": PDGain(5e3, 10.0),
        "hip_roll": PDGain(1e4, 100.0),
        "hip_pitch": PDGain(1e4, 100.0),
        "knee": PDGain(1e4, 100.0),
        "ankle": PDGain(2e3, 4.0),
    }
    gains = {n: next(g for k, g in hand.items() if k in n) for n in backend.joint_names}
    controller = _Pushed(
        PaperPDController(gains),
        backend,
        20.0,
    )
    log = simulate(backend, controller, refs).log
    last = log.iloc[-1]
    readings = (backend.foot_contacts().left, backend.foot_contacts().right)
    # The ground holds the body against the forward push: friction on each foot is backward
    # (−13.6 N in all at the last step; the rest of the 20 N still sways the body).
    assert all(r.horizontal_force_in_world_N[0] < -3.0 for r in readings)  # N
    for foot, (side, points) in enumerate(
        zip(("l", "r"), backend.foot_contact_points(), strict=True)
    ):
        load_N = sum(point.normal_force_N for point in points)
        cop_x = centre_of_pressure(points)[0]
        ankle_x = backend.link_position_in_world(backend.foot_link_names[foot])[0]
        tau = last[f"tau_{side}_ankle_pitch"]
        assert tau > 3.0  # N·m: the push is felt (toes pressed down)
        # h·F_x ≤ 0.04 m · 10 N = 0.4 N·m → at most 0.4 / 160 N = 2.5 mm of CoP: 3 mm.
        assert cop_x - ankle_x == pytest.approx(tau / load_N, abs=3e-3)
        # With the reading's friction force and ankle height the balance closes:
        # τ_pitch = (p_x − a_x)·F_z + h·F_x.
        reading = readings[foot]
        fx_N = reading.horizontal_force_in_world_N[0]
        assert reading.ankle_height_m == pytest.approx(0.04, abs=2e-3)  # m, the biped's ankle
        implied_m = (tau - reading.ankle_height_m * fx_N) / reading.normal_force_N
        # 0.3 mm: the foot's own weight and the last step's change (the log is a step old).
        # 0.2 mm (measured 0.02–0.07 mm; without h·F_x 1.6–1.8 mm): the foot's own weight
        # and inertia are left out of the balance.
        assert cop_x - ankle_x == pytest.approx(implied_m, abs=2e-4)
