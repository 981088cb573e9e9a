"""The pattern data object shared by every gait generator (running, walking).

A :class:`Pattern` is a time series sampled on a uniform grid. Frames: the world
frame has x along the running direction, y to the left, z up, origin on the
ground under the starting centre of mass. The "mass" is the paper's pendulum
point mass; its height ``mass_position_in_world[:, 2]`` is the paper's vertical
leg coordinate l (eq. 1), measured from the ground. How that point maps onto a
particular robot's body is the robot description's business
(:mod:`runpattern.robot`), not the pattern's.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["GaitKind", "Pattern", "Phase"]

FloatArray = NDArray[np.float64]


class Phase(enum.IntEnum):
    """Contact phase of a sample; stored as an integer, written by name."""

    DOUBLE_SUPPORT = 0
    RIGHT_SUPPORT = 1
    LEFT_SUPPORT = 2
    FLIGHT = 3

    @property
    def label(self) -> str:
        """Lower-case name used in CSV files and figures, e.g. ``right_support``."""
        return self.name.lower()


class GaitKind(enum.Enum):
    """Which generator produced a pattern."""

    RUN = "run"
    WALK = "walk"


@dataclass(frozen=True)
class Pattern:
    """A centre-of-mass, foot and arm-swing trajectory on a uniform time grid.

    All arrays share the first dimension N (number of samples).

    Attributes:
        kind: Generator that produced the pattern.
        time_s: Sample times in [s], uniform, starting at 0.
        mass_position_in_world: Pendulum-mass position (N, 3) in [m].
        mass_velocity_in_world: Its velocity (N, 3) in [m/s].
        mass_acceleration_in_world: Its acceleration (N, 3) in [m/s^2].
        left_foot_position_in_world: Left sole centre (N, 3) in [m]; z = 0 on the ground.
        right_foot_position_in_world: Right sole centre (N, 3) in [m].
        left_foot_velocity_in_world: Left sole velocity (N, 3) in [m/s].
        right_foot_velocity_in_world: Right sole velocity (N, 3) in [m/s].
        contact_left: Whether the left foot is planned on the ground, (N,) bool.
        contact_right: Whether the right foot is planned on the ground, (N,) bool.
        phase: Planned contact phase per sample, (N,) int values of :class:`Phase`.
        left_wrist_x_in_waist: Planned left wrist x relative to the waist along the
            running direction (eq. 24), (N,) in [m].
        right_wrist_x_in_waist: Same for the right wrist, (N,) in [m].
        target_speed_m_s: Commanded forward speed per sample (the ramp), (N,) in [m/s].
        zmp_reference_in_world: Planned ZMP (N, 2) in [m] for ZMP-based gaits, else None.
    """

    kind: GaitKind
    time_s: FloatArray
    mass_position_in_world: FloatArray
    mass_velocity_in_world: FloatArray
    mass_acceleration_in_world: FloatArray
    left_foot_position_in_world: FloatArray
    right_foot_position_in_world: FloatArray
    left_foot_velocity_in_world: FloatArray
    right_foot_velocity_in_world: FloatArray
    contact_left: NDArray[np.bool_]
    contact_right: NDArray[np.bool_]
    phase: NDArray[np.int64]
    left_wrist_x_in_waist: FloatArray
    right_wrist_x_in_waist: FloatArray
    target_speed_m_s: FloatArray
    zmp_reference_in_world: FloatArray | None = None

    @property
    def n_samples(self) -> int:
        """Number of samples N."""
        return int(self.time_s.shape[0])

    @property
    def dt_s(self) -> float:
        """Sampling period in [s]."""
        return float(self.time_s[1] - self.time_s[0])

    def ground_force_over_mg(self, gravity_m_s2: float) -> FloatArray:
        """Total vertical ground force over m·g implied by the mass motion, (N,).

        F_z = m (z̈ + g) (eq. 2), valid in every phase: it is 0 in flight.
        """
        return 1.0 + self.mass_acceleration_in_world[:, 2] / gravity_m_s2
