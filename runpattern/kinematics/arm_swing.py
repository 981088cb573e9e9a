"""Arm swing (eq. 24): the wrist's fore-aft displacement from one swing joint.

Kajita et al. swing each wrist against the foot of the same side,
x_wrist = k_arm · x_foot, both measured along the running direction relative to
the waist (eq. 24). The pattern supplies that displacement per sample
(``left_wrist_x_in_waist``, ``right_wrist_x_in_waist``); here it is taken as the
wrist's displacement from its nominal place, so a zero displacement leaves the
arm in its nominal pose.

Choice made: a 1-D closed-form solve on the arm's first swing joint, every other
arm joint held at its nominal angle (``nominal_rad`` of the description, e.g. a
bent elbow). Turning by θ about that joint's axis ω through point r moves the
wrist w to r + u∥ + u⊥ cos θ + (ω × u⊥) sin θ with u = w − r split along and
across ω, so its x is c₀ + a cos θ + b sin θ and the target x gives θ in closed
form (two roots; the one nearer the nominal angle is kept). It is exact for any
axis direction, so it needs no sagittal-plane assumption; the wrist's y and z
follow from the rotation and are not controlled.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import ReachError
from runpattern.robot.model import IDENTITY_QUATERNION_XYZW, RobotModel

__all__ = ["ARM_REACH_FRACTION", "ARM_TABLE_SIZE", "ArmSwing", "ArmSwingTable"]

FloatArray = NDArray[np.float64]

#: The running direction (world and upright-body x axis).
_FORWARD = np.array([1.0, 0.0, 0.0])

ARM_REACH_FRACTION = 0.95
"""Share of the arm's swing radius that eq. 24's wrist displacement is clipped to."""

ARM_TABLE_SIZE = 401
"""Samples of the tabulated eq. 24 swing angle over the arm's reach."""


@dataclass(frozen=True)
class ArmSwing:
    """Swing geometry of one arm at its nominal pose, in the upright body frame.

    Attributes:
        side: ``left`` or ``right``.
        limb: Name used in errors, e.g. ``left_arm``.
        joint_index: Index of the swing joint among the robot's actuated joints.
        nominal_angle_rad: The swing joint's nominal angle, in [rad].
        axis_in_body: Its unit axis (3,).
        point_in_body: A point on its axis (3,) in [m].
        wrist_in_body: The wrist at the nominal pose (3,) in [m].
    """

    side: str
    limb: str
    joint_index: int
    nominal_angle_rad: float
    axis_in_body: FloatArray
    point_in_body: FloatArray
    wrist_in_body: FloatArray

    @classmethod
    def from_robot(cls, robot: RobotModel, side: str, nominal_rad: FloatArray) -> ArmSwing:
        """Read the swing geometry of one arm.

        Args:
            robot: The loaded robot (with arms).
            side: ``left`` or ``right``.
            nominal_rad: Every actuated joint's nominal angle (n_joints,) in [rad].

        Returns:
            The arm's swing geometry.
        """
        arm = robot.arm(side)
        q = robot.q_from(np.zeros(3), IDENTITY_QUATERNION_XYZW, nominal_rad)
        axis = robot.joint_axis(q, arm.swing_joint_names[0])
        index = robot.joint_index(arm.swing_joint_names[0])
        return cls(
            side=side,
            limb=arm.limb,
            joint_index=index,
            nominal_angle_rad=float(nominal_rad[index]),
            axis_in_body=axis.direction_in_world,
            point_in_body=axis.origin_in_world,
            wrist_in_body=robot.frame_pose(q, arm.wrist.name).position_in_world,
        )

    def swing_angles_rad(
        self, wrist_x_displacement_m: FloatArray, time_s: FloatArray
    ) -> FloatArray:
        """Swing-joint angles giving the wrist's fore-aft displacements.

        Args:
            wrist_x_displacement_m: Wanted wrist x displacement from nominal, relative
                to the waist, (N,) in [m].
            time_s: Sample times (N,) in [s], for the error message.

        Returns:
            Swing-joint angles (N,) in [rad].

        Raises:
            ReachError: A displacement exceeds what turning this joint can give.
        """
        u = self.wrist_in_body - self.point_in_body
        u_along = self.axis_in_body * (self.axis_in_body @ u)
        u_across = u - u_along
        a = float(u_across @ _FORWARD)
        b = float(np.cross(self.axis_in_body, u_across) @ _FORWARD)
        radius = float(np.hypot(a, b))
        # x(θ) − x(0) = a (cos θ − 1) + b sin θ = d  ⇔  a cos θ + b sin θ = d + a.
        wanted = np.asarray(wrist_x_displacement_m, dtype=float) + a
        excess = np.abs(wanted) - radius
        if np.any(excess > 0.0):
            k = int(np.argmax(excess > 0.0))
            raise ReachError(float(time_s[k]), self.limb, float(excess[k]), "arm swing")
        phase = np.arctan2(b, a)
        spread = np.arccos(np.clip(wanted / radius, -1.0, 1.0))
        roots = np.stack([phase + spread, phase - spread])
        roots = (roots + np.pi) % (2.0 * np.pi) - np.pi
        nearest = roots[np.argmin(np.abs(roots), axis=0), np.arange(roots.shape[1])]
        return self.nominal_angle_rad + nearest


