"""Fall detection: the trunk tilts too far, or a link other than a foot touches the ground."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from runpattern.errors import SimulationError

from .backend import BaseState

__all__ = ["DEFAULT_MAX_TILT_RAD", "Fall", "FallDetector", "FallReason"]

DEFAULT_MAX_TILT_RAD = float(np.deg2rad(60.0))
"""Trunk tilt from upright in [rad] beyond which a run counts as fallen."""


class FallReason(enum.Enum):
    """Why a run was declared fallen."""

    TRUNK_TILT = "trunk_tilt"
    NON_FOOT_CONTACT = "non_foot_contact"


@dataclass(frozen=True)
class Fall:
    """A detected fall.

    Attributes:
        time_s: Simulation time of detection in [s].
        reason: What triggered it.
        detail: Human-readable specifics (tilt angle, link name).
    """

    time_s: float
    reason: FallReason
    detail: str


class FallDetector:
    """Checks each state for a fall.

    Args:
        max_tilt_rad: Largest allowed angle between trunk z axis and vertical in [rad].

    Raises:
        SimulationError: max_tilt_rad is not in (0, π].
    """

    def __init__(self, max_tilt_rad: float = DEFAULT_MAX_TILT_RAD) -> None:
        if not 0.0 < max_tilt_rad <= np.pi:
            raise SimulationError(f"max_tilt_rad = {max_tilt_rad!r}: must lie in (0, π]")
        self.max_tilt_rad = max_tilt_rad

    def check(self, time_s: float, base: BaseState, non_foot_link: str | None) -> Fall | None:
        """Return a :class:`Fall` when the state is a fall, else None.

        Args:
            time_s: Simulation time in [s].
            base: Base (trunk) state.
            non_foot_link: Name of a non-foot link touching the ground, or None.
        """
        if non_foot_link is not None:
            return Fall(time_s, FallReason.NON_FOOT_CONTACT, f"link {non_foot_link!r} on ground")
        tilt = base.tilt_rad
        if tilt > self.max_tilt_rad:
            return Fall(
                time_s,
                FallReason.TRUNK_TILT,
                # The first sample past the bound is barely past it: say "passed", not "a > a".
                f"trunk tilt passed {np.rad2deg(self.max_tilt_rad):.1f} deg "
                f"({np.rad2deg(tilt):.3f} deg)",
            )
        return None
