"""``runpattern robot check``: what runpattern makes of a robot, before any work.

:func:`check_robot` loads a description and gathers, without simulating: the
mass (pinocchio) and the per-link mass comparison with pybullet
(:mod:`.masses`), the height (collision geometry, zero pose), each leg's chain
with the roles found (:mod:`.roles`), the sole rectangles (:mod:`.sole`), the
leg IK chosen (closed form or numeric,
:func:`runpattern.kinematics.leg_ik.make_leg_ik`), the reachable range of l0
with the knee bend and CoM offset at a few lengths and at the description's own
stance (:mod:`.stance`), and the derived PD gains (:mod:`.gains`).
:func:`render_robot_report` turns it into text.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from runpattern.errors import RobotDescriptionError

from .description import RobotDescription, load_robot_description
from .gains import GainTable, derive_gains
from .masses import MassCheck, check_link_masses
from .model import RobotModel, import_pinocchio
from .roles import JointRole, RoleTable, find_joint_roles
from .sole import SoleRectangle, collision_geometry_model, shape_points, sole_rectangles
from .stance import LegGeometry, StanceAtLength, leg_geometry, stance_at

__all__ = [
    "DEFAULT_CHECK_DT_S",
    "LENGTH_FRACTIONS",
    "LegReport",
    "RobotReport",
    "check_robot",
    "render_robot_report",
    "robot_height_m",
]

#: Simulation step at which ``robot check`` verifies the gains, in [s].
DEFAULT_CHECK_DT_S = 1e-3
#: Leg lengths shown, as fractions of the longest reachable l (dimensionless).
LENGTH_FRACTIONS = (0.65, 0.7, 0.75, 0.8, 0.85, 0.9)

_IK_NAMES = {"AnalyticLegIK": "closed form", "NumericLegIK": "numeric"}


@dataclass(frozen=True)
class LegReport:
    """One leg as runpattern sees it.

    Attributes:
        side: ``left`` or ``right``.
        joints: Its joints with their roles, hip to ankle.
        ik_solver: ``closed form`` or ``numeric``.
        sole: Its support rectangle.
        geometry: Where l is measured and its reachable range.
    """

    side: str
    joints: tuple[JointRole, ...]
    ik_solver: str
    sole: SoleRectangle
    geometry: LegGeometry


@dataclass(frozen=True)
class RobotReport:
    """Everything ``robot check`` reports.

    Attributes:
        name: Robot name.
        source_path: The robot.yaml.
        urdf_path: Its URDF.
        mass_kg: Total mass as pinocchio sees it, in [kg].
        height_m: Lowest to highest collision point in the zero pose, in [m].
        masses: Per-link mass comparison with pybullet.
        legs: Left and right leg.
        roles: Every joint's role.
        stances: Nominal stance at several l0 in the reachable range.
        configured_stance: The stance at the l0 that the description's own
            ``stance.knee_bend_rad`` gives, or None if it gives none.
        configured_knee_bend_rad: ``stance.knee_bend_rad``, in [rad].
        configured_height_offset_m: ``pendulum.height_offset_m``, in [m].
        gains: Derived PD gains, checked at :attr:`GainTable.dt_s`.
    """

    name: str
    source_path: Path
    urdf_path: Path
    mass_kg: float
    height_m: float
    masses: MassCheck
    legs: tuple[LegReport, LegReport]
    roles: RoleTable
    stances: tuple[StanceAtLength, ...]
    configured_stance: StanceAtLength | None
    configured_knee_bend_rad: float
    configured_height_offset_m: float
    gains: GainTable


def robot_height_m(robot: RobotModel) -> float:
    """Lowest to highest collision point in the zero pose (base upright), in [m]."""
    pin = import_pinocchio()
    geometry = collision_geometry_model(robot)
    data = robot.model.createData()
    q = robot.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), robot.neutral_joint_angles_rad())
    pin.forwardKinematics(robot.model, data, q)
    heights = []
    for obj in geometry.geometryObjects:
        pose = data.oMi[int(obj.parentJoint)] * obj.placement
        points = shape_points(obj.geometry) @ np.asarray(pose.rotation).T
        heights.append(points[:, 2] + float(pose.translation[2]))
    if not heights:
        return 0.0
    z = np.concatenate(heights)
    return float(z.max() - z.min())


def _ik_solver_name(robot: RobotModel, side: str) -> str:
    from runpattern.kinematics.leg_ik import make_leg_ik

    kind = type(make_leg_ik(robot, side)).__name__
    return _IK_NAMES.get(kind, kind)


def _length_at_knee(robot: RobotModel, geometry: LegGeometry, knee_rad: float) -> float:
    angles = robot.neutral_joint_angles_rad()
    angles[robot.joint_index(geometry.knee_joint)] = knee_rad
    q = robot.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), angles)
    hip = robot.joint_axis(q, geometry.hip_pitch_joint).origin_in_world
    ankle = robot.joint_axis(q, geometry.ankle_pitch_joint).origin_in_world
    return float(np.hypot(hip[0] - ankle[0], hip[2] - ankle[2]))


def check_robot(
    description: RobotDescription | Path | str, dt_s: float = DEFAULT_CHECK_DT_S
) -> RobotReport:
    """Load a robot and report what runpattern makes of it (module docstring).

    Args:
        description: A checked description, or the path of its robot.yaml.
        dt_s: Simulation step at which to check the gains, in [s].

    Returns:
        The report.

    Raises:
        RobotDescriptionError: The description, URDF, roles or gains are refused
            (the message names the key or joint and the value).
    """
    if not isinstance(description, RobotDescription):
        description = load_robot_description(description)
    masses = check_link_masses(description.urdf_path, description.source_path)
    robot = RobotModel(description)
    roles = find_joint_roles(robot)
    soles = sole_rectangles(robot)
    legs = []
    for leg, sole in zip(description.legs, soles, strict=True):
        legs.append(
            LegReport(
                side=leg.side,
                joints=tuple(roles[name] for name in leg.joint_names),
                ik_solver=_ik_solver_name(robot, leg.side),
                sole=sole,
                geometry=leg_geometry(robot, roles, leg.side),
            )
        )
    longest = min(leg.geometry.leg_length_max_m for leg in legs)
    shortest = max(leg.geometry.leg_length_min_m for leg in legs)
    stances = []
    for fraction in LENGTH_FRACTIONS:
        length = fraction * longest
        if length >= shortest:
            try:
                stances.append(stance_at(robot, roles, length))
            except RobotDescriptionError:
                continue  # a length the IK cannot stand at is left out of the table
    configured_length = _length_at_knee(robot, legs[0].geometry, description.stance.knee_bend_rad)
    try:
        configured = stance_at(robot, roles, configured_length)
    except RobotDescriptionError:
        configured = None
    return RobotReport(
        name=description.name,
        source_path=description.source_path,
        urdf_path=description.urdf_path,
        mass_kg=robot.total_mass_kg,
        height_m=robot_height_m(robot),
        masses=masses,
        legs=(legs[0], legs[1]),
        roles=roles,
        stances=tuple(stances),
        configured_stance=configured,
        configured_knee_bend_rad=description.stance.knee_bend_rad,
        configured_height_offset_m=description.pendulum.height_offset_m,
        gains=derive_gains(robot, roles, dt_s),
    )


def render_robot_report(report: RobotReport) -> str:
    """The report as plain text, units in the headings.

    Args:
        report: From :func:`check_robot`.

    Returns:
        The text, ending with a newline.
    """
    lines = [
        f"robot {report.name}  ({report.source_path})",
        f"urdf: {report.urdf_path}",
        f"mass: {report.mass_kg:.3f} kg (pinocchio); pybullet would load "
        f"{report.masses.pybullet_default_mass_kg:.3f} kg",
        f"height: {report.height_m:.3f} m (collision geometry, zero pose)",
    ]
    lines += [f"warning: {finding}" for finding in report.masses.findings]
    for leg in report.legs:
        lines.append("")
        lines.append(f"{leg.side} leg: IK {leg.ik_solver}")
        for joint in leg.joints:
            axis = ", ".join(f"{c:+.3f}" for c in joint.axis_in_body)
            lines.append(
                f"  {joint.joint_name:24s} {joint.role:12s} axis ({axis})  [{joint.source}]"
            )
        s = leg.sole
        lines.append(
            f"  sole {s.frame_name}: {s.length_m:.4f} x {s.width_m:.4f} m (x {s.x_min_m:+.4f} .. "
            f"{s.x_max_m:+.4f}, y {s.y_min_m:+.4f} .. {s.y_max_m:+.4f}, plane z {s.height_m:+.4f}) "
            f"[{s.source}]"
        )
        g = leg.geometry
        lines.append(
            f"  l (hip-pitch axis {g.hip_pitch_joint} to ankle-pitch axis {g.ankle_pitch_joint}): "
            f"{g.leg_length_min_m:.4f} .. {g.leg_length_max_m:.4f} m over the knee's limits"
        )
    lines.append("")
    lines.append("nominal stance:  l0 [m]   knee_bend_rad   height_offset_m   CoM height [m]")
    for st in report.stances:
        lines.append(
            f"                 {st.leg_length_m:.4f}   {st.knee_bend_rad:+.4f}         "
            f"{st.height_offset_m:+.4f}           {st.com_height_m:.4f}"
        )
    configured = report.configured_stance
    if configured is not None:
        lines.append(
            f"robot.yaml: knee_bend_rad {report.configured_knee_bend_rad:+.4f} gives l0 = "
            f"{configured.leg_length_m:.4f} m, whose CoM offset is "
            f"{configured.height_offset_m:+.4f} m (robot.yaml: "
            f"{report.configured_height_offset_m:+.4f} m)"
        )
    lines.append("")
    lines.append(
        f"PD gains (checked stable at dt = {report.gains.dt_s:g} s):  joint  role  "
        "I [kg·m²]  kp [N·m/rad]  kv [N·m·s/rad]  ω_n [rad/s]  ζ  source"
    )
    for gain in report.gains.gains:
        lines.append(
            f"  {gain.joint_name:24s} {gain.role:16s} {gain.inertia_kgm2:9.4g} "
            f"{gain.kp_Nm_rad:11.4g} {gain.kv_Nms_rad:10.4g} {gain.omega_n_rad_s:8.1f} "
            f"{gain.damping_ratio:5.2f}  {gain.source}"
        )
    return "\n".join(lines) + "\n"
