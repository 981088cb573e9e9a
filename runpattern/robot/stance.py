"""The nominal stance for a neutral leg length l0: knee bend and CoM offset.

The pattern's point mass stands on a telescopic leg of length l (eq. 1). On a
robot, l is the distance in the sagittal (x–z) plane of the body frame from
the hip-pitch axis to the ankle-pitch axis (both along the body's y), as in
``robots/hrp1``'s derivation. The nominal stance for l0: trunk upright at the
origin, each sole flat (its zero-pose orientation) and moved straight up so
that its ankle-pitch axis lies directly under the hip-pitch axis at distance
l0 (lateral position unchanged), both legs solved by the leg IK; arms at their
``nominal_rad``. Then:

* ``stance.knee_bend_rad`` is the knee angle of that pose (the left leg's);
* ``pendulum.height_offset_m`` = whole-body CoM height above the soles − l0,
  so that the whole-body CoM height is l + offset.

The reachable range of l is the range of that distance over the knee's joint
limits with every other leg joint at 0 (:func:`leg_length_range_m`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import KinematicsError, RobotDescriptionError

if TYPE_CHECKING:
    from .model import RobotModel
    from .roles import RoleTable

__all__ = [
    "JOINT_LIMIT_MARGIN_RAD",
    "KNEE_SWEEP_POINTS",
    "WINDOW_STEP_M",
    "WINDOW_TOLERANCE_M",
    "LegGeometry",
    "LegLengthWindow",
    "StanceAtLength",
    "StanceExcursion",
    "leg_geometry",
    "leg_length_window",
    "stance_at",
]

FloatArray = NDArray[np.float64]

#: Knee angles sampled between its limits to find the reachable range of l.
KNEE_SWEEP_POINTS = 721
#: Least distance a standing leg joint keeps from its position limits, in [rad]
#: (about 1.1°): the pattern's swing and balance corrections ask a little more.
JOINT_LIMIT_MARGIN_RAD = 0.02
#: Spacing of the l0 scanned for the window, in [m].
WINDOW_STEP_M = 0.005
#: The window's ends are refined by bisection to this, in [m].
WINDOW_TOLERANCE_M = 2e-4


@dataclass(frozen=True)
class LegGeometry:
    """Where l is measured on one leg.

    Attributes:
        side: ``left`` or ``right``.
        hip_pitch_joint: The hip-pitch joint (its axis is one end of l).
        knee_joint: The knee.
        ankle_pitch_joint: The ankle-pitch joint (its axis is the other end of l).
        leg_length_min_m: Shortest l over the knee's limits, in [m].
        leg_length_max_m: Longest l over the knee's limits, in [m].
    """

    side: str
    hip_pitch_joint: str
    knee_joint: str
    ankle_pitch_joint: str
    leg_length_min_m: float
    leg_length_max_m: float


@dataclass(frozen=True)
class StanceAtLength:
    """The nominal stance for one l0.

    Attributes:
        leg_length_m: l0 in [m].
        knee_bend_rad: Knee angle of the stance (left leg), in [rad].
        height_offset_m: Whole-body CoM height above the soles minus l0, in [m].
        com_height_m: Whole-body CoM height above the soles, in [m].
        ankle_pitch_rad: Ankle-pitch angle of the stance (left leg), in [rad].
        tightest_joint: The leg joint (either leg) nearest one of its position limits.
        tightest_margin_rad: Its distance to that limit, in [rad]; negative past it.
    """

    leg_length_m: float
    knee_bend_rad: float
    height_offset_m: float
    com_height_m: float
    ankle_pitch_rad: float = 0.0
    tightest_joint: str = ""
    tightest_margin_rad: float = float("inf")

    def within_limits(self, margin_rad: float = JOINT_LIMIT_MARGIN_RAD) -> bool:
        """Whether every leg joint of the stance keeps ``margin_rad`` [rad] from its limits."""
        return self.tightest_margin_rad >= margin_rad


def _sagittal_distance(a: FloatArray, b: FloatArray) -> float:
    return float(np.hypot(a[0] - b[0], a[2] - b[2]))


def _zero_angles(robot: RobotModel) -> FloatArray:
    angles = robot.neutral_joint_angles_rad()
    for arm in robot.description.arms or ():
        for name, value in arm.nominal_rad.items():
            angles[robot.joint_index(name)] = value
    return angles


def leg_geometry(robot: RobotModel, roles: RoleTable, side: str) -> LegGeometry:
    """The joints l is measured between, and l's range over the knee's limits.

    Args:
        robot: The loaded robot.
        roles: Its joint roles.
        side: ``left`` or ``right``.

    Returns:
        The leg's geometry.

    Raises:
        RobotDescriptionError: The leg has no hip pitch, knee or ankle pitch.
    """
    hip, knee, ankle = (roles.joint_of(side, r) for r in ("hip_pitch", "knee", "ankle_pitch"))
    angles = _zero_angles(robot)
    k = robot.joint_index(knee)
    lower, upper = robot.lower_limits_rad[k], robot.upper_limits_rad[k]
    if not (np.isfinite(lower) and np.isfinite(upper)):
        raise RobotDescriptionError(f"joint {knee!r} (knee): needs finite position limits")
    lengths = []
    for angle in np.linspace(lower, upper, KNEE_SWEEP_POINTS):
        angles[k] = angle
        q = robot.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), angles)
        lengths.append(
            _sagittal_distance(
                robot.joint_axis(q, hip).origin_in_world, robot.joint_axis(q, ankle).origin_in_world
            )
        )
    return LegGeometry(side, hip, knee, ankle, float(min(lengths)), float(max(lengths)))


def stance_at(
    robot: RobotModel,
    roles: RoleTable,
    leg_length_m: float,
    geometries: dict[str, LegGeometry] | None = None,
    ankle_ahead_m: float = 0.0,
) -> StanceAtLength:
    """The nominal stance for l0 (module docstring), both legs solved by the leg IK.

    Args:
        robot: The loaded robot.
        roles: Its joint roles.
        leg_length_m: l0 in [m].
        geometries: Side → :func:`leg_geometry` of that leg, if already found
            (it sweeps the knee; a caller trying many l0 passes it once).
        ankle_ahead_m: The ankle-pitch axis this far ahead of the hip-pitch axis
            (negative: behind), in [m], at sagittal distance l0 still, the trunk
            upright and the sole flat: a leg at touchdown (ahead) or takeoff.

    Returns:
        The stance.

    Raises:
        RobotDescriptionError: l0 out of a leg's reach (the message gives the range).
    """
    # Imported here: the kinematics layer imports the robot layer.
    from runpattern.kinematics.leg_ik import make_leg_ik

    angles = _zero_angles(robot)
    q_zero = robot.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), angles)
    knee_bend = 0.0
    ankle_pitch = 0.0
    tightest = ("", float("inf"))
    sole_heights = []
    for leg in robot.description.legs:
        if geometries is not None and leg.side in geometries:
            geometry = geometries[leg.side]
        else:
            geometry = leg_geometry(robot, roles, leg.side)
        if not geometry.leg_length_min_m <= leg_length_m <= geometry.leg_length_max_m:
            raise RobotDescriptionError(
                f"leg length {leg_length_m:.4g} m: out of the {leg.limb}'s reach "
                f"[{geometry.leg_length_min_m:.4g}, {geometry.leg_length_max_m:.4g}] m"
            )
        hip = robot.joint_axis(q_zero, geometry.hip_pitch_joint).origin_in_world
        ankle = robot.joint_axis(q_zero, geometry.ankle_pitch_joint).origin_in_world
        sole = robot.frame_pose(q_zero, leg.sole.name)
        # l0 itself when the ankle is under the hip (sqrt(l²) may differ from l by an ulp).
        drop = (
            float(np.sqrt(max(leg_length_m**2 - ankle_ahead_m**2, 0.0)))
            if ankle_ahead_m
            else leg_length_m
        )
        shift = np.array([hip[0] - ankle[0] + ankle_ahead_m, 0.0, hip[2] - drop - ankle[2]])
        solver = make_leg_ik(robot, leg.side)
        chain = solver.chain
        seed = chain.seed_rad.copy()
        knee_index = chain.joint_names.index(geometry.knee_joint)
        seed[knee_index] = _seed_knee(robot, geometry, leg_length_m)
        try:
            leg_angles = solver.solve(
                sole.position_in_world + shift, sole.rotation_in_world, seed, 0.0
            )
        except KinematicsError as exc:
            raise RobotDescriptionError(
                f"leg length {leg_length_m:.4g} m: the {leg.limb} cannot stand: {exc}"
            ) from exc
        angles[list(chain.joint_indices)] = leg_angles
        if leg.side == robot.description.legs[0].side:
            knee_bend = float(leg_angles[knee_index])
            ankle_pitch = float(leg_angles[chain.joint_names.index(geometry.ankle_pitch_joint)])
        for name, index, angle in zip(
            chain.joint_names, chain.joint_indices, leg_angles, strict=True
        ):
            margin = float(
                min(angle - robot.lower_limits_rad[index], robot.upper_limits_rad[index] - angle)
            )
            if margin < tightest[1]:
                tightest = (name, margin)
        sole_heights.append(float(sole.position_in_world[2] + shift[2]))
    q = robot.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), angles)
    com_height = float(robot.com_in_world(q)[2] - np.mean(sole_heights))
    return StanceAtLength(
        leg_length_m=leg_length_m,
        knee_bend_rad=knee_bend,
        height_offset_m=com_height - leg_length_m,
        com_height_m=com_height,
        ankle_pitch_rad=ankle_pitch,
        tightest_joint=tightest[0],
        tightest_margin_rad=tightest[1],
    )


def _seed_knee(robot: RobotModel, geometry: LegGeometry, leg_length_m: float) -> float:
    """A knee angle near the one giving l0: halfway into the knee's bending range."""
    k = robot.joint_index(geometry.knee_joint)
    lower, upper = robot.lower_limits_rad[k], robot.upper_limits_rad[k]
    bend = upper if abs(upper) > abs(lower) else lower
    span = geometry.leg_length_max_m - geometry.leg_length_min_m
    fraction = (geometry.leg_length_max_m - leg_length_m) / span if span > 0 else 0.0
    return float(bend * min(max(fraction, 0.05), 1.0))


