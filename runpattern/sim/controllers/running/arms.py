"""The arms' counter-swing of the stabilised running controller.

By eq. 24 (wrist x = k_arm · foot x, both relative to the waist, the paper),
looked up in a table tabulated once per run
(:class:`~runpattern.kinematics.arm_swing.ArmSwingTable`), or by shoulder
pitch = gain × (other hip pitch − own hip pitch).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.kinematics.arm_swing import ArmSwingTable

from .estimate import MeasuredState
from .options import ArmSwingMode

__all__ = ["ArmCounterSwing"]

FloatArray = NDArray[np.float64]

HIP_PITCH_IN_LEG = 2
"""Place of the hip pitch joint in a leg's kinematic order (hip yaw, roll, pitch, ...)."""


@dataclass(frozen=True)
class ArmCounterSwing:
    """Swing-joint targets of both arms (left, right).

    Attributes:
        mode: The counter-swing law.
        joints: Index of each arm's swing joint in the controller's joint order.
        tables: Each arm's eq. 24 table.
        k_arm: Eq. 24's gain as applied (the spec's k_arm times its scale).
        hip_gain: Shoulder pitch per hip-pitch difference (dimensionless).
    """

    mode: ArmSwingMode
    joints: tuple[int, ...]
    tables: tuple[ArmSwingTable, ...]
    k_arm: float
    hip_gain: float

    def set_targets(
        self,
        state: MeasuredState,
        q: FloatArray,
        legs: Sequence[NDArray[np.int64]],
        target: FloatArray,
    ) -> None:
        """Write the swing joints' targets in [rad] into ``target`` (joint order).

        Args:
            state: The measured state (sole and base positions).
            q: Joint positions (n,) in [rad].
            legs: Joint indices of the (left, right) leg, in kinematic order.
            target: Joint targets (n,) in [rad], changed in place.
        """
        for leg, (joint, table) in enumerate(zip(self.joints, self.tables, strict=True)):
            if self.mode is ArmSwingMode.EQ24:
                # eq. 24: wrist x = k_arm · foot x, both relative to the waist.
                foot_x = state.sole_position_in_world[leg, 0] - state.base_position_in_world[0]
                target[joint] = table.angle_rad(self.k_arm * foot_x)
            elif self.mode is ArmSwingMode.HIP_DIFFERENCE:
                own = q[legs[leg][HIP_PITCH_IN_LEG]]
                other = q[legs[1 - leg][HIP_PITCH_IN_LEG]]
                target[joint] = table.nominal_rad + self.hip_gain * (other - own)
