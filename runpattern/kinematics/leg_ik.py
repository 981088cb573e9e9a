"""Leg inverse kinematics: the common interface and the leg's screw geometry.

A leg is a serial chain of 1-DoF joints from the body (the free-flyer root) to
the sole frame. Its geometry is read once from the robot model at the zero
angle of every leg joint, in the body frame: each joint's unit axis and one
point on it, and the sole pose. The sole pose is then the product of
exponentials T(θ) = exp(ξ₁θ₁)···exp(ξₙθₙ)·T(0).

Two solvers share the interface :class:`LegIK`:

* :class:`~runpattern.kinematics.analytic.AnalyticLegIK`, closed form, for six
  revolute joints whose first three axes meet in one point (hip) and whose last
  two axes meet in one point (ankle), as in the HRP order hip yaw, roll, pitch,
  knee, ankle pitch, roll. This is detected from the axes, not from the names.
* :class:`~runpattern.kinematics.numeric.NumericLegIK`, damped least squares on
  pinocchio's frame Jacobian, for any other leg.

:func:`make_leg_ik` picks the analytic one when the geometry allows it.

Besides the per-sample :meth:`LegIK.solve` (what controllers call each step),
:meth:`LegIK.solve_batch` takes N poses at once. The closed form overrides it
with array arithmetic; the default here loops over the samples.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import ReachError
from runpattern.robot.model import RobotModel

__all__ = [
    "AXES_MEET_TOLERANCE_M",
    "LegChain",
    "LegIK",
    "ReachShortfall",
    "axes_meet",
    "make_leg_ik",
    "rotation_about_axis",
]

FloatArray = NDArray[np.float64]

#: Largest distance between joint axes still counted as intersecting, in [m].
AXES_MEET_TOLERANCE_M = 1e-9
#: Smallest |sin| of the angle between two axes still counted as not parallel.
_NOT_PARALLEL_SIN = 1e-6


def rotation_about_axis(axis: FloatArray, angle_rad: float) -> FloatArray:
    """Rotation matrix of ``angle_rad`` about the unit vector ``axis`` (Rodrigues)."""
    x, y, z = axis
    skew = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + np.sin(angle_rad) * skew + (1.0 - np.cos(angle_rad)) * (skew @ skew)


def axes_meet(axes: FloatArray, points: FloatArray) -> FloatArray | None:
    """The common point of several lines, or None if they do not meet in one point.

    Args:
        axes: Unit directions (k, 3), no two parallel.
        points: One point on each line (k, 3) in [m].

    Returns:
        The least-squares closest point (3,) in [m] if every line passes within
        :data:`AXES_MEET_TOLERANCE_M` of it and no two lines are parallel, else None.
    """
    for i in range(len(axes)):
        for j in range(i + 1, len(axes)):
            if np.linalg.norm(np.cross(axes[i], axes[j])) < _NOT_PARALLEL_SIN:
                return None
    projector_sum = np.zeros((3, 3))
    rhs = np.zeros(3)
    for axis, point in zip(axes, points, strict=True):
        projector = np.eye(3) - np.outer(axis, axis)
        projector_sum += projector
        rhs += projector @ point
    meet = np.asarray(np.linalg.solve(projector_sum, rhs), dtype=np.float64)
    for axis, point in zip(axes, points, strict=True):
        offset = meet - point
        if np.linalg.norm(offset - axis * (axis @ offset)) > AXES_MEET_TOLERANCE_M:
            return None
    return meet


@dataclass(frozen=True)
class LegChain:
    """Screw geometry of one leg in the body frame at zero leg angles.

    Attributes:
        side: ``left`` or ``right``.
        limb: Name used in errors, e.g. ``left_leg``.
        joint_names: Leg joints from hip to ankle.
        joint_indices: Their indices among the robot's actuated joints.
        revolute: Whether each joint is revolute (else prismatic), (n,) bool.
        axes_in_body: Unit joint axes (n, 3).
        points_in_body: A point on each axis (the joint origin), (n, 3) in [m].
        sole_position_in_body: Sole origin at zero angles, (3,) in [m].
        sole_rotation_in_body: Sole orientation at zero angles, (3, 3).
        lower_limits_rad: Lower joint limits (n,) in [rad].
        upper_limits_rad: Upper joint limits (n,) in [rad].
        seed_rad: Starting angles for a solve without history, (n,) in [rad]:
            zero, the knee (4th joint) bent by the stance's ``knee_bend_rad``.
    """

    side: str
    limb: str
    joint_names: tuple[str, ...]
    joint_indices: tuple[int, ...]
    revolute: tuple[bool, ...]
    axes_in_body: FloatArray
    points_in_body: FloatArray
    sole_position_in_body: FloatArray
    sole_rotation_in_body: FloatArray
    lower_limits_rad: FloatArray
    upper_limits_rad: FloatArray
    seed_rad: FloatArray

    @property
    def n_joints(self) -> int:
        """Number of leg joints."""
        return len(self.joint_names)

    @classmethod
    def from_robot(cls, robot: RobotModel, side: str) -> LegChain:
        """Read the geometry of one leg from the robot model.

        Args:
            robot: The loaded robot.
            side: ``left`` or ``right``.

        Returns:
            The chain.
        """
        leg = robot.leg(side)
        indices = tuple(robot.joint_index(name) for name in leg.joint_names)
        q_zero = robot.zero_configuration()
        axes, points, revolute = [], [], []
        for name in leg.joint_names:
            axis = robot.joint_axis(q_zero, name)
            axes.append(axis.direction_in_world)
            points.append(axis.origin_in_world)
            revolute.append(axis.revolute)
        sole = robot.frame_pose(q_zero, leg.sole.name)
        limits = (robot.lower_limits_rad[list(indices)], robot.upper_limits_rad[list(indices)])
        seed = np.zeros(len(indices))
        if len(indices) > 3:
            seed[3] = robot.description.stance.knee_bend_rad
        return cls(
            side=side,
            limb=leg.limb,
            joint_names=tuple(leg.joint_names),
            joint_indices=indices,
            revolute=tuple(revolute),
            axes_in_body=np.array(axes),
            points_in_body=np.array(points),
            sole_position_in_body=sole.position_in_world,
            sole_rotation_in_body=sole.rotation_in_world,
            lower_limits_rad=limits[0],
            upper_limits_rad=limits[1],
            seed_rad=np.clip(seed, limits[0], limits[1]),
        )

    def sole_pose_in_body(self, angles_rad: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Forward kinematics by the product of exponentials.

        Args:
            angles_rad: Leg joint angles (n,) in [rad] (or displacement in [m] for a
                prismatic joint).

        Returns:
            Sole position (3,) in [m] and rotation (3, 3) in the body frame.
        """
        rotation = np.eye(3)
        translation = np.zeros(3)
        for axis, point, is_revolute, angle in zip(
            self.axes_in_body, self.points_in_body, self.revolute, angles_rad, strict=True
        ):
            if is_revolute:
                step = rotation_about_axis(axis, float(angle))
                step_t = point - step @ point
            else:
                step, step_t = np.eye(3), axis * angle
            translation = translation + rotation @ step_t
            rotation = rotation @ step
        return (
            rotation @ self.sole_position_in_body + translation,
            rotation @ self.sole_rotation_in_body,
        )