@dataclass(frozen=True)
class StanceExcursion:
    """The leg poses a running pattern asks around l0, for :func:`leg_length_window`.

    Attributes:
        below_m: The leg's shortest length is l0 − this (the bottom of the support,
            α of eq. 1), in [m].
        touchdown_above_m: The mass height at touchdown and takeoff is l0 + this
            (g/ω², eq. 3), in [m].
        foot_ahead_m: The foot lies this far ahead of the hip at touchdown and behind
            it at takeoff (half the distance run in a support), in [m].
        start_above_m: The start (standstill to the first support) lifts the mass
            to l0 + this, both feet under the hips, in [m].
        assumption: How the numbers were chosen, in words.
    """

    below_m: float
    touchdown_above_m: float
    foot_ahead_m: float
    start_above_m: float = 0.0
    assumption: str = ""


@dataclass(frozen=True)
class LegLengthWindow:
    """The l0 whose stances stay within the joint limits over a running excursion.

    l0 is in the window when every pose of the excursion (:class:`StanceExcursion`)
    stands within the leg's reach with every leg joint ``margin_rad`` from its
    limits: foot under the hip at l0, at l0 − ``below_m`` and at l0 +
    ``start_above_m``; the foot
    ``foot_ahead_m`` ahead and behind at height l0 + ``touchdown_above_m``
    (sagittal distance √(h² + d²)). Trunk upright and soles flat in each.
    Necessary, not sufficient: the swing, the lateral shift of the mass over a
    foot and the balance corrections ask more than these poses.

    Attributes:
        excursion: The poses asked.
        margin_rad: Distance kept from the joint limits, in [rad].
        lowest_m: Lowest l0 of the window, in [m]; None when there is none.
        highest_m: Highest l0 of the window, in [m]; None when there is none.
        binding: What bounds the window, or why there is none, in words.
    """

    excursion: StanceExcursion
    margin_rad: float
    lowest_m: float | None
    highest_m: float | None
    binding: str