@dataclass(frozen=True)
class ArmSwingTable:
    """Eq. 24's swing-joint angle per wrist displacement, tabulated once (a controller's lookup).

    Attributes:
        nominal_rad: The swing joint's nominal angle in [rad].
        displacement_m: Wrist x displacements (k,) in [m], increasing, within reach.
        angle_rad_table: Swing-joint angles for them (k,) in [rad].
    """

    nominal_rad: float
    displacement_m: FloatArray
    angle_rad_table: FloatArray

    @classmethod
    def from_arm(cls, arm: ArmSwing) -> ArmSwingTable:
        """Tabulate :meth:`ArmSwing.swing_angles_rad` over ARM_REACH_FRACTION of the reach."""
        u = arm.wrist_in_body - arm.point_in_body
        across = u - arm.axis_in_body * (arm.axis_in_body @ u)
        # Reachable while |d + a| ≤ the x extent of the wrist's circle, hypot(a, b) of
        # swing_angles_rad: the lever's length times the share of x across the axis
        # (the lever's length alone for an axis across x; for a tilted one, Romeo's
        # shoulder pitch with x share 0.42, the lever's length reached past it).
        a = float(across[0])
        axis_x = float(arm.axis_in_body[0])
        radius = float(np.linalg.norm(across)) * float(np.sqrt(1.0 - axis_x * axis_x))
        grid = np.linspace(
            -ARM_REACH_FRACTION * radius - a, ARM_REACH_FRACTION * radius - a, ARM_TABLE_SIZE
        )
        angles = arm.swing_angles_rad(grid, np.zeros(ARM_TABLE_SIZE))
        return cls(arm.nominal_angle_rad, grid, angles)

    def angle_rad(self, wrist_x_m: float) -> float:
        """Swing-joint angle in [rad] for a wrist displacement in [m], clipped to the reach."""
        return float(np.interp(wrist_x_m, self.displacement_m, self.angle_rad_table))

    def rate_rad_per_m(self, wrist_x_m: float) -> float:
        """dθ/dx in [rad/m] of the tabulated angle at a wrist displacement; 0 beyond the reach."""
        if not self.displacement_m[0] <= wrist_x_m <= self.displacement_m[-1]:
            return 0.0
        return float(np.interp(wrist_x_m, self.displacement_m, self._slope_rad_per_m))

    @cached_property
    def _slope_rad_per_m(self) -> FloatArray:
        """dθ/dx of the table (k,) in [rad/m], computed once (the controller asks every step)."""
        return np.asarray(np.gradient(self.angle_rad_table, self.displacement_m), dtype=float)
