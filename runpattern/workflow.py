"""From a spec to a simulated run: pattern → whole-body IK → controller → pybullet.

The one module above the stages: :func:`plan_simulation` does everything that
can fail on bad input (the spec, the robot, reach and joint limits over the
whole pattern) before any physics; :func:`run_plan` builds the controller
(:func:`~runpattern.sim.controllers.factory.build_controller`) and simulates;
:func:`summary_document` assembles the ``summary.json`` contract. The spec's
``sim:`` section reaches the sim layer only as
:class:`~runpattern.sim.settings.SimulationSettings` (``SimSpec.to_settings``),
and library errors that concern a key come back as "key = value" messages.
Nothing here writes files.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import KinematicsError, RobotDescriptionError, SimulationError, SpecError
from runpattern.kinematics.leg_ik import LegIK, make_leg_ik
from runpattern.kinematics.multibody_zmp import multibody_zmp_in_world
from runpattern.kinematics.whole_body import JointTrajectory, WholeBodyKinematics
from runpattern.pattern.gaits import GaitSolution
from runpattern.pattern.trajectory import GaitKind, Pattern, Phase
from runpattern.pattern.walking import correct_walking_pattern
from runpattern.robot.actuators import ActuatorTable, load_actuator_table
from runpattern.robot.masses import MassCheck, check_link_masses
from runpattern.robot.model import RobotModel
from runpattern.robot.roles import RoleTable, find_joint_roles
from runpattern.robot.sole import sole_rectangles
from runpattern.robot.stance import leg_geometry
from runpattern.side import SIDES
from runpattern.sim.backend import (
    MASSLESS_LINK_MASS_KG,
    links_left_out_of_simulation,
    robot_load_spec,
)
from runpattern.sim.controllers.base import Controller, JointReferences
from runpattern.sim.controllers.factory import (
    ControllerInputs,
    build_controller,
    controller_gains,
)
from runpattern.sim.controllers.factory import uses_walk_stabiliser as _uses_walk_stabiliser
from runpattern.sim.falls import FallDetector
from runpattern.sim.joint_roles import joint_roles
from runpattern.sim.loop import LoopOptions, ProgressCallback, SimulationResult, simulate
from runpattern.sim.settings import ControllerKind, RunSettings, SimulationSettings
from runpattern.sim.snapshots import CameraSettings
from runpattern.sim.summary import complete_runs, ground_contacts, rising_edges
from runpattern.sim.zmp import ZmpReference, zmp_summary
from runpattern.spec import GaitSpec, WalkSpec, solve_gait

__all__ = [
    "GIF_FRAME_MS",
    "MULTIBODY_ZMP_ITERATIONS",
    "SimulationPlan",
    "ZmpCorrection",
    "build_plan_controller",
    "duration_s",
    "leg_lengths_m",
    "plan_simulation",
    "run_plan",
    "snapshot_times_s",
    "summary_document",
    "target_reached_time_s",
    "uses_walk_stabiliser",
    "zmp_reference",
]

FloatArray = NDArray[np.float64]

#: Multibody-ZMP corrections of a walk's CoM (Kajita 2003); each costs one IK solve.
MULTIBODY_ZMP_ITERATIONS = 2

#: Camera of the frames and GIF: a side view close enough to see the legs (Fig. 11).
RUN_CAMERA = CameraSettings(width_px=480, height_px=360, distance_m=2.4, target_height_m=0.7)
#: Length of the animated GIF at the end of the run, in [s].
GIF_SPAN_S = 2.0
#: Display time of a GIF frame in [ms]: 40 frames over 2 s play in real time.
GIF_FRAME_MS = 50


@dataclass(frozen=True)
class ZmpCorrection:
    """The multibody-ZMP correction of a walk's CoM, as applied.

    Attributes:
        asked: Corrections planned (:data:`MULTIBODY_ZMP_ITERATIONS`).
        applied: Corrections kept: fewer when a corrected pattern left the
            robot's reach or joint limits (the last feasible one is simulated).
        largest_error_before_m: Largest horizontal distance in [m] of the joint
            references' multibody ZMP from the planned ZMP, before any correction.
        largest_error_after_m: The same for the references simulated.
    """

    asked: int
    applied: int
    largest_error_before_m: float
    largest_error_after_m: float


@dataclass(frozen=True)
class SimulationPlan:
    """Everything a run needs, computed and checked before the physics starts.

    Attributes:
        spec: The validated spec.
        spec_path: Where it was read from.
        robot: The loaded robot model.
        actuators: Its actuator table, or None.
        solution: The solved gait and its pattern.
        trajectory: Whole-body joint references of the pattern.
        references: The same, as the controllers take them.
        settings: The spec's ``sim:`` section as the sim layer's parameters.
        roles: The robot's joint roles, found from its kinematics.
        masses: Its links' masses as pinocchio and pybullet load them.
        zmp_correction: How a walk's CoM was corrected for its multibody ZMP (None
            for a run, or a walk without a ZMP reference).
    """

    spec: GaitSpec
    spec_path: Path
    robot: RobotModel
    actuators: ActuatorTable | None
    solution: GaitSolution
    trajectory: JointTrajectory
    references: JointReferences
    settings: SimulationSettings
    roles: RoleTable
    masses: MassCheck
    zmp_correction: ZmpCorrection | None = None

    @property
    def run_settings(self) -> RunSettings:
        """How the run is stepped, logged and filmed."""
        return self.settings.run


def plan_simulation(
    spec: GaitSpec,
    spec_path: Path,
    robot_path: Path | None,
    progress: ProgressCallback | None = None,
) -> SimulationPlan:
    """Solve the gait and its joint references; check reach, limits and the controller's gains.

    Raises:
        SpecError: The spec names no robot, or fails a cross-field check.
        RobotDescriptionError: The robot description is wrong.
        ReachError: The pattern asks a limb for an unreachable pose.
    """
    if robot_path is None:
        raise SpecError("robot", None, "simulate needs a robot: add robot: path/to/robot.yaml")
    settings = spec.sim.to_settings()
    robot = RobotModel.load(robot_path)
    description = robot.description
    actuators = None
    if description.actuators_path is not None:
        actuators = load_actuator_table(description.actuators_path, robot.joint_names)
    if settings.run.torque_limits and actuators is None:
        raise SpecError("sim.torque_limits", True, "the robot description names no actuators")
    masses = check_link_masses(description.urdf_path, description.source_path)
    roles = find_joint_roles(robot)
    solution = solve_gait(spec, height_offset_m=description.pendulum.height_offset_m)
    _check_reach(robot, roles, solution)
    _check_controller(spec, settings, robot, roles, solution)
    kinematics = WholeBodyKinematics(robot)
    trajectory = kinematics.solve(solution.pattern, progress=progress)
    zmp_correction = None
    if isinstance(spec, WalkSpec):
        solution, trajectory, zmp_correction = _follow_planned_zmp(
            spec, robot, kinematics, solution, trajectory, progress
        )
    references = JointReferences.from_trajectory(trajectory, solution.pattern.phase)
    return SimulationPlan(
        spec,
        spec_path,
        robot,
        actuators,
        solution,
        trajectory,
        references,
        settings,
        roles,
        masses,
        zmp_correction,
    )


def _follow_planned_zmp(
    spec: WalkSpec,
    robot: RobotModel,
    kinematics: WholeBodyKinematics,
    solution: GaitSolution,
    trajectory: JointTrajectory,
    progress: ProgressCallback | None,
) -> tuple[GaitSolution, JointTrajectory, ZmpCorrection | None]:
    """Correct a walk's CoM until the robot's multibody ZMP follows the planned one.

    :data:`MULTIBODY_ZMP_ITERATIONS` times: the multibody ZMP of the joint
    references, its error against the plan, the CoM moved by preview control of
    that error (:func:`~runpattern.pattern.walking.correct_walking_pattern`), the
    IK solved again. The pattern's ZMP reference stays the plan. A correction
    whose IK fails (reach or joint limits) is dropped with the ones after it: the
    last pattern the robot can follow is kept.
    """
    params = spec.walking_parameters(robot.description.pendulum.height_offset_m)
    pattern = solution.pattern
    reference = pattern.zmp_reference_in_world
    if reference is None:
        return solution, trajectory, None
    error = reference - multibody_zmp_in_world(robot, trajectory, params.gravity_m_s2)
    before_m = _largest_horizontal_m(error)
    applied = 0
    for _ in range(MULTIBODY_ZMP_ITERATIONS):
        corrected = correct_walking_pattern(pattern, params, error)
        try:
            trajectory_corrected = kinematics.solve(corrected, progress=progress)
        except KinematicsError:
            # A corrected CoM a limb cannot follow (iCub's ±35° ankle pitch): keep
            # the last pattern whose references were within reach and limits.
            break
        pattern, trajectory = corrected, trajectory_corrected
        error = reference - multibody_zmp_in_world(robot, trajectory, params.gravity_m_s2)
        applied += 1
    record = ZmpCorrection(
        MULTIBODY_ZMP_ITERATIONS, applied, before_m, _largest_horizontal_m(error)
    )
    return dataclasses.replace(solution, pattern=pattern), trajectory, record


def _largest_horizontal_m(error_m: FloatArray) -> float:
    """Largest horizontal length of a (T, 2 or 3) array of ZMP errors in [m]."""
    return float(np.max(np.linalg.norm(np.asarray(error_m)[:, :2], axis=1)))


def _inputs(
    settings: SimulationSettings,
    robot: RobotModel,
    roles: RoleTable,
    solution: GaitSolution,
    joint_names: Sequence[str],
) -> ControllerInputs:
    return ControllerInputs(
        robot=robot,
        roles=roles,
        pattern=solution.pattern,
        joint_names=tuple(joint_names),
        dt_s=settings.run.dt_s,
        with_rotors=settings.run.rotor_inertia and robot.actuators is not None,
        gravity_m_s2=solution.gravity_m_s2,
        running=solution.running,
    )


def _controller_inputs(plan: SimulationPlan) -> ControllerInputs:
    return _inputs(
        plan.settings, plan.robot, plan.roles, plan.solution, plan.references.joint_names
    )


def _check_reach(robot: RobotModel, roles: RoleTable, solution: GaitSolution) -> None:
    """Refuse a run whose neutral leg length l0 the legs cannot reach, before the IK."""
    running = solution.running
    if running is None:
        return
    leg_length = running.problem.leg_length_m
    for leg in robot.description.legs:
        geometry = leg_geometry(robot, roles, leg.side)
        if not geometry.leg_length_min_m <= leg_length <= geometry.leg_length_max_m:
            raise SpecError(
                "gait.leg_length",
                leg_length,
                f"the {leg.side} leg cannot reach it at t = 0 s (the pattern starts at l0): "
                f"{robot.description.name!r} reaches {geometry.leg_length_min_m:.3f}-"
                f"{geometry.leg_length_max_m:.3f} m (hip-pitch to ankle-pitch axis over the "
                "knee's limits; `runpattern robot check`)",
            )


def _check_controller(
    spec: GaitSpec,
    settings: SimulationSettings,
    robot: RobotModel,
    roles: RoleTable,
    solution: GaitSolution,
) -> None:
    """Refuse bad ``sim.gains`` keys and unstable gains, and find the soles, before the IK."""
    inputs = _inputs(settings, robot, roles, solution, robot.joint_names)
    try:
        controller_gains(settings.controller, inputs)
    except SimulationError as error:
        if not spec.sim.gains:  # the robot's own gains (the message says from where)
            raise RobotDescriptionError(f"{robot.description.source_path}: {error}") from None
        keys = sorted(spec.sim.gains)
        raise SpecError("sim.gains", keys, str(error)) from None
    if settings.controller.kind is ControllerKind.STABILISED:
        sole_rectangles(robot)


def build_plan_controller(plan: SimulationPlan) -> Controller:
    """The plan's controller (:func:`~runpattern.sim.controllers.factory.build_controller`).

    Args:
        plan: The checked plan.

    Raises:
        SpecError: ``sim.controller`` cannot drive this gait as configured.
    """
    try:
        return build_controller(plan.settings.controller, _controller_inputs(plan))
    except SimulationError as error:
        raise SpecError("sim.controller", plan.spec.sim.controller, str(error)) from None


def uses_walk_stabiliser(plan: SimulationPlan) -> bool:
    """Whether the plan runs the walking stabiliser: ``controller: stabilised`` on a walk."""
    return _uses_walk_stabiliser(plan.settings.controller.kind, plan.solution.pattern.kind)


def snapshot_times_s(
    settings: RunSettings, duration_s: float
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(PNG frame times spread over the run, GIF frame times over its last GIF_SPAN_S), [s].

    Times are rounded to the step, so a snapshot is matched to its set exactly.
    """
    dt = settings.dt_s
    frames = [duration_s * (i + 1) / (settings.snapshots + 1) for i in range(settings.snapshots)]
    gif_start = max(0.0, duration_s - GIF_SPAN_S)
    gif: list[float] = (
        list(np.linspace(gif_start, duration_s - dt, settings.gif_frames))
        if settings.gif_frames
        else []
    )
    on_grid = [tuple(round(t / dt) * dt for t in times) for times in (frames, gif)]
    return on_grid[0], on_grid[1]


