"""The one gain resolver: role tables, overrides by role or by joint name, one fallback."""

import pytest

from runpattern.errors import SimulationError
from runpattern.sim.controllers.gains import (
    DEFAULT_GAINS_BY_ROLE,
    FALLBACK_GAIN,
    PDGain,
    resolve_gains,
)
from runpattern.sim.controllers.running import LIGHT_JOINT_GAINS, RUNNING_GAINS_BY_ROLE

ROLES = {
    "l_knee": "knee",
    "r_knee": "knee",
    "l_ankle_pitch": "ankle_pitch",
    "l_hip_pitch": "hip_pitch",
    "r_hip_yaw": "hip_yaw",
    "arm_left_1_joint": "arm_1_joint",
    "l_shoulder_yaw": "shoulder_yaw",
}


def test_exact_role_then_longest_contained_key_then_fallback() -> None:
    gains = resolve_gains(ROLES)
    assert gains["l_knee"] == DEFAULT_GAINS_BY_ROLE["knee"] == PDGain(1e4, 100.0)
    assert gains["l_hip_pitch"] == PDGain(1e4, 100.0)
    assert gains["r_hip_yaw"] == PDGain(5e3, 10.0)
    assert gains["l_ankle_pitch"] == DEFAULT_GAINS_BY_ROLE["ankle"]
    assert gains["l_shoulder_yaw"] == DEFAULT_GAINS_BY_ROLE["shoulder"]
    assert gains["arm_left_1_joint"] == FALLBACK_GAIN
    assert list(gains) == list(ROLES)


def test_the_running_table_puts_light_gains_on_light_arm_joints() -> None:
    gains = resolve_gains(ROLES, RUNNING_GAINS_BY_ROLE)
    assert gains["l_shoulder_yaw"] == LIGHT_JOINT_GAINS["shoulder_yaw"] == PDGain(50.0, 0.5)
    assert gains["l_knee"] == DEFAULT_GAINS_BY_ROLE["knee"]


def test_overrides_by_role_and_by_joint_name() -> None:
    overrides = {"knee": PDGain(3e4, 300.0), "ankle": PDGain(1e5, 200.0), "r_knee": PDGain(1, 2)}
    gains = resolve_gains(ROLES, DEFAULT_GAINS_BY_ROLE, overrides)
    assert gains["l_knee"] == PDGain(3e4, 300.0)  # by role
    assert gains["r_knee"] == PDGain(1, 2)  # the joint's own name wins over its role
    assert gains["l_ankle_pitch"] == PDGain(1e5, 200.0)  # a key the role contains
    assert gains["l_hip_pitch"] == DEFAULT_GAINS_BY_ROLE["hip_pitch"]  # untouched


def test_an_override_naming_no_joint_and_no_role_is_refused() -> None:
    with pytest.raises(SimulationError, match=r"'tail'.*roles: \['ankle_pitch'"):
        resolve_gains(ROLES, DEFAULT_GAINS_BY_ROLE, {"tail": PDGain(1.0, 1.0)})
