"""The one gain resolver (the robot's gains under sim.gains) and its stability check."""

import pytest

from runpattern.errors import RobotDescriptionError, SimulationError
from runpattern.robot.gains import DerivedGain, GainTable, check_pd_stability
from runpattern.sim.controllers.gains import PDGain, gains_of_table, resolve_gains

ROLES = {
    "l_knee": "knee",
    "r_knee": "knee",
    "l_ankle_pitch": "ankle_pitch",
    "l_hip_pitch": "hip_pitch",
    "arm_left_1_joint": "arm_1_joint",
}
#: The robot's own gains of those joints (derived or robot.yaml's).
ROBOT = {
    "l_knee": PDGain(1e4, 100.0),
    "r_knee": PDGain(1e4, 100.0),
    "l_ankle_pitch": PDGain(2e3, 4.0),
    "l_hip_pitch": PDGain(9e3, 90.0),
    "arm_left_1_joint": PDGain(50.0, 0.5),
}


def test_without_overrides_every_joint_keeps_the_robots_gains() -> None:
    gains = resolve_gains(ROLES, ROBOT)
    assert gains == ROBOT
    assert list(gains) == list(ROLES)


def test_overrides_by_role_and_by_joint_name() -> None:
    overrides = {"knee": PDGain(3e4, 300.0), "ankle": PDGain(1e5, 200.0), "r_knee": PDGain(1, 2)}
    gains = resolve_gains(ROLES, ROBOT, overrides)
    assert gains["l_knee"] == PDGain(3e4, 300.0)  # by role
    assert gains["r_knee"] == PDGain(1, 2)  # the joint's own name wins over its role
    assert gains["l_ankle_pitch"] == PDGain(1e5, 200.0)  # a key the role contains
    assert gains["l_hip_pitch"] == ROBOT["l_hip_pitch"]  # untouched


def test_the_longest_role_key_wins() -> None:
    overrides = {"ankle": PDGain(1.0, 0.1), "ankle_pitch": PDGain(2.0, 0.2)}
    assert resolve_gains(ROLES, ROBOT, overrides)["l_ankle_pitch"] == PDGain(2.0, 0.2)


def test_an_override_naming_no_joint_and_no_role_is_refused() -> None:
    with pytest.raises(SimulationError, match=r"'tail'.*roles: \['ankle_pitch'"):
        resolve_gains(ROLES, ROBOT, {"tail": PDGain(1.0, 1.0)})


def test_a_joint_without_robot_gains_is_refused() -> None:
    with pytest.raises(SimulationError, match="l_knee"):
        resolve_gains({"l_knee": "knee"}, {})


def _table(inertia_kgm2: float, dt_s: float = 1e-3) -> GainTable:
    gain = DerivedGain("l_ankle_roll", "ankle_roll", inertia_kgm2, 2e3, 4.0, "rule", 0.0, 0.0)
    return GainTable(gains=(gain,), dt_s=dt_s)


def test_gains_of_a_table_keep_its_numbers() -> None:
    assert gains_of_table(_table(0.2)) == {"l_ankle_roll": PDGain(2e3, 4.0)}


def test_the_issues_light_ankle_under_hrp1_damping_is_refused() -> None:
    # kv = 4 N·m·s/rad on I = 0.0016 kg·m² at 1 ms: kv·dt/I = 2.5 ≥ 2 (diverges).
    with pytest.raises(RobotDescriptionError, match=r"l_ankle_roll.*kv·dt/I = 2\.5"):
        check_pd_stability("l_ankle_roll", 0.0016, 2e3, 4.0, 1e-3)
    # With HRP1's rotor (I = 0.186 kg·m²) the same gains have kv·dt/I = 0.02.
    check_pd_stability("l_ankle_roll", 0.186, 2e3, 4.0, 1e-3)