def _options(plan: SimulationPlan, duration_s: float) -> LoopOptions:
    run = plan.run_settings
    frames, gif = snapshot_times_s(run, duration_s)
    return LoopOptions(
        record_every=run.record_every,
        snapshot_times_s=tuple(sorted({*frames, *gif})),
        camera=RUN_CAMERA,
        torque_limits_Nm=_torque_limits(plan) if run.torque_limits else None,
    )


def _torque_limits(plan: SimulationPlan) -> FloatArray:
    """Torque limit per joint in the references' order (inf where no actuator is known)."""
    table = plan.actuators
    if table is None:  # plan_simulation refuses this combination before any work
        return np.full(len(plan.references.joint_names), np.inf)
    return np.array(
        [
            table[name].torque_limit_Nm if name in table else np.inf
            for name in plan.references.joint_names
        ]
    )


def duration_s(plan: SimulationPlan) -> float:
    """Simulated time in [s]: the settings', else the references' length."""
    duration = plan.run_settings.duration_s
    return duration if duration is not None else plan.references.duration_s


def leg_lengths_m(legs: Sequence[LegIK], q_rad: FloatArray) -> FloatArray:
    """Vertical body-to-sole distance of each leg, −z of the sole in the body frame, (2, N) [m].

    The paper's leg length l (eq. 1, Figures 5 and 8) for a body that stays upright.

    Args:
        legs: Leg IK (their chains give the FK), left then right.
        q_rad: Joint angles (N, n_joints) in the robot's joint order.
    """
    n = q_rad.shape[0]
    lengths = np.zeros((len(legs), n))
    for s, leg in enumerate(legs):
        # The chain's product of exponentials (LegChain.sole_pose_in_body), every row at once.
        chain = leg.chain
        rotation = np.broadcast_to(np.eye(3), (n, 3, 3))
        translation = np.zeros((n, 3))
        for axis, point, is_revolute, column in zip(
            chain.axes_in_body, chain.points_in_body, chain.revolute, chain.joint_indices,
            strict=True,
        ):  # fmt: skip
            angle = q_rad[:, column]
            if is_revolute:
                x, y, z = axis
                skew = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
                step = (
                    np.eye(3)
                    + np.sin(angle)[:, None, None] * skew
                    + (1.0 - np.cos(angle))[:, None, None] * (skew @ skew)
                )
                step_t = point - step @ point
            else:
                step = np.broadcast_to(np.eye(3), (n, 3, 3))
                step_t = axis * angle[:, None]
            translation = translation + (rotation @ step_t[:, :, None])[:, :, 0]
            rotation = rotation @ step
        sole = (rotation @ chain.sole_position_in_body)[:, 2] + translation[:, 2]
        lengths[s] = -sole
    return lengths


