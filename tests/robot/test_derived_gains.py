"""The gain rule and its discrete-time stability check, against a stepped joint."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, seed, settings
from hypothesis import strategies as st

from runpattern.errors import RobotDescriptionError
from runpattern.robot.gains import (
    DEFAULT_GAIN_RULES,
    check_pd_stability,
    derive_gains,
    discrete_pd_eigenvalues,
    gains_from_inertia,
    joint_inertias_kgm2,
    nominal_stance_configuration,
)
from runpattern.robot.model import RobotModel
from runpattern.robot.roles import find_joint_roles

REPO = Path(__file__).resolve().parents[2]
HRP1 = REPO / "robots" / "hrp1" / "robot.yaml"
inertias = st.floats(min_value=1e-4, max_value=10.0)
steps = st.floats(min_value=1e-4, max_value=2e-3)


def _stepped_error(inertia, kp, kv, dt, steps=4000):
    """|x| after stepping one PD joint by semi-implicit Euler, as pybullet integrates."""
    x, v = 1e-3, 0.0
    for _ in range(steps):
        v += dt * (-kp * x - kv * v) / inertia
        x += dt * v
        if abs(x) > 1e3:
            break
    return abs(x)


@seed(20240610)
@settings(max_examples=200, deadline=None)
@given(inertia=inertias, dt=steps, role=st.sampled_from(sorted(DEFAULT_GAIN_RULES)))
def test_derived_gains_are_stable(inertia, dt, role):
    table = gains_from_inertia({"j": inertia}, {"j": role}, dt)
    gain = table["j"]
    rule = DEFAULT_GAIN_RULES[role]
    assert gain.kp_Nm_rad == pytest.approx(inertia * rule.omega_n_rad_s**2, rel=1e-12)
    assert gain.kv_Nms_rad == pytest.approx(
        2 * rule.damping_ratio * inertia * rule.omega_n_rad_s, rel=1e-12
    )
    eigenvalues = discrete_pd_eigenvalues(inertia, gain.kp_Nm_rad, gain.kv_Nms_rad, dt)
    assert np.max(np.abs(eigenvalues)) < 1.0


@seed(20240611)
@settings(max_examples=200, deadline=None)
@given(inertia=inertias, dt=steps, excess=st.floats(min_value=1.01, max_value=3.0))
def test_damping_past_the_bound_is_refused_and_diverges(inertia, dt, excess):
    kv = excess * 2.0 * inertia / dt  # kv·dt/I = 2·excess > 2
    with pytest.raises(RobotDescriptionError, match=r"'j'.*kv·dt/I"):
        check_pd_stability("j", inertia, 0.0, kv, dt)
    assert np.max(np.abs(discrete_pd_eigenvalues(inertia, 0.0, kv, dt))) > 1.0


@seed(20240612)
@settings(max_examples=200, deadline=None)
@given(
    inertia=inertias,
    dt=steps,
    b=st.floats(min_value=0.01, max_value=1.9),
    margin=st.floats(min_value=0.05, max_value=1.0),
)
def test_the_closed_form_bound_matches_the_eigenvalues(inertia, dt, b, margin):
    # Just inside a + 2b < 4: accepted and |λ| < 1; just outside: refused and |λ| > 1.
    for a, stable in ((4.0 - 2.0 * b - margin, True), (4.0 - 2.0 * b + margin, False)):
        if a <= 0.0:
            continue
        kp, kv = a * inertia / dt**2, b * inertia / dt
        largest = np.max(np.abs(discrete_pd_eigenvalues(inertia, kp, kv, dt)))
        if stable:
            check_pd_stability("j", inertia, kp, kv, dt)
            assert largest < 1.0
        else:
            with pytest.raises(RobotDescriptionError, match="unstable"):
                check_pd_stability("j", inertia, kp, kv, dt)
            assert largest > 1.0


def test_stepped_joint_agrees_with_the_bound():
    # The light ankle roll: I = 0.0016 kg·m², kv = 4 N·m·s/rad at 1 ms: kv·dt/I = 2.5.
    inertia, dt = 0.0016, 1e-3
    assert _stepped_error(inertia, 2e3, 4.0, dt) > 1.0  # diverges
    with pytest.raises(RobotDescriptionError, match=r"'ankle'.*2\.5 ≥ 2"):
        check_pd_stability("ankle", inertia, 2e3, 4.0, dt)
    derived = gains_from_inertia({"ankle": inertia}, {"ankle": "ankle_roll"}, dt)["ankle"]
    assert _stepped_error(inertia, derived.kp_Nm_rad, derived.kv_Nms_rad, dt) < 1e-9


def test_hrp1_inertia_is_the_crba_diagonal_plus_the_rotor():
    robot = RobotModel.load(HRP1)
    roles = find_joint_roles(robot)
    q = nominal_stance_configuration(robot, roles)
    inertia = joint_inertias_kgm2(robot, q)
    # Hand value for the ankle roll: the foot (2 kg box 0.24×0.14×0.05 m, CoM 0.065 m below
    # the axis; Ixx 0.003683 kg·m²) about the roll axis, plus 160² × 6.8e-6 kg·m² of rotor.
    foot = 0.003683 + 2.0 * 0.065**2
    assert inertia["l_ankle_roll"] == pytest.approx(foot + 160**2 * 6.8e-6, rel=1e-3)


def test_hrp1_hand_gains_are_reproduced_by_overrides(tmp_path):
    import yaml

    data = yaml.safe_load(HRP1.read_text())
    data["urdf"] = str(HRP1.parent / data["urdf"])
    data["actuators"] = str(HRP1.parent / data["actuators"])
    data["gains"] = {
        "hip_yaw": {"kp": 5e3, "kv": 10.0},
        "knee": {"kp": 1e4, "kv": 100.0},
        "l_ankle_roll": {"kp": 2e3, "kv": 4.0},
    }
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data))
    robot = RobotModel.load(path)
    table = derive_gains(robot, find_joint_roles(robot), 1e-3)
    assert (table["r_hip_yaw"].kp_Nm_rad, table["r_hip_yaw"].kv_Nms_rad) == (5e3, 10.0)
    assert table["r_hip_yaw"].source == "robot.yaml role"
    assert (table["l_ankle_roll"].kp_Nm_rad, table["l_ankle_roll"].source) == (
        2e3,
        "robot.yaml joint",
    )
    assert table["r_ankle_roll"].source == "rule"


def test_an_unstable_override_is_refused_at_load(tmp_path):
    import yaml

    data = yaml.safe_load(HRP1.read_text())
    data["urdf"] = str(HRP1.parent / data["urdf"])
    data.pop("actuators")  # no rotors: the ankle roll is light
    data["gains"] = {"ankle_roll": {"kp": 2e3, "kv": 40.0}}
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump(data))
    robot = RobotModel.load(path)
    with pytest.raises(RobotDescriptionError, match=r"'l_ankle_roll'.*kv = 40"):
        derive_gains(robot, find_joint_roles(robot), 1e-3)
