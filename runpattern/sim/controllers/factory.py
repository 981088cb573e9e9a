"""The one place a controller is assembled: settings and a planned gait in, a controller out.

=============================  ===========================================
``ControllerKind`` on a gait   controller
=============================  ===========================================
``PAPER_PD`` on a run          eq. 23 (+ the landing modification, Fig. 9)
``PAPER_PD`` on a walk         eq. 23
``STABILISED`` on a run        :class:`~.running.StabilisedController`
``STABILISED`` on a walk       :class:`~.walking.WalkStabiliser` around eq. 23
=============================  ===========================================

Everything robot-specific comes from the robot layer, for the robot at hand:
the joints' roles from the kinematics (:func:`runpattern.robot.roles.find_joint_roles`),
the joint PD gains derived from each joint's inertia or given in ``robot.yaml``
(:func:`runpattern.robot.gains.derive_gains`) under the spec's ``sim.gains``
(:func:`~.gains.resolve_gains`, checked for discrete stability at the step),
the stabilised run's height and attitude gains
(:func:`runpattern.robot.gains.derive_balance_gains`) and the sole rectangle of
both stabilisers (:func:`runpattern.robot.sole.sole_rectangles`). A new
controller plugs in here: a ``ControllerKind`` member and a branch of
:func:`build_controller`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from runpattern.errors import RobotDescriptionError, SimulationError
from runpattern.kinematics.leg_ik import make_leg_ik
from runpattern.pattern.running import RunningSolution
from runpattern.pattern.trajectory import GaitKind, Pattern
from runpattern.robot.gains import (
    GainTable,
    check_gain_stability,
    derive_balance_gains,
    derive_gains,
    nominal_stance_configuration,
)
from runpattern.robot.model import BASE_NV, RobotModel
from runpattern.robot.roles import RoleTable
from runpattern.robot.sole import SoleRectangle as RobotSole
from runpattern.robot.sole import sole_rectangles
from runpattern.side import SIDES

from ..backend import SoleRectangle
from ..joint_roles import role_of_each_joint
from ..settings import ControllerKind, ControllerSettings
from .base import Controller
from .gains import PDGain, gains_of_table, resolve_gains
from .paper import PaperPDController
from .running import StabilisedController, StabilisedGains, StabilisedOptions
from .walking import LegJoints, StanceBody, WalkStabiliser
from .walking.load_sharing import (
    FootLift,
    LoadSharePlan,
    LoadSharing,
    planned_left_share,
)

__all__ = [
    "ControllerInputs",
    "ankle_sole_rectangles",
    "build_controller",
    "controller_gains",
    "knee_lever_m_rad",
    "load_sharing",
    "overridden_joints",
    "robot_gain_table",
    "sole_lift_rad_m",
    "stabilised_gains",
    "stabilised_options_for_sole",
    "uses_walk_stabiliser",
    "walk_stance_body",
]


@dataclass(frozen=True)
class ControllerInputs:
    """What a controller is built on, besides its settings.

    Attributes:
        robot: The loaded robot model.
        roles: Its joint roles (:func:`runpattern.robot.roles.find_joint_roles`).
        pattern: The planned gait (every controller's required input).
        joint_names: The simulated joints, in the references' joint order.
        dt_s: The simulation step in [s] (the gains are checked at it).
        with_rotors: The simulator models the reflected rotor inertia (the joints'
            inertia, for the derived gains and their check, includes it).
        gravity_m_s2: g of the pattern in [m/s²].
        running: The running solution (pendulum and placement laws) of a run, else None.
    """

    robot: RobotModel
    roles: RoleTable
    pattern: Pattern
    joint_names: tuple[str, ...]
    dt_s: float
    with_rotors: bool
    gravity_m_s2: float
    running: RunningSolution | None = None


def uses_walk_stabiliser(kind: ControllerKind, gait: GaitKind) -> bool:
    """Whether this controller on this gait is the walking stabiliser (it needs the sole)."""
    return kind is ControllerKind.STABILISED and gait is GaitKind.WALK


def _stabilised_run(settings: ControllerSettings, gait: GaitKind) -> bool:
    return settings.kind is ControllerKind.STABILISED and gait is GaitKind.RUN


def robot_gain_table(settings: ControllerSettings, inputs: ControllerInputs) -> GainTable:
    """The robot's own gains for the selected controller (derived, ``robot.yaml`` over them).

    Raises:
        RobotDescriptionError: A gain of ``robot.yaml`` is unstable at the step.
    """
    return derive_gains(
        inputs.robot,
        inputs.roles,
        inputs.dt_s,
        stabilised_run=_stabilised_run(settings, inputs.pattern.kind),
        with_rotors=inputs.with_rotors,
    )


def controller_gains(settings: ControllerSettings, inputs: ControllerInputs) -> dict[str, PDGain]:
    """Per-joint PD gains of the controller the settings select, checked at the step.

    The robot's gains (:func:`robot_gain_table`) under the settings' overrides
    (``sim.gains``, keyed by role or joint name), in the simulated joints' order.

    Raises:
        SimulationError: An override key names no joint and no role, or a gain
            diverges at the step on its joint's inertia (joint and numbers named).
        RobotDescriptionError: A gain of ``robot.yaml`` is unstable at the step.
    """
    table = robot_gain_table(settings, inputs)
    roles = role_of_each_joint(inputs.roles, inputs.joint_names)
    robot_gains = gains_of_table(table)
    gains = resolve_gains(roles, robot_gains, settings.gains)
    user = overridden_joints(roles, settings.gains or {})
    chosen = {
        name: (gain.kp_Nm_rad, gain.kv_Nms_rad, "sim.gains")
        for name, gain in gains.items()
        if name in user
    }
    try:
        # The same check robot check reports: each joint alone and all together.
        check_gain_stability(
            inputs.robot, inputs.roles, table, chosen, with_rotors=inputs.with_rotors
        )
    except RobotDescriptionError as error:
        raise SimulationError(str(error)) from None
    return gains


def stabilised_gains(inputs: ControllerInputs) -> StabilisedGains:
    """Height and attitude gains of the stabilised run for this robot (derived or robot.yaml)."""
    balance = derive_balance_gains(inputs.robot, inputs.roles)
    return StabilisedGains(
        height_kp_N_m=balance.height_kp_N_m,
        height_kv_Ns_m=balance.height_kv_Ns_m,
        attitude_kp_Nm_rad=balance.attitude_kp_Nm_rad,
        attitude_kv_Nms_rad=balance.attitude_kv_Nms_rad,
    )


def stabilised_options_for_sole(
    options: StabilisedOptions, soles: Sequence[RobotSole]
) -> StabilisedOptions:
    """The options with the sole half sizes of the robot's feet.

    The stance wrench is clipped to a rectangle centred on the sole frame, so
    each half size is the smaller distance from the sole frame to the edges of
    both feet (the centre of pressure then stays on the real sole).
    """
    half_length = min(min(s.x_max_m, -s.x_min_m) for s in soles)
    half_width = min(min(s.y_max_m, -s.y_min_m) for s in soles)
    if half_length <= 0.0 or half_width <= 0.0:
        raise SimulationError(
            f"sole frame {soles[0].frame_name!r} lies outside its foot's support "
            f"rectangle (half sizes {half_length:.4g} m, {half_width:.4g} m)"
        )
    return dataclasses.replace(
        options, sole_half_length_m=half_length, sole_half_width_m=half_width
    )


def ankle_sole_rectangles(
    inputs: ControllerInputs, soles: Sequence[RobotSole]
) -> tuple[SoleRectangle, ...]:
    """The walking stabiliser's soles: each foot's support rectangle about its own ankle.

    Each rectangle is the foot's sole extent relative to its leg's last joint (the
    ankle), in the sole frame's axes at the zero pose (x forward, y left): an ankle
    off the sole's centre gives an off-centre rectangle, so the CoP bound keeps the
    foot's whole sole, not the smaller side mirrored.

    Raises:
        SimulationError: An ankle outside its sole's support rectangle.
    """
    robot = inputs.robot
    q = robot.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), robot.neutral_joint_angles_rad())
    rectangles = []
    for leg, sole in zip(robot.description.legs, soles, strict=True):
        pose = robot.frame_pose(q, leg.sole.name)
        ankle = robot.joint_axis(q, leg.joint_names[-1]).origin_in_world
        offset = pose.rotation_in_world.T @ (pose.position_in_world - ankle)
        x_min_m, x_max_m = sole.x_min_m + float(offset[0]), sole.x_max_m + float(offset[0])
        y_min_m, y_max_m = sole.y_min_m + float(offset[1]), sole.y_max_m + float(offset[1])
        if not (x_min_m < 0.0 < x_max_m and y_min_m < 0.0 < y_max_m):
            raise SimulationError(
                f"the {leg.side} ankle lies outside its sole's support rectangle "
                f"(x {x_min_m:.4f} … {x_max_m:.4f} m, y {y_min_m:.4f} … {y_max_m:.4f} m)"
            )
        rectangles.append(
            SoleRectangle(
                center_x_m=float(offset[0]) + sole.centre_in_sole_m[0],
                center_y_m=0.5 * (y_min_m + y_max_m),
                half_length_m=sole.half_length_m,
                half_width_m=0.5 * (y_max_m - y_min_m),
            )
        )
    return tuple(rectangles)


def overridden_joints(
    joint_roles: Mapping[str, str], overrides: Mapping[str, PDGain]
) -> frozenset[str]:
    """The joints whose gains ``sim.gains`` decides in :func:`~.gains.resolve_gains`.

    A joint named by an override, or whose role contains an override's role key.
    """
    role_keys = [key for key in overrides if key not in joint_roles]
    return frozenset(
        name
        for name, role in joint_roles.items()
        if name in overrides or any(key in role.lower() for key in role_keys)
    )


def build_controller(settings: ControllerSettings, inputs: ControllerInputs) -> Controller:
    """The controller of the settings for the inputs' gait (see the module's table).

    Raises:
        SimulationError: A stabilised run without its running solution, a gain
            override that names no joint and no role, or an unstable gain.
        RobotDescriptionError: The robot's gains, roles or soles cannot be found.
    """
    gait = inputs.pattern.kind
    gains = controller_gains(settings, inputs)
    if _stabilised_run(settings, gait):
        if inputs.running is None:
            raise SimulationError("the stabilised running controller needs the running solution")
        options = stabilised_options_for_sole(settings.stabilised, sole_rectangles(inputs.robot))
        return StabilisedController(
            inputs.robot,
            inputs.running,
            inputs.pattern,
            gains,
            options,
            stabilised_gains(inputs),
            fixed_gain_joints=overridden_joints(
                role_of_each_joint(inputs.roles, inputs.joint_names), settings.gains
            ),
        )
    legs = None
    if settings.landing_modification and gait is GaitKind.RUN:
        legs = [make_leg_ik(inputs.robot, side.value) for side in SIDES]
    paper_pd = PaperPDController(gains, landing_legs=legs, gravity_m_s2=inputs.gravity_m_s2)
    if not uses_walk_stabiliser(settings.kind, gait):
        return paper_pd
    soles = ankle_sole_rectangles(inputs, sole_rectangles(inputs.robot))
    stance_legs = _stabilised_legs(inputs)
    body = walk_stance_body(inputs, stance_legs[0], gains)
    sharing = None
    if settings.walk.load_sharing_speed_m_s > 0.0:
        sharing = load_sharing(inputs, gains, body, settings.walk.load_sharing_speed_m_s)
    return WalkStabiliser(paper_pd, stance_legs, soles, body, settings.walk, sharing)


def load_sharing(
    inputs: ControllerInputs,
    gains: Mapping[str, PDGain],
    body: StanceBody,
    speed_m_s: float,
) -> LoadSharing | None:
    """The double support's load sharing (:mod:`.walking.load_sharing`) for the inputs' walk.

    The planned share comes from the pattern's ZMP between its feet in double
    support and is the stance foot's whole in single support, each leg's
    lift from :func:`sole_lift_rad_m` and its PD stiffness, the leg's stiffness
    along its length from the knee (k_p / r², ``body``; 0 without a knee lever).
    None for a pattern that plans no ZMP: it gives no share to follow.
    """
    pattern = inputs.pattern
    if pattern.zmp_reference_in_world is None:
        return None
    share = planned_left_share(
        pattern.left_foot_position_in_world[:, :2],
        pattern.right_foot_position_in_world[:, :2],
        pattern.zmp_reference_in_world[:, :2],
        pattern.contact_left,
        pattern.contact_right,
    )
    plan = LoadSharePlan(float(pattern.time_s[0]), pattern.dt_s, share)
    lifts = []
    for leg in inputs.robot.description.legs:
        rates = sole_lift_rad_m(inputs.robot, inputs.roles, leg.side)
        names = tuple(rates)
        lifts.append(FootLift(names, tuple(gains[n].kp_Nm_rad * rates[n] for n in names)))
    lever = body.knee_lever_m_rad
    stiffness_N_m = body.knee_kp_Nm_rad / lever**2 if lever != 0.0 else 0.0
    return LoadSharing(plan, lifts, body.weight_N, stiffness_N_m, speed_m_s)


def sole_lift_rad_m(robot: RobotModel, roles: RoleTable, side: str) -> dict[str, float]:
    """The leg joints' rates ∂θ/∂z in [rad/m] that raise the ``side`` sole straight up.

    At the nominal stance (:func:`~runpattern.robot.gains.nominal_stance_configuration`),
    the trunk fixed: the leg's 6 × n Jacobian of the sole (linear and angular rows,
    world axes) solved, in the least-squares sense, for a unit vertical velocity
    with no rotation.
    """
    description = next(leg for leg in robot.description.legs if leg.side == side)
    q = nominal_stance_configuration(robot, roles)
    jacobian = robot.frame_jacobian(q, description.sole.name)
    columns = [BASE_NV + robot.joint_index(name) for name in description.joint_names]
    lift = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    rates, *_ = np.linalg.lstsq(jacobian[:, columns], lift, rcond=None)
    return {name: float(rate) for name, rate in zip(description.joint_names, rates, strict=True)}


def walk_stance_body(
    inputs: ControllerInputs, leg: LegJoints, gains: Mapping[str, PDGain]
) -> StanceBody:
    """What a loaded leg carries: the mass, its CoM over the ankle, ankle and knee gains.

    The knee's lever on the leg length is :func:`knee_lever_m_rad`.

    The CoM height above the ankle is the whole-body CoM height the IK tracks (the
    pattern's mean mass height plus ``pendulum.height_offset_m``) less the ankle
    joint's height above the sole frame at the zero pose (the sole flat on the ground).
    """
    robot = inputs.robot
    q = robot.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), robot.neutral_joint_angles_rad())
    description = robot.description.legs[0]
    ankle = robot.joint_axis(q, description.joint_names[-1]).origin_in_world
    sole = robot.frame_pose(q, description.sole.name).position_in_world
    com_height_m = float(
        np.mean(inputs.pattern.mass_position_in_world[:, 2])
        + robot.description.pendulum.height_offset_m
    )
    return StanceBody(
        mass_kg=robot.total_mass_kg,
        gravity_m_s2=inputs.gravity_m_s2,
        com_height_above_ankle_m=com_height_m - float(ankle[2] - sole[2]),
        ankle_kp_Nm_rad=(gains[leg.ankle_pitch].kp_Nm_rad, gains[leg.ankle_roll].kp_Nm_rad),
        knee_lever_m_rad=knee_lever_m_rad(inputs.robot, inputs.roles, leg),
        knee_kp_Nm_rad=gains[leg.knee].kp_Nm_rad if leg.knee is not None else 0.0,
    )


KNEE_LEVER_STEP_RAD = 1e-4
"""Knee angle step in [rad] of the central difference ∂l/∂θ_knee."""


def knee_lever_m_rad(robot: RobotModel, roles: RoleTable, leg: LegJoints) -> float:
    """The knee's lever r = ∂l/∂θ_knee in [m/rad] on the leg length l at the nominal stance.

    l is the distance from the hip pitch joint to the ankle pitch joint, r its central
    difference over ±``KNEE_LEVER_STEP_RAD`` of the knee.
    """
    if leg.knee is None:
        return 0.0
    q = nominal_stance_configuration(robot, roles)
    column = 7 + robot.joint_index(leg.knee)
    lengths = []
    for step in (-KNEE_LEVER_STEP_RAD, KNEE_LEVER_STEP_RAD):
        moved = q.copy()
        moved[column] += step
        hip = robot.joint_axis(moved, leg.hip_pitch).origin_in_world
        ankle = robot.joint_axis(moved, leg.ankle_pitch).origin_in_world
        lengths.append(float(np.linalg.norm(hip - ankle)))
    return (lengths[1] - lengths[0]) / (2.0 * KNEE_LEVER_STEP_RAD)


def _stabilised_legs(inputs: ControllerInputs) -> list[LegJoints]:
    """The (left, right) legs' hip roll, hip pitch, ankle pitch, ankle roll and knee joints.

    Each joint's axis sign is that of its axis along the body's x (roll) or y (pitch)
    in the role table (the zero pose): −1 where it turns about −x or −y.
    """
    roles = inputs.roles
    legs = []
    for leg in inputs.robot.description.legs:
        hip_roll, hip_pitch, ankle_pitch, ankle_roll = (
            roles.joint_of(leg.side, role) for role in _STABILISED_ROLES
        )
        signs = [
            1.0 if roles[name].axis_in_body[axis] >= 0.0 else -1.0
            for name, axis in zip(
                (hip_roll, hip_pitch, ankle_pitch, ankle_roll), _STABILISED_ROLE_AXES, strict=True
            )
        ]
        legs.append(
            LegJoints(
                hip_roll,
                hip_pitch,
                ankle_pitch,
                ankle_roll,
                knee=roles.joint_of(leg.side, "knee"),
                axis_signs=(signs[0], signs[1], signs[2], signs[3]),
            )
        )
    return legs


#: The roles of :class:`LegJoints`' first four joints, in its order.
_STABILISED_ROLES = ("hip_roll", "hip_pitch", "ankle_pitch", "ankle_roll")
#: The body axis (0: x, 1: y) each of those roles turns about.
_STABILISED_ROLE_AXES = (0, 1, 1, 0)