def _with_leg_lengths(plan: SimulationPlan, result: SimulationResult) -> SimulationResult:
    """Add leg lengths and the commanded speed to the log.

    Columns leg_length_<side>[_ref] (measured and planned, [m]) and target_speed
    (the pattern's ramp, [m/s]).
    """
    legs = [make_leg_ik(plan.robot, side.value) for side in SIDES]
    log = result.log.copy()
    names = plan.references.joint_names
    for suffix, prefix in (("", "q_"), ("_ref", "q_ref_")):
        q = log[[f"{prefix}{name}" for name in names]].to_numpy(dtype=float)
        for side, lengths in zip(SIDES, leg_lengths_m(legs, q), strict=True):
            log[f"leg_length_{side.value}{suffix}"] = lengths
    pattern = plan.solution.pattern
    log["target_speed"] = np.interp(
        log["t"].to_numpy(float), pattern.time_s, pattern.target_speed_m_s
    )
    return dataclasses.replace(result, log=log)


def run_plan(plan: SimulationPlan, progress: ProgressCallback | None = None) -> SimulationResult:
    """Simulate the plan in pybullet (DIRECT mode) until its end or a fall.

    The log gains leg_length_left/right (and _ref) columns computed afterwards.
    """
    from runpattern.sim.pybullet_backend import PybulletBackend

    run = plan.run_settings
    backend = PybulletBackend(run.world(plan.solution.gravity_m_s2))
    try:
        backend.load_robot(
            robot_load_spec(
                plan.robot.description,
                plan.actuators,
                joint_names=plan.references.joint_names,
                with_rotors=run.rotor_inertia,
            )
        )
        duration = duration_s(plan)
        controller = build_plan_controller(plan)
        result = simulate(
            backend,
            controller,
            plan.references,
            duration_s=duration,
            fall_detector=FallDetector(max_tilt_rad=run.fall_tilt_rad),
            options=_options(plan, duration),
            progress=progress,
            zmp_reference=zmp_reference(plan.solution.pattern),
        )
    finally:
        backend.close()
    # What the controller measured about itself over the running at speed (eq. 24's k_arm).
    diagnostics = controller.diagnostics(target_reached_time_s(plan.solution.pattern))
    result = dataclasses.replace(result, controller_diagnostics=diagnostics)
    return _with_leg_lengths(plan, result)


