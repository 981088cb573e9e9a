"""Whole-body joint references from a running pattern.

Kajita et al. track joint references by PD (eq. 23), the references coming from
inverse kinematics of the pattern, with the whole-body centre of mass taken as
the pendulum mass (sec. 3.1). Here, for every sample:

* the trunk (body frame) stays upright and unrotated;
* each sole stays flat (its orientation at zero leg angles) with its centre on
  the pattern's foot position;
* each arm swings against the same-side foot (eq. 24, :mod:`.arm_swing`);
* the body position is iterated until the WHOLE-BODY centre of mass, not the
  body origin, sits at the pattern's mass position, raised by the description's
  ``pendulum.height_offset_m``: guess the body, solve both legs, compute the CoM,
  move the body by the CoM error, repeat until the error is below
  :data:`COM_TOLERANCE_M`. Moving the body with the legs' angles frozen would move
  the CoM by exactly the same amount; the legs' re-solve changes it by less (the
  legs stay on the ground), so the plain iteration contracts. The step is scaled
  by a Broyden estimate of d(CoM)/d(body), which brings it from about ten
  iterations per sample to about three.

Joint rates are central finite differences of the angles on the pattern's
uniform grid (second order at the ends too), consistent with the angles.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import KinematicsError
from runpattern.pattern.trajectory import Pattern
from runpattern.robot.description import SIDES
from runpattern.robot.model import IDENTITY_QUATERNION_XYZW, RobotModel

from .arm_swing import ArmSwing
from .leg_ik import LegIK, make_leg_ik

__all__ = [
    "COM_TOLERANCE_M",
    "JointTrajectory",
    "WholeBodyKinematics",
    "check_joint_limits",
    "solve_whole_body",
]

FloatArray = NDArray[np.float64]

#: CoM position error at which the body-position iteration stops, in [m].
COM_TOLERANCE_M = 1e-9
#: Body-position iterations per sample before giving up.
MAX_COM_ITERATIONS = 50
#: Smallest body step used to refine the CoM sensitivity, in [m]; below it the
#: CoM change is mostly round-off.
BROYDEN_MIN_STEP_M = 1e-7
#: Samples between progress callbacks of :meth:`WholeBodyKinematics.solve`.
PROGRESS_EVERY = 250
#: Round-off allowed beyond a joint limit, in [rad].
LIMIT_ROUNDOFF_RAD = 1e-9


@dataclass(frozen=True)
class JointTrajectory:
    """Joint references and base motion realising a pattern on a robot.

    Attributes:
        time_s: Sample times (N,) in [s].
        joint_names: Actuated joints, in pinocchio order (columns of the arrays).
        q_ref_rad: Reference angles (N, n_joints) in [rad].
        dq_ref_rad_s: Reference rates (N, n_joints) in [rad/s].
        base_position_in_world: Body-frame origin (N, 3) in [m].
        base_velocity_in_world: Its velocity (N, 3) in [m/s].
        base_quaternion_xyzw: Body orientation (N, 4), unit quaternions (x, y, z, w).
        com_target_in_world: Whole-body CoM asked for (N, 3) in [m].
        com_error_m: |achieved − asked| whole-body CoM per sample (N,) in [m].
    """

    time_s: FloatArray
    joint_names: tuple[str, ...]
    q_ref_rad: FloatArray
    dq_ref_rad_s: FloatArray
    base_position_in_world: FloatArray
    base_velocity_in_world: FloatArray
    base_quaternion_xyzw: FloatArray
    com_target_in_world: FloatArray
    com_error_m: FloatArray

    def configuration(self, k: int) -> FloatArray:
        """Pinocchio configuration vector q of sample ``k`` (free-flyer first)."""
        return np.concatenate(
            [self.base_position_in_world[k], self.base_quaternion_xyzw[k], self.q_ref_rad[k]]
        )


@dataclass(frozen=True)
class _SampleTarget:
    """What one sample asks: whole-body CoM, sole centres, and the angles to stay near."""

    time_s: float
    com_in_world: FloatArray
    feet_in_world: tuple[FloatArray, FloatArray]
    reference_rad: FloatArray | None


class WholeBodyKinematics:
    """Leg and arm solvers of one robot, reusable across patterns.

    Attributes:
        robot: The loaded robot.
        legs: Leg IK per side, in :data:`~runpattern.robot.description.SIDES` order.
        arms: Arm swing per side, or empty for a robot without arms.
        nominal_rad: Angles of the joints the pattern does not drive (n_joints,) in [rad].
    """

    def __init__(self, robot: RobotModel) -> None:
        """Build the solvers.

        Args:
            robot: The loaded robot.
        """
        self.robot = robot
        self.nominal_rad = _nominal_angles(robot)
        self._sensitivity = np.eye(3)
        self.legs: tuple[LegIK, ...] = tuple(make_leg_ik(robot, side) for side in SIDES)
        self.arms: tuple[ArmSwing, ...] = ()
        if robot.description.arms is not None:
            self.arms = tuple(ArmSwing.from_robot(robot, s, self.nominal_rad) for s in SIDES)

    def solve(
        self,
        pattern: Pattern,
        tol_m: float = COM_TOLERANCE_M,
        check_limits: bool = True,
        progress: Callable[[float, float], None] | None = None,
    ) -> JointTrajectory:
        """Joint references for a pattern.

        Args:
            pattern: The running (or walking) pattern.
            tol_m: Whole-body CoM error at which to stop iterating, in [m].
            check_limits: Whether to check every joint's position limits.
            progress: Called as progress(t_s, duration_s) every PROGRESS_EVERY samples.

        Returns:
            The references.

        Raises:
            ReachError: A limb cannot reach its target (time, limb, excess named).
            KinematicsError: The CoM iteration does not converge, or a joint leaves
                its limits (joint, time and value named).
        """
        self._sensitivity = np.eye(3)
        time_s = pattern.time_s
        com_target = pattern.mass_position_in_world.copy()
        com_target[:, 2] += self.robot.description.pendulum.height_offset_m
        angles = np.tile(self.nominal_rad, (pattern.n_samples, 1))
        self._swing_arms(pattern, angles)
        feet = (pattern.left_foot_position_in_world, pattern.right_foot_position_in_world)
        base = np.empty((pattern.n_samples, 3))
        error = np.empty(pattern.n_samples)
        offset = self._neutral_com_offset()
        for k in range(pattern.n_samples):
            target = _SampleTarget(
                time_s=float(time_s[k]),
                com_in_world=com_target[k],
                feet_in_world=(feet[0][k], feet[1][k]),
                reference_rad=angles[k - 1] if k > 0 else None,
            )
            base[k], error[k] = self._place_body(target, com_target[k] - offset, angles[k], tol_m)
            offset = com_target[k] - base[k]
            if progress is not None and k % PROGRESS_EVERY == 0:
                progress(float(time_s[k]), float(time_s[-1]))
        trajectory = _assemble(self.robot, time_s, angles, base, com_target, error)
        if check_limits:
            check_joint_limits(trajectory, self.robot)
        return trajectory

    def _neutral_com_offset(self) -> FloatArray:
        """CoM minus body origin with the legs at their IK seed (knees bent)."""
        angles = self.nominal_rad.copy()
        for leg in self.legs:
            angles[list(leg.chain.joint_indices)] = leg.chain.seed_rad
        q = self.robot.q_from(np.zeros(3), IDENTITY_QUATERNION_XYZW, angles)
        return self.robot.com_in_world(q)

    def _swing_arms(self, pattern: Pattern, angles: FloatArray) -> None:
        if not self.arms:
            return  # a robot without arms: nothing swings
        wrist_x = (pattern.left_wrist_x_in_waist, pattern.right_wrist_x_in_waist)
        for arm, displacement in zip(self.arms, wrist_x, strict=True):
            angles[:, arm.joint_index] = arm.swing_angles_rad(displacement, pattern.time_s)

    def _place_body(
        self, target: _SampleTarget, base_guess: FloatArray, angles: FloatArray, tol_m: float
    ) -> tuple[FloatArray, float]:
        """Iterate the body position of one sample; fills the legs' entries of ``angles``.

        Quasi-Newton (Broyden): the sensitivity d(CoM)/d(body position), legs
        re-solved, starts at the identity and is refined from each step; it is kept
        from sample to sample.

        Returns:
            The body position (3,) in [m] and the remaining CoM error in [m].
        """
        base = base_guess.copy()
        com = self._com_with_legs(target, base, angles)
        error_m = float("inf")
        for _ in range(MAX_COM_ITERATIONS):
            com_error = target.com_in_world - com
            error_m = float(np.linalg.norm(com_error))
            if error_m < tol_m:
                return base, error_m
            step = np.asarray(np.linalg.solve(self._sensitivity, com_error), dtype=np.float64)
            base = base + step
            new_com = self._com_with_legs(target, base, angles)
            self._update_sensitivity(step, new_com - com, error_m, target.com_in_world - new_com)
            com = new_com
        raise KinematicsError(
            f"whole-body CoM did not converge at t = {target.time_s:.4f} s: error "
            f"{error_m:.3e} m after {MAX_COM_ITERATIONS} iterations"
        )

    def _com_with_legs(
        self, target: _SampleTarget, base: FloatArray, angles: FloatArray
    ) -> FloatArray:
        """Whole-body CoM with the body at ``base`` and both legs solved (into ``angles``)."""
        for leg, foot in zip(self.legs, target.feet_in_world, strict=True):
            indices = list(leg.chain.joint_indices)
            previous = target.reference_rad
            reference = leg.chain.seed_rad if previous is None else previous[indices]
            angles[indices] = leg.solve(
                foot - base, leg.chain.sole_rotation_in_body, reference, target.time_s
            )
        q = self.robot.q_from(base, IDENTITY_QUATERNION_XYZW, angles)
        return self.robot.com_in_world(q)

    def _update_sensitivity(
        self, step: FloatArray, com_change: FloatArray, old_error_m: float, new_error: FloatArray
    ) -> None:
        """Broyden update of d(CoM)/d(body); back to the identity if a step did not help."""
        if float(np.linalg.norm(new_error)) >= old_error_m:
            self._sensitivity = np.eye(3)
            return
        step_sq = float(step @ step)
        if step_sq > BROYDEN_MIN_STEP_M**2:
            residual = com_change - self._sensitivity @ step
            self._sensitivity = self._sensitivity + np.outer(residual, step) / step_sq


def solve_whole_body(
    pattern: Pattern, robot: RobotModel, tol_m: float = COM_TOLERANCE_M
) -> JointTrajectory:
    """Joint references for a pattern; see :meth:`WholeBodyKinematics.solve`."""
    return WholeBodyKinematics(robot).solve(pattern, tol_m)


def check_joint_limits(trajectory: JointTrajectory, robot: RobotModel) -> None:
    """Raise if any reference angle leaves its joint's position limits.

    Args:
        trajectory: The references.
        robot: The robot they are for.

    Raises:
        KinematicsError: Naming the first joint out of limits, the time and the value.
    """
    lower = robot.lower_limits_rad - LIMIT_ROUNDOFF_RAD
    upper = robot.upper_limits_rad + LIMIT_ROUNDOFF_RAD
    outside = (trajectory.q_ref_rad < lower) | (trajectory.q_ref_rad > upper)
    if not np.any(outside):
        return
    k, j = (int(i[0]) for i in np.nonzero(outside))
    raise KinematicsError(
        f"joint {trajectory.joint_names[j]!r} at t = {trajectory.time_s[k]:.4f} s: "
        f"{trajectory.q_ref_rad[k, j]:.4f} rad is outside its limits "
        f"[{robot.lower_limits_rad[j]:.4f}, {robot.upper_limits_rad[j]:.4f}] rad"
    )


def _nominal_angles(robot: RobotModel) -> FloatArray:
    """Neutral angles (0, moved into limits) with the arms' ``nominal_rad`` applied."""
    angles = robot.neutral_joint_angles_rad()
    for arm in robot.description.arms or ():
        for name, value in arm.nominal_rad.items():
            angles[robot.joint_index(name)] = value
    return angles


def _assemble(
    robot: RobotModel,
    time_s: FloatArray,
    angles: FloatArray,
    base: FloatArray,
    com_target: FloatArray,
    error: FloatArray,
) -> JointTrajectory:
    # Second-order differences everywhere, so dq is consistent with q to O(dt²).
    return JointTrajectory(
        time_s=time_s.copy(),
        joint_names=robot.joint_names,
        q_ref_rad=angles,
        dq_ref_rad_s=np.gradient(angles, time_s, axis=0, edge_order=2),
        base_position_in_world=base,
        base_velocity_in_world=np.gradient(base, time_s, axis=0, edge_order=2),
        base_quaternion_xyzw=np.tile(IDENTITY_QUATERNION_XYZW, (len(time_s), 1)),
        com_target_in_world=com_target,
        com_error_m=error,
    )
