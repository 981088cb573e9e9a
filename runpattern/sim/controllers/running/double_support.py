"""Both feet down before the pattern's start time: joint PD plus the planned ground force.

The joints track the IK references (eq. 23), which gives the closed chain of
two planted legs stiffness in its internal motions, and the feedforward
−Jᵀ·W carries the pattern's force M(g + a_ref), split between the feet by the
lever rule on the planned pendulum mass.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.pattern.trajectory import Pattern
from runpattern.side import Side

from .estimate import MeasuredState
from .stance_force import joint_torques_from_wrench

__all__ = ["DoubleSupport"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class DoubleSupport:
    """The legs' torques while both feet are down, before the running starts.

    Attributes:
        pattern: The running pattern (its pendulum mass and acceleration).
        q_ref_rad: Joint position references (T, n) in [rad] on the control grid.
        dq_ref_rad_s: Joint velocity references (T, n) in [rad/s] on the control grid.
        kp_Nm_rad: Joint PD stiffness (n,) in [N·m/rad].
        kv_Nms_rad: Joint PD damping (n,) in [N·m·s/rad].
        legs: Each leg's joint indices (left, right) into the references' joint order.
        mass_kg: The robot's total mass in [kg].
        gravity_m_s2: Gravity's magnitude in [m/s²].
        dt_s: Control step in [s], the references' period.
    """

    pattern: Pattern
    q_ref_rad: FloatArray
    dq_ref_rad_s: FloatArray
    kp_Nm_rad: FloatArray
    kv_Nms_rad: FloatArray
    legs: tuple[NDArray[np.int64], ...]
    mass_kg: float
    gravity_m_s2: float
    dt_s: float

    def torques(
        self, t: float, state: MeasuredState, q: FloatArray, dq: FloatArray, tau: FloatArray
    ) -> None:
        """Write both legs' joint torques in [N·m] at time t [s] into ``tau`` (n,).

        Args:
            t: Time in [s].
            state: The measured state.
            q: Joint positions (n,) in [rad].
            dq: Joint velocities (n,) in [rad/s].
            tau: Joint torques (n,) in [N·m]; the legs' entries are overwritten.
        """
        k = min(round(t / self.dt_s), self.q_ref_rad.shape[0] - 1)
        j = min(round(t / self.pattern.dt_s), self.pattern.n_samples - 1)
        gravity = np.array([0.0, 0.0, self.gravity_m_s2])
        total = self.mass_kg * (self.pattern.mass_acceleration_in_world[j] + gravity)
        y_left, y_right = state.sole_position_in_world[:, 1]
        com_y = self.pattern.mass_position_in_world[j, 1]
        left = float(np.clip((com_y - y_right) / (y_left - y_right), 0.0, 1.0))
        for side, share in ((Side.LEFT, left), (Side.RIGHT, 1.0 - left)):
            leg = side.index
            indices = self.legs[leg]
            wrench = np.concatenate((share * total, np.zeros(3)))
            tau[indices] = (
                self.kp_Nm_rad[indices] * (self.q_ref_rad[k, indices] - q[indices])
                + self.kv_Nms_rad[indices] * (self.dq_ref_rad_s[k, indices] - dq[indices])
                + joint_torques_from_wrench(state.leg_jacobians[leg], wrench)
                + state.gravity_torques_Nm[indices]
            )