def zmp_reference(pattern: Pattern) -> ZmpReference | None:
    """The pattern's planned ZMP (walking), or None for a gait planned without one."""
    if pattern.zmp_reference_in_world is None:
        return None
    return ZmpReference(pattern.time_s, pattern.zmp_reference_in_world)


def _walk_fields(plan: SimulationPlan, result: SimulationResult) -> dict[str, object]:
    """ZMP numbers of a walk, and its flight fields at 0 when it never left the ground."""
    if plan.solution.pattern.kind is not GaitKind.WALK:
        return {}
    fields: dict[str, object] = {
        key: None if np.isnan(value) else value for key, value in zmp_summary(result.log).items()
    }
    if result.summary.steps_with_flight == 0:
        # A walk with no flight has flown for 0 s, not for an undefined time.
        fields["mean_flight_time_s"] = 0.0
    return fields


def target_reached_time_s(pattern: Pattern) -> float:
    """First time the planned speed reaches its target, in [s] (in-place gaits: the first step)."""
    target = pattern.target_speed_m_s
    if target.max() > 0.0:
        return float(pattern.time_s[np.argmax(target >= target.max())])
    moving = pattern.phase != Phase.DOUBLE_SUPPORT
    return float(pattern.time_s[np.argmax(moving)]) if moving.any() else 0.0


