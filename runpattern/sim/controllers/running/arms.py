"""The arms' counter-swing of the stabilised running controller.

By eq. 24 (wrist x = k_arm · foot x, both relative to the waist, the paper),
looked up in a table tabulated once per run
(:class:`~runpattern.kinematics.arm_swing.ArmSwingTable`), or by shoulder
pitch = gain × (other hip pitch − own hip pitch). Each target comes with its
rate, so the controller can feed it forward instead of leaving the PD to chase it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.kinematics.arm_swing import ArmSwingTable

from .estimate import MeasuredState
from .options import ArmSwingMode

__all__ = ["ARM_ACCELERATION_FILTER_S", "ArmCounterSwing", "ArmTarget"]

FloatArray = NDArray[np.float64]

ARM_ACCELERATION_FILTER_S = 0.01
"""Time constant in [s] of the low-pass on the arm targets' differentiated rate."""

HIP_PITCH_IN_LEG = 2
"""Place of the hip pitch joint in a leg's kinematic order (hip yaw, roll, pitch, ...)."""


@dataclass(frozen=True)
class ArmTarget:
    """Target of one arm's swing joint.

    Attributes:
        joint: Index of the joint in the controller's joint order.
        angle_rad: Target angle in [rad].
        rate_rad_s: Its rate in [rad/s] (eq. 24 differentiated along the measured motion).
    """

    joint: int
    angle_rad: float
    rate_rad_s: float


@dataclass(frozen=True)
class ArmCounterSwing:
    """Swing-joint targets of both arms (left, right).

    Attributes:
        mode: The counter-swing law.
        joints: Index of each arm's swing joint in the controller's joint order.
        tables: Each arm's eq. 24 table.
        k_arm: Eq. 24's gain, the spec's ``gait.arm_swing_gain`` (no hidden factor).
        hip_gain: Shoulder pitch per hip-pitch difference (dimensionless).
    """

    mode: ArmSwingMode
    joints: tuple[int, ...]
    tables: tuple[ArmSwingTable, ...]
    k_arm: float
    hip_gain: float

    def targets(
        self,
        state: MeasuredState,
        q: FloatArray,
        dq: FloatArray,
        legs: Sequence[NDArray[np.int64]],
    ) -> list[ArmTarget]:
        """The swing joints' targets and their rates, (left, right).

        Args:
            state: The measured state (sole and base positions and velocities).
            q: Joint positions (n,) in [rad].
            dq: Joint rates (n,) in [rad/s].
            legs: Joint indices of the (left, right) leg, in kinematic order.
        """
        targets = []
        for leg, (joint, table) in enumerate(zip(self.joints, self.tables, strict=True)):
            if self.mode is ArmSwingMode.EQ24:
                # eq. 24: wrist x = k_arm · foot x, both relative to the waist.
                foot_x = state.sole_position_in_world[leg, 0] - state.base_position_in_world[0]
                foot_vx = state.sole_velocity_in_world[leg, 0] - state.base_velocity_in_world[0]
                wrist_x = self.k_arm * foot_x
                rate = table.rate_rad_per_m(wrist_x) * self.k_arm * foot_vx
                targets.append(ArmTarget(joint, table.angle_rad(wrist_x), rate))
            elif self.mode is ArmSwingMode.HIP_DIFFERENCE:
                own, other = legs[leg][HIP_PITCH_IN_LEG], legs[1 - leg][HIP_PITCH_IN_LEG]
                angle = table.nominal_rad + self.hip_gain * (q[other] - q[own])
                rate = self.hip_gain * (dq[other] - dq[own])
                targets.append(ArmTarget(joint, angle, rate))
        return targets
