"""Event-driven phases of the stabilised running controller.

A stance begins at the measured touchdown and lasts T_support; the swing begins
at liftoff. The touchdown is *confirmed* with hysteresis on force and time
(:class:`TouchdownDetector`): a contact counts once its normal force has
exceeded :data:`TOUCHDOWN_FORCE_N` and stayed above :data:`CONTACT_HOLD_FORCE_N`
for :data:`TOUCHDOWN_CONFIRM_S`, so a single 1 ms touch (the sole of a
rotor-laden leg rebounds from its first impact in 3–4 ms) cannot switch a leg
to stance. The stance clock then starts at the first step of the confirmed
contact, the real touchdown, not at the confirmation.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

from runpattern.side import SIDES, Side

from ...backend import ContactReading

__all__ = [
    "CONTACT_HOLD_FORCE_N",
    "MIN_SWING_S",
    "TOUCHDOWN_CONFIRM_S",
    "TOUCHDOWN_FORCE_N",
    "LegMode",
    "LegPhases",
    "TouchdownDetector",
]

TOUCHDOWN_FORCE_N = 30.0
"""Normal force in [N] a swing foot's contact must exceed to start a touchdown."""

CONTACT_HOLD_FORCE_N = 5.0
"""Normal force in [N] below which a starting touchdown is dropped (the lower threshold)."""

TOUCHDOWN_CONFIRM_S = 0.005
"""Time in [s] a contact must hold (above CONTACT_HOLD_FORCE_N) before it is a touchdown."""

MIN_SWING_S = 0.06
"""Youngest swing in [s] that a contact may end (liftoff chatter is ignored)."""

_TIME_SLACK_S = 1e-9
"""Slack in [s] when comparing sums of control steps with TOUCHDOWN_CONFIRM_S."""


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
        """The leg of ``side`` landed at t [s]: a new step."""
        self.modes[side] = LegMode.STANCE
        self.touchdown_s[side] = t
        self.step_index += 1


@dataclass
class TouchdownDetector:
    """Confirms one swing foot's touchdown with hysteresis on force and time (mutable).

    A contact starts when the normal force exceeds :data:`TOUCHDOWN_FORCE_N` on
    a swing at least :data:`MIN_SWING_S` old whose predicted touchdown is near;
    it is dropped when the force falls to :data:`CONTACT_HOLD_FORCE_N` or below;
    it is a touchdown once it has held :data:`TOUCHDOWN_CONFIRM_S`.

    Attributes:
        contact_since_s: Start in [s] of the contact being confirmed, or None.
    """

    contact_since_s: float | None = None

    def reset(self) -> None:
        """Forget a contact being confirmed (at liftoff)."""
        self.contact_since_s = None

    def update(
        self,
        t: float,
        reading: ContactReading,
        swing_age_s: float,
        time_to_touchdown_s: float,
        window_s: float,
    ) -> float | None:
        """Advance by one step; the touchdown time in [s] once confirmed, else None.

        Args:
            t: Now in [s].
            reading: The foot's measured contact.
            swing_age_s: Time since its liftoff in [s].
            time_to_touchdown_s: Its predicted time to touchdown in [s].
            window_s: How far ahead a predicted touchdown may be for a contact to
                start, in [s] (earlier contacts are scuffs).
        """
        force = reading.normal_force_N if reading.in_contact else 0.0
        if self.contact_since_s is None:
            due = swing_age_s >= MIN_SWING_S and time_to_touchdown_s <= window_s
            if due and force > TOUCHDOWN_FORCE_N:
                self.contact_since_s = t
        elif force <= CONTACT_HOLD_FORCE_N:
            self.contact_since_s = None
        if self.contact_since_s is None:
            return None
        held_s = t - self.contact_since_s
        return self.contact_since_s if held_s >= TOUCHDOWN_CONFIRM_S - _TIME_SLACK_S else None