def _flights_after(result: SimulationResult, t_s: float) -> list[float]:
    """Durations in [s] of the complete flights (both feet off, from the forces) after t_s."""
    t = result.log["t"].to_numpy(float)
    left, right = ground_contacts(result.log)
    return [float(t[e] - t[s]) for s, e in complete_runs(~(left | right)) if t[s] >= t_s]


def _steps_after(result: SimulationResult, t_s: float) -> int:
    """Touchdowns (from the forces, as the summary's steps) at or after t_s."""
    after = result.log["t"].to_numpy(float) >= t_s
    return sum(
        int(np.count_nonzero(after[rising_edges(foot)])) for foot in ground_contacts(result.log)
    )


def summary_document(plan: SimulationPlan, result: SimulationResult) -> dict[str, object]:
    """The ``summary.json`` contents: the run's numbers and what produced them."""
    description = plan.robot.description
    run, controller = plan.settings.run, plan.settings.controller
    target_s = target_reached_time_s(plan.solution.pattern)
    return {
        **result.summary.to_dict(),
        "gait": plan.solution.summary["gait"],
        "mode": controller.kind.value,
        "spec": str(plan.spec_path),
        "robot": description.name,
        "robot_description": str(description.source_path),
        "actuators": str(description.actuators_path) if description.actuators_path else None,
        "target_reached_time_s": target_s,
        "steps_after_target": _steps_after(result, target_s),
        "min_flight_time_after_target_s": min(_flights_after(result, target_s), default=0.0),
        "friction": run.friction,
        "rotor_inertia": run.rotor_inertia,
        **_rotor_fields(plan),
        **_mass_fields(plan),
        **_zmp_correction_fields(plan),
        "landing_modification": controller.landing_modification,
        "torque_limits": run.torque_limits,
        "arm_swing_gain": plan.spec.gait.arm_swing_gain,
        **result.controller_diagnostics,
        "joint_roles": joint_roles(plan.roles, plan.references.joint_names),
        **_walk_fields(plan, result),
    }


