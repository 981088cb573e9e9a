"""The controller factory: which controller each setting builds, the robot's gains and soles,
and sim.gains in every one."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from runpattern.errors import SimulationError
from runpattern.pattern.running import RunningSolution, generate_running_pattern
from runpattern.pattern.trajectory import GaitKind
from runpattern.robot.roles import find_joint_roles
from runpattern.sim.backend import SoleRectangle
from runpattern.sim.controllers import (
    ControllerInputs,
    JointReferences,
    PaperPDController,
    PDGain,
    StabilisedController,
    WalkStabiliser,
    build_controller,
)
from runpattern.sim.controllers.factory import controller_gains
from runpattern.sim.settings import ControllerKind, ControllerSettings

ROBOT_YAML = Path(__file__).resolve().parents[3] / "robots" / "hrp1" / "robot.yaml"
#: HRP1's box foot (0.24 x 0.14 m) centred under the ankle, as the backend reads it.
SOLE = SoleRectangle(0.0, 0.0, 0.12, 0.07)
#: HRP1's robot.yaml gains (robots/hrp1/build_urdf.py): hip pitch, and shoulder yaw
#: for every controller and for the stabilised run.
HIP_PITCH = PDGain(1e4, 100.0)
SHOULDER_YAW = PDGain(1e3, 10.0)
SHOULDER_YAW_RUNNING = PDGain(50.0, 0.5)
#: Overrides of the spec's sim.gains: one by role, one by joint name.
OVERRIDES = {"knee": PDGain(1234.0, 5.5), "l_hip_pitch": PDGain(77.0, 0.7)}


@pytest.fixture(scope="module")
def robot():
    from runpattern.robot.model import RobotModel

    return RobotModel.load(ROBOT_YAML)


@pytest.fixture(scope="module")
def run_inputs(robot, table1_solution: RunningSolution) -> ControllerInputs:
    return ControllerInputs(
        robot=robot,
        roles=find_joint_roles(robot),
        pattern=generate_running_pattern(table1_solution),
        joint_names=robot.joint_names,
        dt_s=1e-3,
        with_rotors=True,
        gravity_m_s2=9.81,
        running=table1_solution,
    )


@pytest.fixture(scope="module")
def walk_inputs(run_inputs: ControllerInputs) -> ControllerInputs:
    # The factory reads only the pattern's kind; a walk needs no running solution.
    walk = dataclasses.replace(run_inputs.pattern, kind=GaitKind.WALK)
    return dataclasses.replace(run_inputs, pattern=walk, running=None)


def _references(robot) -> JointReferences:
    names = robot.joint_names
    return JointReferences.constant(names, np.zeros(len(names)), (0.0, 0.0, 0.8), 0.01, 1e-3)


@pytest.mark.parametrize(
    ("kind", "landing", "gait", "expected"),
    [
        (ControllerKind.PAPER_PD, True, "run", PaperPDController),
        (ControllerKind.PAPER_PD, False, "walk", PaperPDController),
        (ControllerKind.STABILISED, True, "run", StabilisedController),
        (ControllerKind.STABILISED, True, "walk", WalkStabiliser),
    ],
)
def test_each_setting_selects_its_controller(request, kind, landing, gait, expected) -> None:
    inputs = request.getfixturevalue(f"{gait}_inputs")
    settings = ControllerSettings(kind=kind, landing_modification=landing)
    controller = build_controller(settings, inputs)
    assert type(controller) is expected
    if isinstance(controller, WalkStabiliser):
        assert isinstance(controller.inner, PaperPDController)
        assert controller.inner.landing is None and controller.soles == (SOLE, SOLE)


def test_the_landing_modification_only_where_asked_and_only_on_a_run(robot, run_inputs) -> None:
    refs = _references(robot)
    for landing in (True, False):
        settings = ControllerSettings(landing_modification=landing)
        controller = build_controller(settings, run_inputs)
        assert isinstance(controller, PaperPDController)
        controller.reset(refs, refs.dt_s)
        assert (controller.landing is not None) is landing


def _gains_after_reset(controller, refs: JointReferences) -> tuple[np.ndarray, np.ndarray]:
    controller.reset(refs, refs.dt_s)
    pd = controller.inner if isinstance(controller, WalkStabiliser) else controller
    return pd.kp_Nm_rad, pd.kv_Nms_rad


@pytest.mark.parametrize(
    ("kind", "gait"),
    [
        (ControllerKind.PAPER_PD, "run"),
        (ControllerKind.PAPER_PD, "walk"),
        (ControllerKind.STABILISED, "run"),
        (ControllerKind.STABILISED, "walk"),
    ],
)
def test_sim_gains_reach_every_controller_by_role_and_by_joint_name(
    request, robot, kind, gait
) -> None:
    inputs = request.getfixturevalue(f"{gait}_inputs")
    refs = _references(robot)
    names = list(refs.joint_names)
    kp, kv = _gains_after_reset(build_controller(ControllerSettings(kind, OVERRIDES), inputs), refs)
    for name in ("l_knee", "r_knee"):  # by role
        i = names.index(name)
        assert (kp[i], kv[i]) == (1234.0, 5.5)
    i = names.index("l_hip_pitch")  # by joint name: that joint only
    assert (kp[i], kv[i]) == (77.0, 0.7)
    i = names.index("r_hip_pitch")
    assert (kp[i], kv[i]) == (HIP_PITCH.kp_Nm_rad, HIP_PITCH.kv_Nms_rad)


def test_without_overrides_each_controller_keeps_the_robots_own_gains(robot, run_inputs) -> None:
    refs = _references(robot)
    i = list(refs.joint_names).index("l_shoulder_yaw")
    paper = _gains_after_reset(build_controller(ControllerSettings(), run_inputs), refs)
    running = _gains_after_reset(
        build_controller(ControllerSettings(ControllerKind.STABILISED), run_inputs), refs
    )
    assert paper[0][i] == SHOULDER_YAW.kp_Nm_rad  # robot.yaml gains:
    # The stabilised run derives the arms' gains from their inertia (rotors included).
    from runpattern.sim.controllers.running.arm_gains import (
        ARM_BANDWIDTH_PER_STRIDE,
        arm_inertias_kgm2,
        stride_angular_frequency_rad_s,
    )

    problem = run_inputs.running.problem
    omega = ARM_BANDWIDTH_PER_STRIDE * stride_angular_frequency_rad_s(
        problem.support_time_s, problem.flight_time_s
    )
    from runpattern.sim.controllers.running.controller import (
        JOINT_LIMIT_MARGIN_RAD,
        POSTURE_LIMIT_MARGIN_RAD,
    )

    # At the posture the controller holds: the references' first sample, off the stops.
    order = np.argsort([robot.joint_index(name) for name in refs.joint_names])
    margin = JOINT_LIMIT_MARGIN_RAD + POSTURE_LIMIT_MARGIN_RAD
    posture = np.clip(
        refs.q_ref_rad[0][order],
        robot.lower_limits_rad + margin,
        robot.upper_limits_rad - margin,
    )
    inertia = arm_inertias_kgm2(robot, posture, ["l_shoulder_yaw"])
    assert running[0][i] == pytest.approx(inertia["l_shoulder_yaw"] * omega**2, rel=1e-9)
    assert running[0][i] != SHOULDER_YAW_RUNNING.kp_Nm_rad  # not stabilised_run.joint_gains


def test_a_user_gain_on_an_arm_joint_wins_over_the_derived_one(robot, run_inputs) -> None:
    refs = _references(robot)
    i = list(refs.joint_names).index("l_shoulder_yaw")
    settings = ControllerSettings(
        ControllerKind.STABILISED, gains={"shoulder_yaw": PDGain(7.0, 0.7)}
    )
    kp, kv = _gains_after_reset(build_controller(settings, run_inputs), refs)
    assert (kp[i], kv[i]) == (7.0, 0.7)


def test_the_stabilised_run_takes_hrp1s_balance_gains_and_sole(run_inputs) -> None:
    controller = build_controller(ControllerSettings(ControllerKind.STABILISED), run_inputs)
    assert isinstance(controller, StabilisedController)
    assert controller.gains.height_kp_N_m == 2.0e4
    assert controller.gains.attitude_kv_Nms_rad == (150.0, 150.0, 40.0)
    assert controller.options.sole_half_length_m == pytest.approx(0.12, abs=1e-12)
    assert controller.options.sole_half_width_m == pytest.approx(0.07, abs=1e-12)


def test_an_unstable_override_is_refused_naming_the_joint(run_inputs) -> None:
    # HRP1's ankle roll carries I ≈ 0.186 kg·m² (rotor included): kv = 400 gives
    # kv·dt/I ≈ 2.15 ≥ 2 at 1 ms.
    settings = ControllerSettings(gains={"l_ankle_roll": PDGain(2e3, 400.0)})
    with pytest.raises(SimulationError, match=r"l_ankle_roll.*kv·dt/I"):
        controller_gains(settings, run_inputs)


def test_what_a_controller_cannot_be_built_on_is_refused(run_inputs) -> None:
    stabilised = ControllerSettings(ControllerKind.STABILISED)
    with pytest.raises(SimulationError, match="running solution"):
        build_controller(stabilised, dataclasses.replace(run_inputs, running=None))
    with pytest.raises(SimulationError, match="'tail'"):
        build_controller(ControllerSettings(gains={"tail": PDGain(1, 1)}), run_inputs)
