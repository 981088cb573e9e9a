"""From a spec to a simulated run: pattern → whole-body IK → references → pybullet.

:func:`plan_simulation` does everything that can fail on bad input (the spec,
the robot, reach and joint limits over the whole pattern) before any physics;
:func:`run_plan` then simulates; :func:`summary_document` assembles the
``summary.json`` contract. Nothing here writes files.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SpecError
from runpattern.kinematics.leg_ik import LegIK, make_leg_ik
from runpattern.kinematics.whole_body import JointTrajectory, WholeBodyKinematics
from runpattern.pattern.gaits import GaitSolution
from runpattern.pattern.trajectory import GaitKind, Pattern, Phase
from runpattern.robot.actuators import ActuatorTable, load_actuator_table
from runpattern.robot.description import SIDES, RobotDescription
from runpattern.robot.model import RobotModel
from runpattern.spec import GaitSpec, SimSpec, solve_gait

from .backend import SimSettings, SoleRectangle, robot_load_spec
from .controllers.base import Controller, JointReferences
from .controllers.paper_pd import NOTES_GAINS_BY_ROLE, PaperPDController, PDGain
from .controllers.walk_stabiliser import LegJoints, WalkStabiliser, WalkStabiliserSettings
from .falls import FallDetector
from .loop import LoopOptions, ProgressCallback, SimulationResult, simulate
from .running_controller import stabilised_running_controller
from .snapshots import CameraSettings
from .zmp import ZmpReference, zmp_summary

__all__ = [
    "GIF_FRAME_MS",
    "LEG_ROLES",
    "SimulationPlan",
    "duration_s",
    "joint_roles",
    "leg_lengths_m",
    "pd_gains",
    "plan_simulation",
    "run_plan",
    "snapshot_times_s",
    "summary_document",
    "uses_walk_stabiliser",
    "zmp_reference",
]

FloatArray = NDArray[np.float64]

#: Roles of the six leg joints in the kinematic order robot.yaml lists them.
LEG_ROLES = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
#: Gains of joints whose role matches no gain key (arms of third-party robots), eq. 23.
FALLBACK_GAIN = PDGain(1e3, 10.0)
#: Camera of the frames and GIF: a side view close enough to see the legs (Fig. 11).
RUN_CAMERA = CameraSettings(width_px=480, height_px=360, distance_m=2.4, target_height_m=0.7)
#: Length of the animated GIF at the end of the run, in [s].
GIF_SPAN_S = 2.0
#: Display time of a GIF frame in [ms]: 40 frames over 2 s play in real time.
GIF_FRAME_MS = 50
#: Side tokens stripped from a joint name to make its role (l_elbow → elbow).
_SIDE_TOKEN = re.compile(r"(^(l|r|left|right)_)|(_(left|right)(?=_|$))", re.IGNORECASE)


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
    """

    spec: GaitSpec
    spec_path: Path
    robot: RobotModel
    actuators: ActuatorTable | None
    solution: GaitSolution
    trajectory: JointTrajectory
    references: JointReferences

    @property
    def sim(self) -> SimSpec:
        """The spec's ``sim:`` section."""
        return self.spec.sim


def joint_roles(
    description: RobotDescription, joint_names: Sequence[str]
) -> dict[str, dict[str, str]]:
    """Role and side of every actuated joint, for the report (crotch = hip_pitch, ...).

    Leg joints take the canonical role of their place in the kinematic order;
    any other joint is named by itself without its side token.
    """
    roles: dict[str, dict[str, str]] = {}
    for leg in description.legs:
        for joint, role in zip(leg.joint_names, LEG_ROLES, strict=True):
            roles[joint] = {"role": role, "side": leg.side}
    for joint in joint_names:
        if joint not in roles:
            side = _side_of(joint)
            roles[joint] = {"role": _SIDE_TOKEN.sub("", joint).strip("_") or joint, "side": side}
    return {joint: roles[joint] for joint in joint_names}


def _side_of(joint: str) -> str:
    lowered = joint.lower()
    if lowered.startswith(("l_", "left_")) or "_left" in lowered:
        return "left"
    if lowered.startswith(("r_", "right_")) or "_right" in lowered:
        return "right"
    return "center"


def pd_gains(
    roles: Mapping[str, Mapping[str, str]], overrides: Mapping[str, PDGain]
) -> dict[str, PDGain]:
    """Per-joint PD gains: the notes' gains by role, overridden by the spec's.

    A joint takes the gain whose key equals its role, else the longest key its
    role contains (``ankle`` for ``ankle_pitch``), else FALLBACK_GAIN.
    """
    table = {**NOTES_GAINS_BY_ROLE, **overrides}
    keys = sorted(table, key=len, reverse=True)
    gains = {}
    for joint, info in roles.items():
        role = info["role"]
        key = role if role in table else next((k for k in keys if k in role), None)
        gains[joint] = table[key] if key is not None else FALLBACK_GAIN
    return gains


