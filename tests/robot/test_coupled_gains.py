"""Gains of joints that share light links: the coupled discrete bound, and the load floor."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runpattern.errors import RobotDescriptionError
from runpattern.robot.gains import (
    COUPLED_DAMPING_TARGET,
    GRAVITY_STIFFNESS_FACTOR,
    check_coupled_stability,
    coupled_pd_numbers,
    derive_gains,
    gravity_stiffness_floor,
    joint_space_inertia_kgm2,
    nominal_stance_configuration,
)
from runpattern.robot.model import RobotModel
from runpattern.robot.roles import find_joint_roles

ROOT = Path(__file__).resolve().parents[2]
DT_S = 1e-3


def _robot(name: str):
    robot = RobotModel.load(ROOT / "robots" / name / "robot.yaml")
    roles = find_joint_roles(robot)
    q = nominal_stance_configuration(robot, roles)
    return robot, roles, joint_space_inertia_kgm2(robot, q, with_rotors=False)


def _arrays(table):
    return (
        np.array([g.kp_Nm_rad for g in table.gains]),
        np.array([g.kv_Nms_rad for g in table.gains]),
    )


def test_one_joint_alone_gives_its_own_numbers() -> None:
    # A single joint of inertia I: λ(dt·M⁻¹·Kv) = kv·dt/I, λ(dt²·M⁻¹·Kp) = kp·dt²/I.
    mass_matrix = np.diag([50.0] * 6 + [0.2])
    a, b = coupled_pd_numbers(mass_matrix, np.array([2e3]), np.array([4.0]), DT_S)
    assert a == pytest.approx(2e3 * DT_S**2 / 0.2, rel=1e-12)
    assert b == pytest.approx(4.0 * DT_S / 0.2, rel=1e-12)


def test_jvrc1s_derived_gains_are_scaled_into_the_coupled_bound() -> None:
    robot, roles, mass_matrix = _robot("jvrc1")
    table = derive_gains(robot, roles, DT_S, with_rotors=False)
    a, b = coupled_pd_numbers(mass_matrix, *_arrays(table), DT_S)
    assert b <= COUPLED_DAMPING_TARGET + 1e-9
    assert a + 2.0 * b < 4.0
    # The waist pitch took part in the light-pelvis mode and was scaled down.
    assert table["WAIST_P"].source == "rule (coupled)"


def test_gains_that_diverge_together_are_refused_naming_the_joints() -> None:
    robot, roles, mass_matrix = _robot("talos")
    table = derive_gains(robot, roles, DT_S, with_rotors=False)
    kp, kv = _arrays(table)
    for i, name in enumerate(robot.joint_names):
        if roles.role_of(name) in ("hip_roll", "hip_pitch", "knee"):
            kv[i] = 200.0  # each alone stable (kv·dt/I ≤ 0.47), together λ ≈ 3.3
    with pytest.raises(RobotDescriptionError, match=r"leg_.*_joint.*λ_max\(dt·M⁻¹·Kv\)"):
        check_coupled_stability(robot.joint_names, mass_matrix, kp, kv, DT_S)


def test_load_carrying_joints_hold_twice_the_bodys_toppling_stiffness() -> None:
    robot, roles, _ = _robot("talos")
    q = nominal_stance_configuration(robot, roles)
    floor = gravity_stiffness_floor(robot, roles, q)
    ankle = roles.joint_of("left", "ankle_pitch")
    height = robot.com_in_world(q)[2] - robot.joint_axis(q, ankle).origin_in_world[2]
    weight = robot.total_mass_kg * 9.81
    assert floor[ankle] == pytest.approx(GRAVITY_STIFFNESS_FACTOR * weight * height, rel=1e-12)
    assert roles.joint_of("left", "hip_yaw") not in floor  # no gravity about a vertical axis
    # The swing-inertia rule alone gives I·ω_n² = 265 N·m/rad there; the floor wins.
    gain = derive_gains(robot, roles, DT_S, with_rotors=False)[ankle]
    assert gain.inertia_kgm2 * 100.0**2 < floor[ankle]
    assert (gain.source, gain.kp_Nm_rad) == ("rule", pytest.approx(floor[ankle], rel=1e-12))
