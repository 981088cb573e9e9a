"""Heave damping of the walking stabiliser: the body bouncing on its loaded knees."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from runpattern.errors import SimulationError
from runpattern.robot.model import RobotModel
from runpattern.robot.roles import find_joint_roles
from runpattern.sim.backend import BaseState, ContactReading, FootContacts, SoleRectangle
from runpattern.sim.controllers.base import Controller, JointReferences
from runpattern.sim.controllers.factory import knee_lever_m_rad
from runpattern.sim.controllers.walking import (
    DEFAULT_STANCE_HEAVE_DAMPING_RATIO,
    LegJoints,
    StanceBody,
    WalkStabiliser,
    WalkStabiliserSettings,
    leg_heave_damping_Ns_m,
)
from runpattern.spec import SimSpec

ROOT = Path(__file__).resolve().parents[4]
SOLE = SoleRectangle(0.0, 0.0, 0.12, 0.07)
JOINTS = (
    "l_hip_roll", "l_hip_pitch", "l_ankle_pitch", "l_ankle_roll", "l_knee",
    "r_hip_roll", "r_hip_pitch", "r_ankle_pitch", "r_ankle_roll", "r_knee",
)  # fmt: skip
LEGS = (
    LegJoints("l_hip_roll", "l_hip_pitch", "l_ankle_pitch", "l_ankle_roll", "l_knee"),
    LegJoints("r_hip_roll", "r_hip_pitch", "r_ankle_pitch", "r_ankle_roll", "r_knee"),
)
# 100 kg on knees of k_p 1e5 N·m/rad with a lever of −0.25 m/rad (bending shortens the leg).
BODY = StanceBody(100.0, 9.81, 0.7, (1e5, 1e5), knee_lever_m_rad=-0.25, knee_kp_Nm_rad=1e5)
# k = 1e5 / 0.25² = 1.6e6 N/m; c = 2 · 0.2 · √(1.6e6 · 100) = 0.4 · 12 649.11 N·s/m.
HAND_C_NS_M = 0.4 * np.sqrt(1.6e8)


def test_heave_damping_on_a_hand_case():
    # Tolerance 1e-9 N·s/m: round-off only.
    assert leg_heave_damping_Ns_m(1e5, -0.25, 100.0, 0.2) == pytest.approx(HAND_C_NS_M, abs=1e-9)
    assert leg_heave_damping_Ns_m(1e5, 0.25, 100.0, 0.2) == pytest.approx(HAND_C_NS_M, abs=1e-9)
    assert leg_heave_damping_Ns_m(1e5, 0.0, 100.0, 0.2) == 0.0


class _Zero(Controller):
    """A stand-in inner controller returning no torque."""

    name = "zero"

    def reset(self, references: JointReferences, dt_s: float) -> None:
        self.references = references

    def torques(self, t, q, dq, base_state, contacts):
        return np.zeros(len(JOINTS))


def _sinking(vz_m_s: float) -> BaseState:
    return BaseState(
        position_in_world=np.zeros(3),
        orientation_xyzw=np.array([0.0, 0.0, 0.0, 1.0]),
        rpy_rad=np.zeros(3),
        linear_velocity_in_world=np.array([0.0, 0.0, vz_m_s]),
        angular_velocity_in_world=np.zeros(3),
    )


def _contacts(left_N: float, right_N: float) -> FootContacts:
    return FootContacts(
        ContactReading(left_N, left_N > 0.0, (0.0, 0.0), 0.0),
        ContactReading(right_N, right_N > 0.0, (0.0, 0.0), 0.0),
    )


def _torques(left_N: float, right_N: float, vz_m_s: float, ratio: float = 0.2) -> np.ndarray:
    settings = WalkStabiliserSettings(attitude_kp_Nm_rad=0.0, stance_heave_damping_ratio=ratio)
    stabiliser = WalkStabiliser(_Zero(), LEGS, (SOLE, SOLE), BODY, settings)
    # Planned standing still: the base's planned vertical velocity is 0.
    refs = JointReferences.constant(JOINTS, np.zeros(len(JOINTS)), (0.0, 0.0, 0.7), 0.01, 1e-3)
    stabiliser.reset(refs, 1e-3)
    q = dq = np.zeros(len(JOINTS))
    return stabiliser.torques(0.0, q, dq, _sinking(vz_m_s), _contacts(left_N, right_N))


def test_a_loaded_knee_pushes_a_sinking_body_up_by_its_load():
    weight_N = 100.0 * 9.81
    # Sinking at 0.1 m/s on the left foot alone: F = c · 0.1 N up, τ = r · F.
    tau = _torques(weight_N, 0.0, -0.1)
    knee_l, knee_r = JOINTS.index("l_knee"), JOINTS.index("r_knee")
    # Tolerance 1e-9 N·m: round-off only.
    assert tau[knee_l] == pytest.approx(-0.25 * HAND_C_NS_M * 0.1, abs=1e-9)
    # τ < 0 unbends the knee (r < 0): the leg lengthens, against the sinking.
    assert tau[knee_l] < 0.0
    assert tau[knee_r] == 0.0  # unloaded: swing leg
    # Half the weight on each foot: each knee gives half the force.
    tau = _torques(0.5 * weight_N, 0.5 * weight_N, -0.1)
    assert tau[knee_l] == pytest.approx(-0.25 * HAND_C_NS_M * 0.05, abs=1e-9)
    assert tau[knee_r] == pytest.approx(-0.25 * HAND_C_NS_M * 0.05, abs=1e-9)
    # Rising: the opposite sign; ratio 0: off.
    assert _torques(weight_N, 0.0, 0.1)[knee_l] == pytest.approx(0.25 * HAND_C_NS_M * 0.1)
    np.testing.assert_array_equal(_torques(weight_N, 0.0, -0.1, ratio=0.0), np.zeros(len(JOINTS)))


def test_heave_damping_ratio_below_zero_is_refused():
    settings = WalkStabiliserSettings(stance_heave_damping_ratio=-0.1)
    with pytest.raises(SimulationError, match="stance_heave_damping_ratio"):
        WalkStabiliser(_Zero(), LEGS, (SOLE, SOLE), BODY, settings)


def test_knee_lever_of_hrp1_is_the_two_link_law_of_cosines():
    # HRP1's thigh and shank are both L = 0.36 m (hip pitch, knee and ankle pitch at
    # z = −0.12, −0.48, −0.84 m, straight at zero): l = 2 L cos(θ/2), so
    # ∂l/∂θ = −L sin(θ/2) at the stance knee bend θ of robot.yaml.
    robot = RobotModel.load(ROOT / "robots" / "hrp1" / "robot.yaml")
    roles = find_joint_roles(robot)
    theta = robot.description.stance.knee_bend_rad
    leg = LegJoints("l_hip_roll", "l_hip_pitch", "l_ankle_pitch", "l_ankle_roll", "l_knee")
    # Tolerance 1e-6 m/rad: the central difference's error at a 1e-4 rad step is ~1e-9.
    assert knee_lever_m_rad(robot, roles, leg) == pytest.approx(
        -0.36 * np.sin(theta / 2.0), abs=1e-6
    )
    without_knee = LegJoints("l_hip_roll", "l_hip_pitch", "l_ankle_pitch", "l_ankle_roll")
    assert knee_lever_m_rad(robot, roles, without_knee) == 0.0


def test_the_spec_key_sets_the_ratio_and_refuses_a_negative_one():
    sim = SimSpec(walk_heave_damping_ratio=0.0).to_settings()
    assert sim.controller.walk.stance_heave_damping_ratio == 0.0
    default = SimSpec().to_settings().controller.walk.stance_heave_damping_ratio
    assert default == DEFAULT_STANCE_HEAVE_DAMPING_RATIO
    with pytest.raises(ValidationError, match="walk_heave_damping_ratio"):
        SimSpec(walk_heave_damping_ratio=-0.1)
