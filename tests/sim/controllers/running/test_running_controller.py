"""Closed-loop smoke test of the stabilised controller: the HRP1 model hopping in place."""

from __future__ import annotations

import dataclasses
import itertools
from pathlib import Path

import numpy as np
import pytest

from runpattern.errors import SimulationError
from runpattern.pattern.running import RunningProblem, generate_running_pattern
from runpattern.pattern.trajectory import Pattern

ROBOT_DIR = Path(__file__).resolve().parents[4] / "robots" / "hrp1"
START_S = 0.5
REFERENCE_S = 0.6
RUN_S = 1.6


def _head(pattern: Pattern, n: int) -> Pattern:
    """The first n samples of a pattern (the controller only tracks the start)."""
    fields = {}
    for f in dataclasses.fields(pattern):
        value = getattr(pattern, f.name)
        fields[f.name] = value[:n] if isinstance(value, np.ndarray) else value
    return Pattern(**fields)


@pytest.fixture(scope="module")
def hopping():
    from runpattern.kinematics.whole_body import solve_whole_body
    from runpattern.robot.model import RobotModel
    from runpattern.sim.controllers.base import JointReferences

    # Table 1's timing at zero speed: hopping in place.
    solution = RunningProblem(
        speed_m_s=0.0,
        support_time_s=0.18,
        flight_time_s=0.12,
        leg_length_m=0.521,
        speed_gain_m_per_m_s=0.24,
        start_time_s=START_S,
    ).solve()
    robot = RobotModel.load(ROBOT_DIR / "robot.yaml")
    pattern = generate_running_pattern(solution)
    n = round(REFERENCE_S / pattern.dt_s)
    trajectory = solve_whole_body(_head(pattern, n), robot)
    references = JointReferences(
        time_s=trajectory.time_s,
        joint_names=trajectory.joint_names,
        q_ref_rad=trajectory.q_ref_rad,
        dq_ref_rad_s=trajectory.dq_ref_rad_s,
        base_position_ref_in_world=trajectory.base_position_in_world,
        base_velocity_ref_in_world=trajectory.base_velocity_in_world,
        phase=pattern.phase[:n],
    )
    return robot, solution, pattern, references


def _controller(hopping, options=None):
    from runpattern.robot.gains import derive_gains
    from runpattern.robot.roles import find_joint_roles
    from runpattern.sim.controllers.gains import gains_of_table
    from runpattern.sim.controllers.running import StabilisedController

    robot, solution, pattern, _ = hopping
    table = derive_gains(robot, find_joint_roles(robot), 1e-3, stabilised_run=True)
    gains = gains_of_table(table)
    return StabilisedController(robot, solution, pattern, gains, options)


def _hop(hopping, with_rotors: bool):
    from runpattern.sim.backend import robot_load_spec
    from runpattern.sim.controllers.running import StabilisedOptions
    from runpattern.sim.loop import simulate
    from runpattern.sim.pybullet_backend import PybulletBackend

    robot, _, _, references = hopping
    backend = PybulletBackend()
    try:
        backend.load_robot(
            robot_load_spec(
                robot.description,
                robot.actuators,
                joint_names=references.joint_names,
                with_rotors=with_rotors,
            )
        )
        # The controller compensates the rotors only where the simulator has them.
        options = StabilisedOptions(armature_scale=1.0 if with_rotors else 0.0)
        controller = _controller(hopping, options)
        result = simulate(backend, controller, references, duration_s=RUN_S)
    finally:
        backend.close()
    return controller, result


@pytest.fixture(scope="module")
def hops(hopping):
    """The hopping run with and without the simulated rotors, by ``with_rotors``."""
    return {with_rotors: _hop(hopping, with_rotors) for with_rotors in (True, False)}


def _contact_runs(in_contact: np.ndarray) -> list[tuple[int, int]]:
    """[start, end) sample ranges where in_contact holds."""
    edges = np.diff(np.concatenate(([0], in_contact.astype(int), [0])))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


#: A sole carries more than this normal force [N] when it is on the ground.
CONTACT_FORCE_N = 1.0
#: An air gap shorter than this [s] after a landing is a bounce, not a flight.
BOUNCE_GAP_S = 0.03
#: The landing impact: the first 10 ms [s] of a stance ...
IMPACT_WINDOW_S = 0.01
#: ... peak at most this share of the rest of that stance's peak vertical force.
IMPACT_PEAK_RATIO = 1.5


@pytest.mark.parametrize("with_rotors", [True, False], ids=["rotors", "no_rotors"])
def test_landings_stay_down_without_an_impact_spike(hops, with_rotors: bool) -> None:
    """Every landing after the start: no air gap under 30 ms, no first-10-ms force spike."""
    _, result = hops[with_rotors]
    log = result.log[result.log["t"] > START_S]
    dt_s = result.summary.dt_s
    landings = 0
    for side in ("left", "right"):
        fz = log[f"fz_{side}"].to_numpy()
        runs = _contact_runs(fz > CONTACT_FORCE_N)
        # A run that started before the start time, or is cut by the end, is no landing.
        runs = [(a, b) for a, b in runs if a > 0 and b < len(fz)]
        for (_, end), (start, _) in itertools.pairwise(runs):
            assert (start - end) * dt_s >= BOUNCE_GAP_S, f"{side} sole bounced"
        window = round(IMPACT_WINDOW_S / dt_s)
        for start, end in runs:
            assert end - start > window, f"{side} contact of {(end - start) * dt_s} s"
            impact, rest = fz[start : start + window].max(), fz[start + window : end].max()
            assert impact <= IMPACT_PEAK_RATIO * rest
            landings += 1
    assert landings >= 3


