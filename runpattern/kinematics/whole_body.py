"""Whole-body joint references from a running pattern.

Kajita et al. track joint references by PD (eq. 23), the references coming from
inverse kinematics of the pattern, with the whole-body centre of mass taken as
the pendulum mass (sec. 3.1). Here, for every sample:

* the trunk (body frame) stays upright and unrotated;
* each sole stays flat (its orientation at zero leg angles) with its centre on
  the pattern's foot position, except a swing foot whose flat sole would ask
  its ankle pitch beyond a limit: that ankle stops at the limit and the foot
  turns with the shank about the ankle-pitch axis (the sole's centre then
  leaves the pattern's foot position by the turn; the rest of the leg is
  unchanged). A flat sole asks the ankle pitch for the shank's whole lean, and
  lifting a foot bends the knee and leans the shank further: iCub's ±35° ankle
  pitch cannot hold a flat swing foot 5 cm up (it would need 46°). A foot on
  the ground is never turned; its limits are checked as every joint's are.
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

Two implementations of that iteration:

* :meth:`WholeBodyKinematics.solve`, batched: every sample iterates at once, on
  arrays (closed-form legs on N poses, the CoM of N configurations by
  :class:`~.centre_of_mass.BatchCentreOfMass`, one Broyden estimate per sample,
  each starting at the identity and the body guessed from the CoM offset of the
  legs' seed). Samples leave the iteration as they converge. During the
  iteration a leg pose out of reach is clamped (its shortfall kept), so a poor
  first guess cannot stop it; a sample still out of reach at its final body
  position raises the ReachError the per-sample path raises. The closed form's
  branch is the one nearest the seed at the first evaluation and nearest the
  sample's own previous angles after; a numeric leg warm-starts from the sample
  before at the first evaluation and from its own previous angles after.
* :meth:`WholeBodyKinematics.solve_per_sample`, the reference: one sample after
  the other, the body guessed from the previous sample's CoM offset, the
  Broyden estimate kept from sample to sample, each leg branch nearest the
  previous sample's angles.

Both stop at the same CoM tolerance, so they agree to it (angles to about
10 rad/m times the tolerance; tested at 1e-9 rad with a 1e-12 m tolerance).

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
from runpattern.robot.roles import find_joint_roles

from .arm_swing import ArmSwing
from .centre_of_mass import BatchCentreOfMass
from .leg_ik import LegChain, LegIK, ReachShortfall, make_leg_ik

__all__ = [
    "COM_TOLERANCE_M",
    "HELD_JOINT_LIMIT_MARGIN_RAD",
    "JointTrajectory",
    "SwingAnkle",
    "WholeBodyKinematics",
    "check_joint_limits",
    "solve_whole_body",
]

HELD_JOINT_LIMIT_MARGIN_RAD = 0.1
"""Least distance in [rad] of a held joint's reference (arms, trunk) from its limits."""

FloatArray = NDArray[np.float64]
IndexArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

#: CoM position error at which the body-position iteration stops, in [m].
COM_TOLERANCE_M = 1e-9
#: Body-position iterations per sample before giving up.
MAX_COM_ITERATIONS = 50
#: Smallest body step used to refine the CoM sensitivity, in [m]; below it the
#: CoM change is mostly round-off.
BROYDEN_MIN_STEP_M = 1e-7
#: Samples between progress callbacks of :meth:`WholeBodyKinematics.solve_per_sample`.
PROGRESS_EVERY = 250
#: Samples between those :meth:`WholeBodyKinematics.solve` iterates first, to start
#: every other sample from their interpolated solution.
COARSE_STRIDE = 10
#: Body displacement of the finite differences giving d(CoM)/d(body), in [m].
JACOBIAN_STEP_M = 1e-6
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
    swing: tuple[bool, bool] = (False, False)


