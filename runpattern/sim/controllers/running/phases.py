"""Event-driven phases of the stabilised running controller.

A stance begins at the measured touchdown (a contact rising edge on a swing
foot that is due to land) and lasts T_support; the swing begins at liftoff.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

from runpattern.side import SIDES, Side

from ...backend import ContactReading

__all__ = ["MIN_SWING_S", "TOUCHDOWN_FORCE_N", "LegMode", "LegPhases", "is_touchdown"]

TOUCHDOWN_FORCE_N = 30.0
"""Normal force in [N] above which a swing foot's contact counts as a touchdown."""

MIN_SWING_S = 0.06
"""Youngest swing in [s] that a contact may end (liftoff chatter is ignored)."""


class LegMode(enum.IntEnum):
    """What a leg is doing."""

    STANCE = 0
    SWING = 1


@dataclass
class LegPhases:
    """Phase of both legs (mutable: the controller advances it every step).

    Attributes:
        modes: Stance or swing, per side.
        touchdown_s: Time in [s] of each leg's last touchdown.
        step_index: Number of touchdowns since the running began.
        started: Whether the running phase (after the pattern's start time) began.
        events: (time [s], side name, ``"touchdown"``/``"liftoff"``) of every change.
    """

    modes: dict[Side, LegMode] = field(default_factory=lambda: dict.fromkeys(SIDES, LegMode.STANCE))
    touchdown_s: dict[Side, float] = field(default_factory=lambda: dict.fromkeys(SIDES, 0.0))
    step_index: int = 0
    started: bool = False
    events: list[tuple[float, str, str]] = field(default_factory=list)

    def in_stance(self, side: Side) -> bool:
        """Whether the leg of ``side`` is in stance."""
        return self.modes[side] is LegMode.STANCE

    def time_since_touchdown_s(self, side: Side, t: float) -> float:
        """Time in [s] since the leg of ``side`` touched down."""
        return t - self.touchdown_s[side]

    def lift(self, side: Side, t: float) -> None:
        """The leg of ``side`` leaves the ground at t [s]."""
        self.modes[side] = LegMode.SWING
        self.events.append((t, side.value, "liftoff"))

    def touch_down(self, side: Side, t: float) -> None:
        """The leg of ``side`` lands at t [s]: a new step."""
        self.modes[side] = LegMode.STANCE
        self.touchdown_s[side] = t
        self.step_index += 1


def is_touchdown(
    reading: ContactReading, swing_age_s: float, time_to_touchdown_s: float, window_s: float
) -> bool:
    """Whether a swing foot's contact is its touchdown (not liftoff chatter or a scuff).

    Args:
        reading: The foot's measured contact.
        swing_age_s: Time since its liftoff in [s] (at least MIN_SWING_S).
        time_to_touchdown_s: Its predicted time to touchdown in [s].
        window_s: How far ahead a predicted touchdown may be, in [s].
    """
    landed = reading.in_contact and reading.normal_force_N > TOUCHDOWN_FORCE_N
    return landed and swing_age_s >= MIN_SWING_S and time_to_touchdown_s <= window_s