def _poses(l0: float, excursion: StanceExcursion) -> tuple[tuple[float, float, str], ...]:
    """(l [m], ankle ahead [m], name) of each pose the excursion asks at l0."""
    d = excursion.foot_ahead_m
    touchdown = float(np.hypot(l0 + excursion.touchdown_above_m, d))
    return (
        (l0, 0.0, "standing at l0"),
        (l0 - excursion.below_m, 0.0, "the bottom of the support"),
        (l0 + excursion.start_above_m, 0.0, "the start's rise"),
        (touchdown, d, "touchdown (foot ahead)"),
        (touchdown, -d, "takeoff (foot behind)"),
    )


def leg_length_window(
    robot: RobotModel,
    roles: RoleTable,
    excursion: StanceExcursion,
    margin_rad: float = JOINT_LIMIT_MARGIN_RAD,
) -> LegLengthWindow:
    """The widest l0 window (:class:`LegLengthWindow`), scanned and refined by bisection.

    Args:
        robot: The loaded robot.
        roles: Its joint roles.
        excursion: The poses a running pattern asks around l0.
        margin_rad: Distance kept from the joint limits, in [rad].

    Returns:
        The window, or one saying which limit leaves none.
    """
    geometries = {leg.side: leg_geometry(robot, roles, leg.side) for leg in robot.description.legs}
    shortest = max(g.leg_length_min_m for g in geometries.values())
    longest = min(g.leg_length_max_m for g in geometries.values())
    stances: dict[tuple[float, float], StanceAtLength | None] = {}

    def stance(length: float, ahead: float) -> StanceAtLength | None:
        key = (length, ahead)
        if key not in stances:
            try:
                stances[key] = stance_at(robot, roles, length, geometries, ahead)
            except RobotDescriptionError:
                stances[key] = None
        return stances[key]

    def failure(l0: float) -> str:
        """Why l0 is outside the window ("" if it is inside)."""
        for length, ahead, name in _poses(l0, excursion):
            if length > longest:
                return f"{name} is out of reach (l {length:.4f} m > longest {longest:.4f} m)"
            if length < shortest:
                return f"{name} is out of reach (l {length:.4f} m < shortest {shortest:.4f} m)"
            st = stance(length, ahead)
            if st is None:
                return f"{name} cannot stand (l {length:.4f} m)"
            if not st.within_limits(margin_rad):
                if st.tightest_margin_rad < 0.0:
                    return (
                        f"{name} puts {st.tightest_joint} {-st.tightest_margin_rad:.3f} rad "
                        "past its limit"
                    )
                return f"{name} brings {st.tightest_joint} within {margin_rad:g} rad of its limit"
        return ""

    grid = [float(x) for x in np.arange(shortest, longest, WINDOW_STEP_M)]
    flags = [not failure(l0) for l0 in grid]
    best: tuple[int, int] | None = None
    start = None
    for i, flag in enumerate([*flags, False]):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            if best is None or i - start > best[1] - best[0]:
                best = (start, i)
            start = None
    if best is None:
        return LegLengthWindow(
            excursion,
            margin_rad,
            None,
            None,
            _widest_reasons(grid, failure),
        )
    first, end = best

    def fits(l0: float) -> bool:
        return not failure(l0)

    lowest = _refine(fits, grid[first - 1] if first > 0 else None, grid[first])
    highest = _refine(fits, grid[end] if end < len(grid) else None, grid[end - 1])
    below = failure(lowest - WINDOW_TOLERANCE_M) or "the leg's shortest l"
    above = failure(highest + WINDOW_TOLERANCE_M) or "the leg's longest l"
    return LegLengthWindow(
        excursion,
        margin_rad,
        lowest,
        highest,
        f"below it {below}; above it {above}",
    )