def plan_simulation(
    spec: GaitSpec,
    spec_path: Path,
    robot_path: Path | None,
    progress: ProgressCallback | None = None,
) -> SimulationPlan:
    """Solve the gait and its joint references; check reach and limits.

    Raises:
        SpecError: The spec names no robot, or fails a cross-field check.
        RobotDescriptionError: The robot description is wrong.
        ReachError: The pattern asks a limb for an unreachable pose.
    """
    if robot_path is None:
        raise SpecError("robot", None, "simulate needs a robot: add robot: path/to/robot.yaml")
    robot = RobotModel.load(robot_path)
    description = robot.description
    actuators = None
    if description.actuators_path is not None:
        actuators = load_actuator_table(description.actuators_path, robot.joint_names)
    if spec.sim.torque_limits and actuators is None:
        raise SpecError("sim.torque_limits", True, "the robot description names no actuators")
    solution = solve_gait(spec, height_offset_m=description.pendulum.height_offset_m)
    trajectory = WholeBodyKinematics(robot).solve(solution.pattern, progress=progress)
    references = JointReferences.from_trajectory(trajectory, solution.pattern.phase)
    return SimulationPlan(spec, spec_path, robot, actuators, solution, trajectory, references)


def _controller(plan: SimulationPlan, sole: SoleRectangle | None = None) -> Controller:
    """The spec's controller: the paper's PD, or the walking stabiliser around it.

    The stabiliser runs for ``controller: stabilised`` on a walk and needs ``sole``.
    """
    if plan.sim.controller == "stabilised" and plan.solution.pattern.kind is GaitKind.RUN:
        roles = joint_roles(plan.robot.description, plan.references.joint_names)
        by_name = {joint: info["role"] for joint, info in roles.items()}
        return stabilised_running_controller(
            plan.robot,
            plan.solution.running,
            plan.sim,
            joint_roles=by_name,
            pattern=plan.solution.pattern,
        )
    roles = joint_roles(plan.robot.description, plan.references.joint_names)
    overrides = {role: PDGain(g.kp, g.kv) for role, g in plan.sim.gains.items()}
    legs = None
    if plan.sim.landing_modification and plan.solution.pattern.kind is GaitKind.RUN:
        legs = [make_leg_ik(plan.robot, side) for side in SIDES]
    paper_pd = PaperPDController(
        pd_gains(roles, overrides), landing_legs=legs, gravity_m_s2=plan.solution.gravity_m_s2
    )
    if not uses_walk_stabiliser(plan):
        return paper_pd
    if sole is None:
        raise SpecError(
            "sim.controller", plan.sim.controller, "the walking stabiliser needs the sole"
        )
    return WalkStabiliser(
        paper_pd, _stabilised_legs(plan.robot.description), sole, _walk_settings(plan.sim)
    )


def uses_walk_stabiliser(plan: SimulationPlan) -> bool:
    """Whether the plan runs the walking stabiliser: ``controller: stabilised`` on a walk."""
    return plan.sim.controller == "stabilised" and plan.solution.pattern.kind is GaitKind.WALK


def _stabilised_legs(description: RobotDescription) -> list[LegJoints]:
    """The (left, right) legs' hip roll, hip pitch, ankle pitch and ankle roll joints."""
    legs = []
    for leg in description.legs:
        role = dict(zip(LEG_ROLES, leg.joint_names, strict=True))
        legs.append(
            LegJoints(role["hip_roll"], role["hip_pitch"], role["ankle_pitch"], role["ankle_roll"])
        )
    return legs


def _walk_settings(sim: SimSpec) -> WalkStabiliserSettings:
    return WalkStabiliserSettings(
        cop_margin_m=sim.walk_cop_margin,
        attitude_kp_Nm_rad=sim.walk_attitude_kp,
        attitude_kv_Nms_rad=sim.walk_attitude_kv,
        stance_ankle_kv_Nms_rad=sim.walk_ankle_kv,
    )