@dataclass(frozen=True)
class ReachShortfall:
    """How far each pose of a batched leg solve lies out of the leg's reach.

    Attributes:
        excess_m: Per sample (N,), in [m]: 0 where the pose is reachable, else how far
            its target lies beyond reach at the first step of the solve that fails.
        detail_index: Per sample (N,), index into ``details`` of that step (unused
            where ``excess_m`` is 0).
        details: What each step fails on, e.g. ``"hip-to-ankle distance"``.
    """

    excess_m: FloatArray
    detail_index: NDArray[np.int64]
    details: tuple[str, ...] = field(default=("",))

    @classmethod
    def none(cls, n_samples: int) -> ReachShortfall:
        """Every one of ``n_samples`` poses reachable."""
        return cls(np.zeros(n_samples), np.zeros(n_samples, dtype=np.int64))

    @property
    def any(self) -> bool:
        """Whether some pose is out of reach."""
        return bool(np.any(self.excess_m > 0.0))

    def first_sample(self) -> int | None:
        """Index of the first pose out of reach, or None."""
        out = np.flatnonzero(self.excess_m > 0.0)
        return int(out[0]) if out.size else None

    def error(self, k: int, time_s: float, limb: str) -> ReachError:
        """The error of sample ``k`` (out of reach), as the per-sample solve raises it."""
        return ReachError(
            time_s, limb, float(self.excess_m[k]), self.details[int(self.detail_index[k])]
        )