def _widest_reasons(grid: list[float], failure: Callable[[float], str]) -> str:
    """The reasons l0 fails at the two ends of the region between the two kinds of failure.

    Each l0 fails either at a long pose (reach) or at a short or leaning one
    (a joint limit); the text gives the highest l0 that fails on a joint and the
    lowest l0 above it that fails on reach, the two limits that leave no room.
    """
    reach = [l0 for l0 in grid if "out of reach" in failure(l0) and ">" in failure(l0)]
    joint = [l0 for l0 in grid if "its limit" in failure(l0) or "cannot stand" in failure(l0)]
    parts = []
    if reach:
        parts.append(f"from l0 = {min(reach):.4f} m {failure(min(reach))}")
    if joint:
        low = max((l0 for l0 in joint if not reach or l0 < min(reach)), default=max(joint))
        parts.append(f"at l0 = {low:.4f} m {failure(low)}")
    return "; ".join(parts) if parts else failure(grid[0])


def _refine(fits: Callable[[float], bool], outside: float | None, inside: float) -> float:
    """The window end between a failing and a fitting l0, by bisection; ``inside`` if none fails."""
    if outside is None:
        return inside
    while abs(outside - inside) > WINDOW_TOLERANCE_M:
        middle = 0.5 * (outside + inside)
        if fits(middle):
            inside = middle
        else:
            outside = middle
    return inside
