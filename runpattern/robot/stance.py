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

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import KinematicsError, RobotDescriptionError

if TYPE_CHECKING:
    from .model import RobotModel
    from .roles import RoleTable

__all__ = ["KNEE_SWEEP_POINTS", "LegGeometry", "StanceAtLength", "leg_geometry", "stance_at"]

FloatArray = NDArray[np.float64]

#: Knee angles sampled between its limits to find the reachable range of l.
KNEE_SWEEP_POINTS = 721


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
    """

    leg_length_m: float
    knee_bend_rad: float
    height_offset_m: float
    com_height_m: float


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


def stance_at(robot: RobotModel, roles: RoleTable, leg_length_m: float) -> StanceAtLength:
    """The nominal stance for l0 (module docstring), both legs solved by the leg IK.

    Args:
        robot: The loaded robot.
        roles: Its joint roles.
        leg_length_m: l0 in [m].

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
    sole_heights = []
    for leg in robot.description.legs:
        geometry = leg_geometry(robot, roles, leg.side)
        if not geometry.leg_length_min_m <= leg_length_m <= geometry.leg_length_max_m:
            raise RobotDescriptionError(
                f"leg length {leg_length_m:.4g} m: out of the {leg.limb}'s reach "
                f"[{geometry.leg_length_min_m:.4g}, {geometry.leg_length_max_m:.4g}] m"
            )
        hip = robot.joint_axis(q_zero, geometry.hip_pitch_joint).origin_in_world
        ankle = robot.joint_axis(q_zero, geometry.ankle_pitch_joint).origin_in_world
        sole = robot.frame_pose(q_zero, leg.sole.name)
        shift = np.array([hip[0] - ankle[0], 0.0, hip[2] - leg_length_m - ankle[2]])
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
        sole_heights.append(float(sole.position_in_world[2] + shift[2]))
    q = robot.q_from(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]), angles)
    com_height = float(robot.com_in_world(q)[2] - np.mean(sole_heights))
    return StanceAtLength(
        leg_length_m=leg_length_m,
        knee_bend_rad=knee_bend,
        height_offset_m=com_height - leg_length_m,
        com_height_m=com_height,
    )


def _seed_knee(robot: RobotModel, geometry: LegGeometry, leg_length_m: float) -> float:
    """A knee angle near the one giving l0: halfway into the knee's bending range."""
    k = robot.joint_index(geometry.knee_joint)
    lower, upper = robot.lower_limits_rad[k], robot.upper_limits_rad[k]
    bend = upper if abs(upper) > abs(lower) else lower
    span = geometry.leg_length_max_m - geometry.leg_length_min_m
    fraction = (geometry.leg_length_max_m - leg_length_m) / span if span > 0 else 0.0
    return float(bend * min(max(fraction, 0.05), 1.0))