class LegIK(abc.ABC):
    """Inverse kinematics of one leg: sole pose relative to the body → joint angles.

    Attributes:
        chain: The leg's geometry.
    """

    def __init__(self, chain: LegChain) -> None:
        """Keep the leg's geometry.

        Args:
            chain: From :meth:`LegChain.from_robot`.
        """
        self.chain = chain

    @abc.abstractmethod
    def solve(
        self,
        sole_position_in_body: FloatArray,
        sole_rotation_in_body: FloatArray,
        reference_rad: FloatArray,
        time_s: float,
    ) -> FloatArray:
        """Joint angles putting the sole at the given pose relative to the body.

        Args:
            sole_position_in_body: Target sole origin (3,) in [m], body frame.
            sole_rotation_in_body: Target sole orientation (3, 3), body frame.
            reference_rad: Angles to stay close to (the previous sample's), (n,) in [rad].
            time_s: Time of the sample, in [s], for the error message.

        Returns:
            The leg angles (n,) in [rad].

        Raises:
            ReachError: The pose is out of the leg's reach.
        """

    def solve_batch(
        self,
        time_s: FloatArray,
        sole_position_in_body: FloatArray,
        sole_rotation_in_body: FloatArray,
        reference_rad: FloatArray | None = None,
    ) -> FloatArray:
        """Joint angles for N sole poses at once.

        Args:
            time_s: Sample times (N,) in [s], for the error message.
            sole_position_in_body: Target sole origins (N, 3) in [m], body frame.
            sole_rotation_in_body: Target sole orientations, (N, 3, 3), or one (3, 3)
                for every sample.
            reference_rad: Angles each sample stays close to, (N, n) in [rad]; None:
                no per-sample reference (the closed form takes the branch nearest the
                chain's seed; a numeric solver warm-starts each sample from the one
                before, the first from the seed).

        Returns:
            The leg angles (N, n) in [rad].

        Raises:
            ReachError: Naming the first sample out of reach, as :meth:`solve` would.
        """
        angles, shortfall = self.solve_batch_clamped(
            time_s, sole_position_in_body, sole_rotation_in_body, reference_rad
        )
        k = shortfall.first_sample()
        if k is not None:
            raise shortfall.error(k, float(time_s[k]), self.chain.limb)
        return angles

    def solve_batch_clamped(
        self,
        time_s: FloatArray,
        sole_position_in_body: FloatArray,
        sole_rotation_in_body: FloatArray,
        reference_rad: FloatArray | None = None,
    ) -> tuple[FloatArray, ReachShortfall]:
        """:meth:`solve_batch` returning each pose's shortfall instead of raising.

        A pose out of reach gets the nearest angles the solver has.

        This default loops over :meth:`solve`, so it raises ReachError at the first
        pose out of reach; the closed form overrides it with a clamped solve.

        Returns:
            The angles (N, n) in [rad] and each sample's shortfall.
        """
        n_samples = len(time_s)
        rotations = np.broadcast_to(sole_rotation_in_body, (n_samples, 3, 3))
        if reference_rad is None:
            angles = self.solve_trajectory(time_s, sole_position_in_body, rotations)
        else:
            angles = np.empty((n_samples, self.chain.n_joints))
            for k in range(n_samples):
                angles[k] = self.solve(
                    sole_position_in_body[k], rotations[k], reference_rad[k], float(time_s[k])
                )
        return angles, ReachShortfall.none(n_samples)

    def solve_trajectory(
        self,
        time_s: FloatArray,
        sole_position_in_body: FloatArray,
        sole_rotation_in_body: FloatArray,
        reference_rad: FloatArray | None = None,
    ) -> FloatArray:
        """Solve a whole trajectory, each sample starting from the previous one's angles.

        Args:
            time_s: Sample times (N,) in [s].
            sole_position_in_body: Targets (N, 3) in [m].
            sole_rotation_in_body: Targets (N, 3, 3).
            reference_rad: Angles for the first sample to stay close to; the chain's
                seed (knee bent) if None.

        Returns:
            Angles (N, n) in [rad].
        """
        previous = self.chain.seed_rad if reference_rad is None else reference_rad
        angles = np.empty((len(time_s), self.chain.n_joints))
        for k in range(len(time_s)):
            previous = self.solve(
                sole_position_in_body[k], sole_rotation_in_body[k], previous, float(time_s[k])
            )
            angles[k] = previous
        return angles


def make_leg_ik(robot: RobotModel, side: str) -> LegIK:
    """The closed-form solver if the leg's geometry allows it, else the numeric one.

    Args:
        robot: The loaded robot.
        side: ``left`` or ``right``.

    Returns:
        A solver for that leg.
    """
    # Imported here: both solver modules import this one for the base class.
    from .analytic import AnalyticLegIK
    from .numeric import NumericLegIK

    chain = LegChain.from_robot(robot, side)
    if AnalyticLegIK.applies_to(chain):
        return AnalyticLegIK(chain)
    return NumericLegIK(chain, robot)