@pytest.mark.parametrize("with_rotors", [True, False], ids=["rotors", "no_rotors"])
def test_hops_in_place_without_falling(hops, with_rotors: bool) -> None:
    controller, result = hops[with_rotors]
    assert result.fall is None
    touchdowns = [e for e in controller.events if e[2] == "touchdown"]
    # 1.1 s of running after the start at 0.3 s a step: three touchdowns, each after a flight.
    assert len(touchdowns) >= 3
    assert result.summary.steps_with_flight >= 3
    log = result.log
    after_start = log[log["t"] > START_S]
    # In place: the base stays within 0.15 m of where it started, trunk within 0.2 rad.
    assert np.max(np.abs(after_start["base_x"].to_numpy())) < 0.15
    assert np.max(np.abs(after_start[["base_roll", "base_pitch"]].to_numpy())) < 0.2


def test_references_must_be_on_the_step_grid(hopping) -> None:
    references = hopping[3]
    with pytest.raises(SimulationError, match="resample"):
        _controller(hopping).reset(references, 5e-4)


def test_every_joint_needs_a_gain(hopping) -> None:
    from runpattern.sim.controllers.running import StabilisedController

    robot, solution, pattern, references = hopping
    controller = StabilisedController(robot, solution, pattern, {})
    with pytest.raises(SimulationError, match="no PD gains"):
        controller.reset(references, references.dt_s)


def test_slip_damping_acts_only_on_the_sole_motion(hopping) -> None:
    from runpattern.sim.backend import BaseState
    from runpattern.sim.controllers.running.stance import slip_damping_torques_Nm
    from runpattern.sim.controllers.running.stance_force import planted_leg_rates

    robot, _, _, references = hopping
    controller = _controller(hopping)
    controller.reset(references, references.dt_s)
    estimator = controller._estimator
    leg = estimator.leg_array_indices[0]
    rng = np.random.default_rng(5)
    base = BaseState(
        position_in_world=np.array([0.0, 0.0, 0.8]),
        orientation_xyzw=np.array([0.0, 0.0, 0.0, 1.0]),
        rpy_rad=np.zeros(3),
        linear_velocity_in_world=np.array([3.0, 0.2, -0.5]),
        angular_velocity_in_world=np.array([0.1, -0.3, 0.2]),
    )
    q = references.q_ref_rad[0].copy()
    dq = rng.normal(size=q.size)
    state = estimator.measure(base, q, dq)
    _, v = estimator.configuration(base, q, dq)
    dq[leg] = planted_leg_rates(state.leg_jacobians[0], state.base_jacobians[0], v[:6])
    damping = (
        controller.options.stance_slip_damping_rate_1_s
        * robot.armature_kgm2[estimator.to_model[leg]]
    )
    # A planted sole: no damping torque (round-off, 1e-9 N·m).
    np.testing.assert_allclose(slip_damping_torques_Nm(state, 0, dq[leg], damping), 0.0, atol=1e-9)
    slip = rng.normal(size=leg.size)
    moving = dq.copy()
    moving[leg] += slip
    torque = slip_damping_torques_Nm(state, 0, moving[leg], damping)
    # A slipping sole: −rate·armature·(q̇ − q̇_planted), which takes power out.
    np.testing.assert_allclose(torque, -damping * slip, rtol=1e-9)
    assert torque @ slip < 0.0


def test_arm_swing_gain_is_the_spec_gain_and_is_measured(hops, hopping) -> None:
    """Eq. 24's k_arm as commanded is the problem's, with no factor; the realised is reported."""
    controller, _ = hops[True]
    diagnostics = controller.diagnostics(START_S)
    assert diagnostics["arm_swing_gain_commanded"] == hopping[1].problem.arm_swing_gain
    assert np.isfinite(diagnostics["arm_swing_gain_realised"])


#: Least distance [rad] of a leg or arm joint from its URDF limits while running.
LIMIT_MARGIN_RAD = 0.02


def test_arm_joints_stay_off_their_stops(hops, hopping) -> None:
    """Posture and eq. 24 targets are clamped inside the limits: no arm joint on a stop."""
    robot = hopping[0]
    _, result = hops[True]
    log = result.log[result.log["t"] > START_S]
    for arm in robot.description.arms or ():
        for name in arm.joint_names:
            i = robot.joint_index(name)
            q = log[f"q_{name}"].to_numpy()
            assert np.min(q - robot.lower_limits_rad[i]) >= LIMIT_MARGIN_RAD, name
            assert np.min(robot.upper_limits_rad[i] - q) >= LIMIT_MARGIN_RAD, name
