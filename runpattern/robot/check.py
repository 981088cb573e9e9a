"""``runpattern robot check``: what runpattern makes of a robot, before any work.

:func:`check_robot` loads a description and gathers, without simulating: the
mass (pinocchio) and the per-link mass comparison with pybullet
(:mod:`.masses`), the height (collision geometry, zero pose), each leg's chain
with the roles found (:mod:`.roles`), the sole rectangles (:mod:`.sole`), the
leg IK chosen (closed form or numeric,
:func:`runpattern.kinematics.leg_ik.make_leg_ik`), the reachable range of l0
with the knee bend and CoM offset at a few lengths and at the description's own
stance (:mod:`.stance`) with each stance's knee and ankle-pitch angles against
the joint limits, the window of l0 whose stances a running pattern's excursion
keeps within the limits and the reach (:func:`running_excursion`,
:func:`~.stance.leg_length_window`), and the derived PD gains (:mod:`.gains`)
with the verdict of the same stability checks ``simulate`` runs
(:func:`~.gains.check_gain_stability`). :func:`render_robot_report` turns it
into text.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from runpattern.errors import RobotDescriptionError
from runpattern.pattern.running import DEFAULT_START_TIME_S
from runpattern.pattern.splines import quintic_hermite
from runpattern.pattern.vertical import solve_vertical

from .description import RobotDescription, load_robot_description
from .gains import GainTable, check_gain_stability, derive_gains
from .masses import MASSLESS_LINK_MASS_KG, MassCheck, check_link_masses
from .model import RobotModel, import_pinocchio
from .roles import JointRole, RoleTable, find_joint_roles
from .sole import SoleRectangle, collision_geometry_model, shape_points, sole_rectangles
from .stance import (
    JOINT_LIMIT_MARGIN_RAD,
    LegGeometry,
    LegLengthWindow,
    StanceAtLength,
    StanceExcursion,
    leg_geometry,
    leg_length_window,
    stance_at,
)

__all__ = [
    "CHECK_FROUDE_NUMBER",
    "CHECK_GRAVITY_M_S2",
    "DEFAULT_CHECK_DT_S",
    "LENGTH_FRACTIONS",
    "PAPER_FLIGHT_TIME_S",
    "PAPER_LEG_LENGTH_M",
    "PAPER_SUPPORT_TIME_S",
    "LegReport",
    "RobotReport",
    "check_robot",
    "render_robot_report",
    "robot_height_m",
    "running_excursion",
    "simulated_mass_kg",
]

#: Simulation step at which ``robot check`` verifies the gains, in [s].
DEFAULT_CHECK_DT_S = 1e-3
#: Leg lengths shown, as fractions of the longest reachable l (dimensionless).
LENGTH_FRACTIONS = (0.65, 0.7, 0.75, 0.8, 0.85, 0.9)

#: The paper's running timing (HRP1, Table 1): support and flight, in [s], for its
#: leg of longest l PAPER_LEG_LENGTH_M; ``robot check`` scales both by
#: sqrt(l_leg / PAPER_LEG_LENGTH_M) (equal Froude timing, as docs/robots.md's recipe).
PAPER_SUPPORT_TIME_S = 0.18
PAPER_FLIGHT_TIME_S = 0.12
#: HRP1's longest hip-to-ankle distance l, in [m].
PAPER_LEG_LENGTH_M = 0.72
#: Froude number v²/(g·l_leg) of the running speed ``robot check`` assumes (dimensionless).
CHECK_FROUDE_NUMBER = 0.15
#: g of the excursion ``robot check`` assumes, in [m/s²].
CHECK_GRAVITY_M_S2 = 9.81
#: Samples of the start's quintic searched for its highest point (dimensionless).
_START_SAMPLES = 2001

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
        simulated_mass_kg: Total mass the simulator loads (stand-ins included), in [kg].
        window: The l0 window of a running pattern (:func:`running_excursion`).
        window_quiet_start: The same with a start that does not rise above l0
            (``pattern.start_time`` ≤ √20/ω), None when the default start does not rise.
        stability: ``""`` when the gains of every controller pass the checks
            ``simulate`` runs, else the refusal ``simulate`` would print.
        joint_limits_rad: Leg joint → (lower, upper) position limit, in [rad].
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
    simulated_mass_kg: float = 0.0
    window: LegLengthWindow | None = None
    window_quiet_start: LegLengthWindow | None = None
    stability: str = ""
    joint_limits_rad: dict[str, tuple[float, float]] = field(default_factory=dict)


def simulated_mass_kg(masses: MassCheck) -> float:
    """Total mass in [kg] the simulator loads, computed as its loader does (no pybullet).

    Every link's URDF mass, and :data:`~.masses.MASSLESS_LINK_MASS_KG` for each
    link the loader gives a stand-in (links without ``<inertial>``, links of mass
    0 on moving joints, a root of mass 0): Romeo's 40.529 kg URDF is simulated as
    40.553 kg.
    """
    stand_ins = len(masses.massless_links) + int(masses.massless_root)
    return masses.pinocchio_mass_kg + MASSLESS_LINK_MASS_KG * stand_ins


def running_excursion(
    leg_length_max_m: float, gravity_m_s2: float = CHECK_GRAVITY_M_S2
) -> StanceExcursion:
    """The poses a running pattern asks of a leg of longest l ``leg_length_max_m``.

    The paper's timing scaled to the leg (support 0.18·k s, flight 0.12·k s,
    k = sqrt(l_leg / 0.72 m)) gives α and ω (eqs 3–9): the leg shortens to l0 − α,
    the mass is at l0 + g/ω² at touchdown and takeoff, with the foot v·T_support/2
    ahead or behind at the speed of Froude number 0.15; the start of the default
    length (0.5 s quintic from rest at l0 to the first support's bottom) rises
    above l0 by its highest point.

    Args:
        leg_length_max_m: Longest l of the robot's legs, in [m].
        gravity_m_s2: g in [m/s²].

    Returns:
        The excursion, with its assumption in words.
    """
    scale = math.sqrt(leg_length_max_m / PAPER_LEG_LENGTH_M)
    support_s, flight_s = PAPER_SUPPORT_TIME_S * scale, PAPER_FLIGHT_TIME_S * scale
    vertical = solve_vertical(flight_s, support_s, leg_length_max_m, gravity_m_s2)
    alpha, omega = vertical.alpha_m, vertical.omega_rad_s
    speed = math.sqrt(CHECK_FROUDE_NUMBER * gravity_m_s2 * leg_length_max_m)
    t = np.linspace(0.0, DEFAULT_START_TIME_S, _START_SAMPLES)
    height = quintic_hermite(
        t, DEFAULT_START_TIME_S, (0.0, 0.0, 0.0), (-alpha, 0.0, alpha * omega**2)
    )[0]
    start_rise = max(float(height.max()), 0.0)
    quiet_start_s = math.sqrt(20.0) / omega
    assumption = (
        f"a run with the paper's timing scaled by sqrt(l_leg / {PAPER_LEG_LENGTH_M} m) = "
        f"{scale:.3f}: support {support_s:.3f} s, flight {flight_s:.3f} s, so α = "
        f"{alpha * 1e3:.1f} mm, ω = {omega:.1f} rad/s; speed {speed:.2f} m/s (Froude "
        f"{CHECK_FROUDE_NUMBER:g}); poses: l0, l0 − α (bottom of the support), touchdown and "
        f"takeoff at height l0 + g/ω² = l0 + {gravity_m_s2 / omega**2 * 1e3:.1f} mm with the foot "
        f"{speed * support_s / 2 * 1e3:.0f} mm ahead / behind, the start "
        f"(pattern.start_time {DEFAULT_START_TIME_S:g} s) rising to l0 + "
        f"{start_rise * 1e3:.1f} mm (a start_time ≤ √20/ω = {quiet_start_s:.3f} s does not "
        "rise); trunk upright, soles flat"
    )
    return StanceExcursion(
        below_m=alpha,
        touchdown_above_m=gravity_m_s2 / omega**2,
        foot_ahead_m=speed * support_s / 2.0,
        start_above_m=start_rise,
        assumption=assumption,
    )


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
    geometries = {leg.side: leg.geometry for leg in legs}
    stances = []
    for fraction in LENGTH_FRACTIONS:
        length = fraction * longest
        if length >= shortest:
            try:
                stances.append(stance_at(robot, roles, length, geometries))
            except RobotDescriptionError:
                continue  # a length the IK cannot stand at is left out of the table
    configured_length = _length_at_knee(robot, legs[0].geometry, description.stance.knee_bend_rad)
    try:
        configured = stance_at(robot, roles, configured_length, geometries)
    except RobotDescriptionError:
        configured = None
    excursion = running_excursion(longest)
    window = leg_length_window(robot, roles, excursion)
    quiet = None
    if excursion.start_above_m > 0.0:
        quiet = leg_length_window(robot, roles, dataclasses.replace(excursion, start_above_m=0.0))
    gains = derive_gains(robot, roles, dt_s)
    stability = _stability_verdict(robot, roles, gains, dt_s)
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
        gains=gains,
        simulated_mass_kg=simulated_mass_kg(masses),
        window=window,
        window_quiet_start=quiet,
        stability=stability,
        joint_limits_rad={
            name: (float(robot.lower_limits_rad[i]), float(robot.upper_limits_rad[i]))
            for leg in description.legs
            for name in leg.joint_names
            for i in (robot.joint_index(name),)
        },
    )


def _stability_verdict(robot: RobotModel, roles: RoleTable, gains: GainTable, dt_s: float) -> str:
    """The refusal ``simulate`` would give the robot's own gains ("" when none), every controller.

    The walk and paper PD use ``gains``; the stabilised run, ``robot.yaml``'s
    ``stabilised_run.joint_gains`` over them. Both through
    :func:`~.gains.check_gain_stability`, as the controller factory.
    """
    tables = (("walk / paper PD", gains), ("stabilised run", None))
    for name, table in tables:
        try:
            if table is None:
                table = derive_gains(robot, roles, dt_s, stabilised_run=True)
            check_gain_stability(robot, roles, table)
        except RobotDescriptionError as error:
            return f"{name}: {error}"
    return ""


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
        f"mass: {report.simulated_mass_kg:.3f} kg as simulated (stand-ins for massless links "
        f"included); pinocchio {report.mass_kg:.3f} kg; pybullet alone would load "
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
        lines.append(
            f"  limits [rad]: knee {_limits_text(report, g.knee_joint)}, ankle pitch "
            f"{_limits_text(report, g.ankle_pitch_joint)}"
        )
    margin = JOINT_LIMIT_MARGIN_RAD
    lines.append("")
    lines.append(
        "nominal stance:  l0 [m]   knee [rad]   ankle pitch [rad]   height_offset_m   "
        f"CoM height [m]   leg joints within limits (margin {margin:g} rad)"
    )
    for st in report.stances:
        lines.append(
            f"                 {st.leg_length_m:.4f}   {st.knee_bend_rad:+.4f}      "
            f"{st.ankle_pitch_rad:+.4f}             {st.height_offset_m:+.4f}           "
            f"{st.com_height_m:.4f}           {_limits_verdict(st, margin)}"
        )
    configured = report.configured_stance
    if configured is not None:
        lines.append(
            f"robot.yaml: knee_bend_rad {report.configured_knee_bend_rad:+.4f} gives l0 = "
            f"{configured.leg_length_m:.4f} m, whose CoM offset is "
            f"{configured.height_offset_m:+.4f} m (robot.yaml: "
            f"{report.configured_height_offset_m:+.4f} m); ankle pitch "
            f"{configured.ankle_pitch_rad:+.4f} rad, {_limits_verdict(configured, margin)}"
        )
    if report.window is not None:
        lines.append("")
        lines.append(_window_text("l0 window for running", report.window))
        if report.window_quiet_start is not None:
            lines.append(
                _window_text("  with a start that does not rise", report.window_quiet_start)
            )
        lines.append(
            f"  assumed: {report.window.excursion.assumption}; every pose within reach and its leg "
            f"joints {report.window.margin_rad:g} rad inside their limits. Necessary, not "
            "sufficient: the swing, the mass's shift over a foot and the balance ask more "
            "(`runpattern solve` confirms)"
        )
    lines.append("")
    if report.stability:
        verdict = f"NOT stable at dt = {report.gains.dt_s:g} s, simulate refuses them"
    else:
        verdict = (
            f"checked stable at dt = {report.gains.dt_s:g} s, each joint and all together, "
            "as simulate checks them"
        )
    lines.append(
        f"PD gains ({verdict}):  joint  role  "
        "I [kg·m²]  kp [N·m/rad]  kv [N·m·s/rad]  ω_n [rad/s]  ζ  source"
    )
    for gain in report.gains.gains:
        lines.append(
            f"  {gain.joint_name:24s} {gain.role:16s} {gain.inertia_kgm2:9.4g} "
            f"{gain.kp_Nm_rad:11.4g} {gain.kv_Nms_rad:10.4g} {gain.omega_n_rad_s:8.1f} "
            f"{gain.damping_ratio:5.2f}  {gain.source}"
        )
    if report.stability:
        lines.append(f"refused: {report.stability}")
    return "\n".join(lines) + "\n"


def _window_text(title: str, window: LegLengthWindow) -> str:
    if window.lowest_m is None or window.highest_m is None:
        return f"{title}: none: {window.binding}"
    return f"{title}: {window.lowest_m:.4f} .. {window.highest_m:.4f} m ({window.binding})"


def _limits_text(report: RobotReport, joint_name: str) -> str:
    lower, upper = report.joint_limits_rad.get(joint_name, (-math.inf, math.inf))
    return f"{lower:+.3f} .. {upper:+.3f}"


def _limits_verdict(stance: StanceAtLength, margin_rad: float) -> str:
    if stance.within_limits(margin_rad):
        return f"yes (nearest: {stance.tightest_joint} {stance.tightest_margin_rad:.3f} rad)"
    if stance.tightest_margin_rad < 0.0:
        return f"NO: {stance.tightest_joint} {-stance.tightest_margin_rad:.3f} rad past its limit"
    return f"NO: {stance.tightest_joint} only {stance.tightest_margin_rad:.3f} rad from its limit"