def _rotor_fields(plan: SimulationPlan) -> dict[str, object]:
    """Whether the reflected rotor inertia was simulated, and why not where it was not."""
    if not plan.run_settings.rotor_inertia:
        return {"rotor_inertia_modelled": False, "rotor_inertia_note": "switched off"}
    if plan.actuators is None:
        return {
            "rotor_inertia_modelled": False,
            "rotor_inertia_note": "asked for, but the robot description names no actuator "
            "table (gear ratios, rotor inertias): the joints carry their links only",
        }
    return {"rotor_inertia_modelled": True}


def _zmp_correction_fields(plan: SimulationPlan) -> dict[str, object]:
    """A walk's multibody-ZMP correction (absent for a run)."""
    record = plan.zmp_correction
    if record is None:
        return {}
    return {"walk_zmp_correction": dataclasses.asdict(record)}


def _mass_fields(plan: SimulationPlan) -> dict[str, object]:
    """Links without ``<inertial>`` (loaded nearly massless) and the mass pinocchio sees."""
    masses = plan.masses
    root = plan.robot.description.urdf_names.root_link
    left_out = links_left_out_of_simulation(plan.robot.description)
    links = [
        *([root] if masses.massless_root else []),
        *(name for name in masses.massless_links if name not in left_out),
    ]
    fields: dict[str, object] = {
        "robot_mass_pinocchio_kg": plan.robot.total_mass_kg,
        "massless_links": links,
        "massless_link_mass_kg": MASSLESS_LINK_MASS_KG if links else None,
    }
    if left_out:  # only a URDF at pybullet's link limit: the key is absent otherwise
        fields["links_left_out_of_simulation"] = list(left_out)
    return fields