def snapshot_times_s(
    sim: SimSpec, duration_s: float
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(PNG frame times spread over the run, GIF frame times over its last GIF_SPAN_S), [s].

    Times are rounded to the step, so a snapshot is matched to its set exactly.
    """
    frames = [duration_s * (i + 1) / (sim.snapshots + 1) for i in range(sim.snapshots)]
    gif_start = max(0.0, duration_s - GIF_SPAN_S)
    gif: list[float] = (
        list(np.linspace(gif_start, duration_s - sim.dt, sim.gif_frames)) if sim.gif_frames else []
    )
    on_grid = [tuple(round(t / sim.dt) * sim.dt for t in times) for times in (frames, gif)]
    return on_grid[0], on_grid[1]


def _options(plan: SimulationPlan, duration_s: float) -> LoopOptions:
    sim = plan.sim
    frames, gif = snapshot_times_s(sim, duration_s)
    return LoopOptions(
        record_every=max(1, round(1.0 / (sim.log_rate * sim.dt))),
        snapshot_times_s=tuple(sorted({*frames, *gif})),
        camera=RUN_CAMERA,
        torque_limits_Nm=_torque_limits(plan) if sim.torque_limits else None,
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
    """Simulated time in [s]: the spec's, else the references' length."""
    return plan.sim.duration if plan.sim.duration is not None else plan.references.duration_s


def leg_lengths_m(legs: Sequence[LegIK], q_rad: FloatArray) -> FloatArray:
    """Vertical body-to-sole distance of each leg, −z of the sole in the body frame, (2, N) [m].

    The paper's leg length l (eq. 1, Figures 5 and 8) for a body that stays upright.

    Args:
        legs: Leg IK (their chains give the FK), left then right.
        q_rad: Joint angles (N, n_joints) in the robot's joint order.
    """
    lengths = np.zeros((len(legs), q_rad.shape[0]))
    for s, leg in enumerate(legs):
        columns = list(leg.chain.joint_indices)
        for k in range(q_rad.shape[0]):
            lengths[s, k] = -leg.chain.sole_pose_in_body(q_rad[k, columns])[0][2]
    return lengths


def _with_leg_lengths(plan: SimulationPlan, result: SimulationResult) -> SimulationResult:
    """Add leg lengths and the commanded speed to the log.

    Columns leg_length_<side>[_ref] (measured and planned, [m]) and target_speed
    (the pattern's ramp, [m/s]).
    """
    legs = [make_leg_ik(plan.robot, side) for side in SIDES]
    log = result.log.copy()
    names = plan.references.joint_names
    for suffix, prefix in (("", "q_"), ("_ref", "q_ref_")):
        q = log[[f"{prefix}{name}" for name in names]].to_numpy(dtype=float)
        for side, lengths in zip(SIDES, leg_lengths_m(legs, q), strict=True):
            log[f"leg_length_{side}{suffix}"] = lengths
    pattern = plan.solution.pattern
    log["target_speed"] = np.interp(
        log["t"].to_numpy(float), pattern.time_s, pattern.target_speed_m_s
    )
    return dataclasses.replace(result, log=log)


def run_plan(plan: SimulationPlan, progress: ProgressCallback | None = None) -> SimulationResult:
    """Simulate the plan in pybullet (DIRECT mode) until its end or a fall.

    The log gains leg_length_left/right (and _ref) columns computed afterwards.
    """
    from .pybullet_backend import PybulletBackend

    sim = plan.sim
    settings = SimSettings(
        dt_s=sim.dt,
        lateral_friction=sim.friction,
        solver_iterations=sim.solver_iterations,
        gravity_m_s2=plan.solution.gravity_m_s2,
    )
    backend = PybulletBackend(settings)
    try:
        backend.load_robot(
            robot_load_spec(
                plan.robot.description,
                plan.actuators,
                joint_names=plan.references.joint_names,
                with_rotors=sim.rotor_inertia,
            )
        )
        duration = duration_s(plan)
        result = simulate(
            backend,
            _controller(plan, backend.sole_rectangle() if uses_walk_stabiliser(plan) else None),
            plan.references,
            duration_s=duration,
            fall_detector=FallDetector(max_tilt_rad=sim.fall_tilt),
            options=_options(plan, duration),
            progress=progress,
            zmp_reference=zmp_reference(plan.solution.pattern),
        )
    finally:
        backend.close()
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
    """Durations in [s] of the complete measured flights (both feet off) after t_s."""
    log = result.log
    t = log["t"].to_numpy(float)
    airborne = ~(log["contact_left"].to_numpy(bool) | log["contact_right"].to_numpy(bool))
    change = np.diff(airborne.astype(int))
    starts, ends = np.flatnonzero(change == 1) + 1, np.flatnonzero(change == -1) + 1
    ends = ends[ends > starts[0]] if starts.size else ends
    return [float(t[e] - t[s]) for s, e in zip(starts, ends, strict=False) if t[s] >= t_s]


def _steps_after(result: SimulationResult, t_s: float) -> int:
    log = result.log
    after = log["t"].to_numpy(float) >= t_s
    steps = 0
    for side in ("left", "right"):
        contact = log[f"contact_{side}"].to_numpy(bool)
        rises = np.flatnonzero(contact[1:] & ~contact[:-1]) + 1
        steps += int(np.count_nonzero(after[rises]))
    return steps


def summary_document(plan: SimulationPlan, result: SimulationResult) -> dict[str, object]:
    """The ``summary.json`` contents: the run's numbers and what produced them."""
    description = plan.robot.description
    target_s = target_reached_time_s(plan.solution.pattern)
    return {
        **result.summary.to_dict(),
        "gait": plan.solution.summary["gait"],
        "mode": plan.sim.controller,
        "spec": str(plan.spec_path),
        "robot": description.name,
        "robot_description": str(description.source_path),
        "actuators": str(description.actuators_path) if description.actuators_path else None,
        "target_reached_time_s": target_s,
        "steps_after_target": _steps_after(result, target_s),
        "min_flight_time_after_target_s": min(_flights_after(result, target_s), default=0.0),
        "friction": plan.sim.friction,
        "rotor_inertia": plan.sim.rotor_inertia,
        "landing_modification": plan.sim.landing_modification,
        "torque_limits": plan.sim.torque_limits,
        "arm_swing_gain": plan.spec.gait.arm_swing_gain,
        "joint_roles": joint_roles(description, plan.references.joint_names),
        **_walk_fields(plan, result),
    }
