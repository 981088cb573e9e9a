"""The landing hold: a landed sole held where it touched down while the stance force ramps in.

At touchdown the swing leg's sole reference is frozen in the world (continuous
with the swing path, which is matched to the ground there). Until the stance
force has ramped in, the leg's torques blend from the swing PD holding that
point to the stance force control. The held point goes on down at the
touchdown speed to ``SOLE_PRESS_M`` below the ground, so the leg keeps the sole
loaded.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from runpattern.side import SIDES

from .estimate import MeasuredState
from .placement import GROUND_HEIGHT_M
from .swing import SOLE_PRESS_M, SwingLeg

__all__ = ["LandingHold"]

FloatArray = NDArray[np.float64]


class LandingHold:
    """Where each leg's landed sole is held, and the swing PD that holds it.

    Args:
        touchdown_vertical_speed_m_s: Speed in [m/s] at which the held point goes on down.
    """

    def __init__(self, touchdown_vertical_speed_m_s: float) -> None:
        self.touchdown_vertical_speed_m_s = touchdown_vertical_speed_m_s
        self._holds = [np.zeros(3) for _ in SIDES]
        self._since_s = [0.0 for _ in SIDES]

    def start(self, leg: int, sole_in_world: FloatArray, t: float) -> None:
        """Hold leg ``leg``'s sole at ``sole_in_world`` (3,) in [m] from time t [s] on."""
        self._holds[leg] = sole_in_world
        self._since_s[leg] = t

    def target_in_world(self, leg: int, t: float) -> FloatArray:
        """The held sole position (3,) in [m] in the world at time t [s]."""
        hold = self._holds[leg].copy()
        depth = self.touchdown_vertical_speed_m_s * (t - self._since_s[leg])
        hold[2] = max(hold[2] - depth, GROUND_HEIGHT_M - SOLE_PRESS_M)
        return hold

    def torques(
        self,
        leg: int,
        swing: SwingLeg,
        sole_rotation_in_body: FloatArray,
        t: float,
        dt_s: float,
        state: MeasuredState,
        q_leg: FloatArray,
        dq_leg: FloatArray,
    ) -> FloatArray:
        """The leg's swing-PD torques (6,) in [N·m] holding its landed sole.

        Args:
            leg: Leg index (0 left, 1 right).
            swing: The leg's swing controller (its IK and PD gains).
            sole_rotation_in_body: The sole orientation (3, 3) at zero joint angles.
            t: Time in [s].
            dt_s: Control step in [s].
            state: The measured state.
            q_leg: The leg's joint positions (6,) in [rad].
            dq_leg: The leg's joint velocities (6,) in [rad/s].
        """
        return swing.torques(
            t,
            dt_s,
            self.target_in_world(leg, t),
            sole_rotation_in_body,
            state.base_position_in_world,
            state.base_rotation_in_world,
            q_leg,
            dq_leg,
        )