class WholeBodyKinematics:
    """Leg and arm solvers of one robot, reusable across patterns.

    Attributes:
        robot: The loaded robot.
        legs: Leg IK per side, in :data:`~runpattern.robot.description.SIDES` order.
        mass: The robot's mass distribution, for the CoM of many configurations.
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
        roles = find_joint_roles(robot)
        self.swing_ankles: tuple[SwingAnkle, ...] = tuple(
            SwingAnkle.of_leg(robot, leg.chain, roles.joint_of(leg.chain.side, "ankle_pitch"))
            for leg in self.legs
        )
        self.mass = BatchCentreOfMass(robot)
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
        """Joint references for a pattern, every sample at once.

        Args:
            pattern: The running (or walking) pattern.
            tol_m: Whole-body CoM error at which to stop iterating, in [m].
            check_limits: Whether to check every joint's position limits.
            progress: Called as progress(t_s, duration_s) after each iteration, t_s
                the time up to which every sample has converged.

        Returns:
            The references.

        Raises:
            ReachError: A limb cannot reach its target (time, limb, excess named).
            KinematicsError: The CoM iteration does not converge, or a joint leaves
                its limits (joint, time and value named).
        """
        time_s = pattern.time_s
        n_samples = pattern.n_samples
        com_target, angles = self._start(pattern)
        self._swing_arms(pattern, angles)
        feet = (pattern.left_foot_position_in_world, pattern.right_foot_position_in_world)
        swing = (~pattern.contact_left, ~pattern.contact_right)
        base_guess = com_target - self._neutral_com_offset()
        leg_guess = None
        sensitivity_guess = None
        coarse = _coarse_samples(n_samples)
        if coarse is not None:
            # Every COARSE_STRIDE-th sample first; their CoM offsets and leg angles,
            # interpolated in time, start every sample close to its solution.
            rough = _BatchPlacement(
                self,
                time_s[coarse],
                com_target[coarse],
                (feet[0][coarse], feet[1][coarse]),
                angles[coarse],
                (swing[0][coarse], swing[1][coarse]),
            )
            rough_base, _ = rough.iterate(base_guess[coarse], tol_m, None, None)
            nearest = np.minimum(np.searchsorted(coarse, np.arange(n_samples)), len(coarse) - 1)
            sensitivity_guess = rough.com_jacobian(rough_base)[nearest]
            base_guess = com_target - _interpolate(
                time_s, time_s[coarse], com_target[coarse] - rough_base
            )
            leg_guess = _interpolate(time_s, time_s[coarse], rough.angles)
        placement = _BatchPlacement(self, time_s, com_target, feet, angles, swing)
        base, error = placement.iterate(base_guess, tol_m, leg_guess, progress, sensitivity_guess)
        placement.raise_first_failure(error, tol_m)
        trajectory = _assemble(self.robot, time_s, placement.angles, base, com_target, error)
        if check_limits:
            check_joint_limits(trajectory, self.robot)
        return trajectory

    def solve_per_sample(
        self,
        pattern: Pattern,
        tol_m: float = COM_TOLERANCE_M,
        check_limits: bool = True,
        progress: Callable[[float, float], None] | None = None,
    ) -> JointTrajectory:
        """Joint references for a pattern, one sample after the other (the reference path).

        Slower than :meth:`solve` (a Python loop over the samples); kept as its
        reference and for the benchmark.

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
        com_target, angles = self._start(pattern)
        self._swing_arms(pattern, angles)
        feet = (pattern.left_foot_position_in_world, pattern.right_foot_position_in_world)
        swing = (~pattern.contact_left, ~pattern.contact_right)
        base = np.empty((pattern.n_samples, 3))
        error = np.empty(pattern.n_samples)
        offset = self._neutral_com_offset()
        for k in range(pattern.n_samples):
            target = _SampleTarget(
                time_s=float(time_s[k]),
                com_in_world=com_target[k],
                feet_in_world=(feet[0][k], feet[1][k]),
                reference_rad=angles[k - 1] if k > 0 else None,
                swing=(bool(swing[0][k]), bool(swing[1][k])),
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

    def _start(self, pattern: Pattern) -> tuple[FloatArray, FloatArray]:
        """The whole-body CoM targets (N, 3) [m] and every sample at the held angles (N, n)."""
        com_target = pattern.mass_position_in_world.copy()
        com_target[:, 2] += self.robot.description.pendulum.height_offset_m
        return com_target, np.tile(self.nominal_rad, (pattern.n_samples, 1))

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
        legs = zip(self.legs, self.swing_ankles, target.feet_in_world, target.swing, strict=True)
        for leg, ankle, foot, swinging in legs:
            indices = list(leg.chain.joint_indices)
            previous = target.reference_rad
            reference = leg.chain.seed_rad if previous is None else previous[indices]
            angles[indices] = leg.solve(
                foot - base, leg.chain.sole_rotation_in_body, reference, target.time_s
            )
            if swinging:
                angles[ankle.joint_index] = ankle.clamp(angles[ankle.joint_index])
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


@dataclass(frozen=True)
class SwingAnkle:
    """The ankle-pitch limits a swing foot's turn stops at (module docstring).

    Turning the ankle-pitch joint alone turns the foot about that joint's axis
    and moves nothing above it, so clamping its angle is the swing foot's turn.

    Attributes:
        joint_index: The ankle-pitch joint's index among the actuated joints.
        lower_rad: Its lower position limit, in [rad].
        upper_rad: Its upper position limit, in [rad].
    """

    joint_index: int
    lower_rad: float
    upper_rad: float

    @classmethod
    def of_leg(cls, robot: RobotModel, chain: LegChain, joint_name: str) -> SwingAnkle:
        """The ankle-pitch joint ``joint_name`` of ``chain`` with its limits.

        Raises:
            KinematicsError: ``joint_name`` is not one of the chain's joints.
        """
        if joint_name not in chain.joint_names:
            raise KinematicsError(
                f"{chain.limb}: its ankle pitch {joint_name!r} is not a leg joint"
            )
        index = robot.joint_index(joint_name)
        return cls(
            index, float(robot.lower_limits_rad[index]), float(robot.upper_limits_rad[index])
        )

    def clamp(self, angle_rad: FloatArray) -> FloatArray:
        """The ankle-pitch angles (any shape) in [rad], held within the limits."""
        return np.asarray(np.clip(angle_rad, self.lower_rad, self.upper_rad), dtype=np.float64)


class _BatchPlacement:
    """The body-position iteration of every sample at once (see :meth:`solve`).

    Attributes:
        angles: Every sample's joint angles (N, n_joints) in [rad]: the arms' already
            set, the legs' filled in by the iteration.
        sensitivity: Each sample's estimate of d(CoM)/d(body) (N, 3, 3), once iterated.
    """

    def __init__(
        self,
        kinematics: WholeBodyKinematics,
        time_s: FloatArray,
        com_target: FloatArray,
        feet_in_world: tuple[FloatArray, FloatArray],
        angles: FloatArray,
        swing: tuple[BoolArray, BoolArray],
    ) -> None:
        self._kinematics = kinematics
        self._swing = swing
        self._time_s = time_s
        self._target = com_target
        self._feet = feet_in_world
        self.angles = angles
        mass = kinematics.mass
        self._leg_joints = [list(leg.chain.joint_indices) for leg in kinematics.legs]
        leg_roots = [kinematics.robot.joint_id(leg.chain.joint_names[0]) for leg in kinematics.legs]
        self._moving_bodies = mass.subtree(leg_roots)
        fixed = [
            j for j in range(2, kinematics.robot.model.njoints) if j not in self._moving_bodies
        ]
        # The trunk and arms do not move with the body's position: their part once.
        self._fixed_moment = mass.mass_moment_in_body(angles, fixed, include_root=True)
        # Each leg's shortfall at each sample's latest solve (see ReachShortfall).
        n_legs = len(kinematics.legs)
        self._excess_m = np.zeros((n_legs, len(time_s)))
        self._detail_index = np.zeros((n_legs, len(time_s)), dtype=np.int64)
        self._details: list[tuple[str, ...]] = [("",)] * n_legs
        self.sensitivity = np.tile(np.eye(3), (len(time_s), 1, 1))

    def _com(self, rows: IndexArray, base: FloatArray, first: bool) -> FloatArray:
        """Whole-body CoM (len(rows), 3) of samples ``rows`` with the body at ``base``.

        Solves both legs (into :attr:`angles`), clamped where out of reach.
        """
        kinematics = self._kinematics
        angles = self.angles[rows]
        for i, (leg, foot) in enumerate(zip(kinematics.legs, self._feet, strict=True)):
            joints = self._leg_joints[i]
            reference = None if first else angles[:, joints]
            leg_angles, shortfall = leg.solve_batch_clamped(
                self._time_s[rows], foot[rows] - base, leg.chain.sole_rotation_in_body, reference
            )
            angles[:, joints] = leg_angles
            ankle = kinematics.swing_ankles[i]
            swinging = self._swing[i][rows]
            angles[swinging, ankle.joint_index] = ankle.clamp(angles[swinging, ankle.joint_index])
            self._excess_m[i, rows] = shortfall.excess_m
            self._detail_index[i, rows] = shortfall.detail_index
            self._details[i] = shortfall.details
        self.angles[rows] = angles
        moment = self._fixed_moment[rows] + kinematics.mass.mass_moment_in_body(
            angles, self._moving_bodies, include_root=False
        )
        return np.asarray(base + moment / kinematics.mass.total_mass_kg, dtype=np.float64)

    def com_jacobian(self, base: FloatArray) -> FloatArray:
        """d(CoM)/d(body), legs re-solved, by forward differences (N, 3, 3).

        Leaves :attr:`angles` as solved at ``base`` itself.
        """
        rows = np.arange(len(base))
        jacobian = np.empty((len(base), 3, 3))
        for axis in range(3):
            moved = base.copy()
            moved[:, axis] += JACOBIAN_STEP_M
            jacobian[:, :, axis] = self._com(rows, moved, first=False)
        com = self._com(rows, base, first=False)
        return (jacobian - com[:, :, None]) / JACOBIAN_STEP_M

    def iterate(
        self,
        base_guess: FloatArray,
        tol_m: float,
        leg_guess_rad: FloatArray | None,
        progress: Callable[[float, float], None] | None,
        sensitivity_guess: FloatArray | None = None,
    ) -> tuple[FloatArray, FloatArray]:
        """Quasi-Newton on every sample until each CoM error is below ``tol_m``.

        Args:
            base_guess: Starting body positions (N, 3) in [m].
            tol_m: CoM error at which a sample stops, in [m].
            leg_guess_rad: Joint angles (N, n_joints) in [rad] whose leg columns the
                first leg solve stays near; None: the legs' seed.
            progress: Called after each iteration, as in :meth:`solve`.
            sensitivity_guess: Starting d(CoM)/d(body) per sample (N, 3, 3); None:
                the identity. The final estimates are left in :attr:`sensitivity`.

        Returns:
            The body positions (N, 3) in [m] and the remaining CoM errors (N,) in [m]
            (see :meth:`raise_first_failure` for samples out of reach or unconverged).
        """
        n_samples = len(self._time_s)
        base = base_guess.copy()
        error = np.full(n_samples, np.inf)
        if sensitivity_guess is None:
            sensitivity = np.tile(np.eye(3), (n_samples, 1, 1))
        else:
            sensitivity = sensitivity_guess.copy()
        self.sensitivity = sensitivity
        rows = np.arange(n_samples)
        if leg_guess_rad is not None:
            for joints in self._leg_joints:
                self.angles[:, joints] = leg_guess_rad[:, joints]
        com = self._com(rows, base, first=leg_guess_rad is None)
        for _ in range(MAX_COM_ITERATIONS):
            com_error = self._target[rows] - com
            error[rows] = np.linalg.norm(com_error, axis=1)
            active = error[rows] >= tol_m
            if progress is not None:
                _report_progress(progress, self._time_s, error < tol_m)
            rows, com, com_error = rows[active], com[active], com_error[active]
            if rows.size == 0:
                break
            step = np.asarray(
                np.linalg.solve(sensitivity[rows], com_error[:, :, None])[:, :, 0], dtype=np.float64
            )
            base[rows] += step
            new_com = self._com(rows, base[rows], first=False)
            new_error = self._target[rows] - new_com
            sensitivity[rows] = _broyden_update(
                sensitivity[rows], step, new_com - com, error[rows], new_error
            )
            com = new_com
        return base, error

    def raise_first_failure(self, error: FloatArray, tol_m: float) -> None:
        """Raise for the earliest sample out of reach or not converged, if any.

        Args:
            error: CoM errors (N,) in [m] from :meth:`iterate`.
            tol_m: The tolerance given to it, in [m].

        Raises:
            ReachError: The first sample with a leg out of reach at its final body.
            KinematicsError: The first sample not converged after MAX_COM_ITERATIONS.
        """
        unreachable = self._excess_m > 0.0
        failing = np.flatnonzero(unreachable.any(axis=0) | ~(error < tol_m))
        if failing.size == 0:
            return
        k = int(failing[0])
        time_s = float(self._time_s[k])
        for i, leg in enumerate(self._kinematics.legs):
            if unreachable[i, k]:
                shortfall = ReachShortfall(
                    self._excess_m[i], self._detail_index[i], self._details[i]
                )
                raise shortfall.error(k, time_s, leg.chain.limb)
        raise KinematicsError(
            f"whole-body CoM did not converge at t = {time_s:.4f} s: error "
            f"{error[k]:.3e} m after {MAX_COM_ITERATIONS} iterations"
        )


def _broyden_update(
    sensitivity: FloatArray,
    step: FloatArray,
    com_change: FloatArray,
    old_error_m: FloatArray,
    new_error: FloatArray,
) -> FloatArray:
    """Per-sample Broyden update of d(CoM)/d(body), as ``_update_sensitivity`` makes it.

    Back to the identity where a step did not reduce the error; no update where the
    step is below :data:`BROYDEN_MIN_STEP_M`.
    """
    step_sq = np.sum(step * step, axis=1)
    residual = com_change - np.einsum("nij,nj->ni", sensitivity, step)
    safe_sq = np.where(step_sq > BROYDEN_MIN_STEP_M**2, step_sq, 1.0)
    updated = sensitivity + residual[:, :, None] * step[:, None, :] / safe_sq[:, None, None]
    updated = np.where((step_sq > BROYDEN_MIN_STEP_M**2)[:, None, None], updated, sensitivity)
    helped = np.linalg.norm(new_error, axis=1) < old_error_m
    return np.where(helped[:, None, None], updated, np.eye(3))


def _coarse_samples(n_samples: int) -> IndexArray | None:
    """Every COARSE_STRIDE-th sample and the last, or None for a short pattern."""
    if n_samples < 4 * COARSE_STRIDE:
        return None
    return np.unique(np.append(np.arange(0, n_samples, COARSE_STRIDE), n_samples - 1))


def _interpolate(time_s: FloatArray, known_time_s: FloatArray, known: FloatArray) -> FloatArray:
    """Columns of ``known`` (M, k), given at ``known_time_s``, linearly at ``time_s`` (N, k)."""
    return np.column_stack([np.interp(time_s, known_time_s, column) for column in known.T])


def _report_progress(
    progress: Callable[[float, float], None], time_s: FloatArray, converged: BoolArray
) -> None:
    """progress(t, duration) with t the time up to which every sample has converged."""
    pending = np.flatnonzero(~converged)
    done_until = time_s[pending[0]] if pending.size else time_s[-1]
    progress(float(done_until), float(time_s[-1]))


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
    """Held angles: neutral (0) with the arms' ``nominal_rad``, kept off the joint stops.

    A held joint sits :data:`HELD_JOINT_LIMIT_MARGIN_RAD` inside its limits where
    its range allows (a straight HRP1 elbow at 0 rad rests on its stop otherwise,
    and the stop, not the drive, would carry its load).
    """
    angles = robot.neutral_joint_angles_rad()
    for arm in robot.description.arms or ():
        for name, value in arm.nominal_rad.items():
            angles[robot.joint_index(name)] = value
    lower = robot.lower_limits_rad + HELD_JOINT_LIMIT_MARGIN_RAD
    upper = robot.upper_limits_rad - HELD_JOINT_LIMIT_MARGIN_RAD
    room = lower <= upper
    angles[room] = np.clip(angles[room], lower[room], upper[room])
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
