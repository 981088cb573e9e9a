"""Liftoffs and touchdowns of the stabilised controller's legs, and what each one starts.

Running starts at the pattern's start time with the right foot half-way
through its support and the left leg lifted. A stance ends T_support (less the
liftoff lead) after its touchdown: the leg lifts off and starts its swing from
its measured sole. A swing ends at a confirmed touchdown
(:class:`~.phases.TouchdownDetector`): the stance clock starts at the
contact's start, the landed sole is held where it touched down
(:class:`~.landing.LandingHold`), and a leg still in stance lifts off.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from runpattern.side import SIDES, Side

from ...backend import FootContacts
from .estimate import MeasuredState
from .landing import LandingHold
from .phases import LegMode, LegPhases, TouchdownDetector
from .swing import SwingLeg, swing_origin

__all__ = ["LegEvents"]

FloatArray = NDArray[np.float64]


class LegEvents:
    """Advances both legs' phases from the measured state and the foot contacts.

    Args:
        phases: Both legs' phases, advanced in place.
        swings: Each leg's swing controller (left, right).
        landing: Where the landed soles are held.
        legs: Each leg's joint indices (left, right) into the references' joint order.
        support_time_s: The pattern's support time T_support in [s].
        liftoff_lead_s: How long in [s] before the end of T_support a stance leg lifts off.
        touchdown_window_s: How far ahead in [s] a swing foot's predicted touchdown may
            be for its contact to count as the touchdown (earlier contacts are scuffs).
        relative_to_pelvis: Whether the swing is planned relative to the pelvis.
    """

    def __init__(
        self,
        phases: LegPhases,
        swings: tuple[SwingLeg, ...],
        landing: LandingHold,
        legs: tuple[NDArray[np.int64], ...],
        support_time_s: float,
        liftoff_lead_s: float,
        touchdown_window_s: float,
        relative_to_pelvis: bool,
    ) -> None:
        self.phases = phases
        self.swings = swings
        self.landing = landing
        self.legs = legs
        self.support_time_s = support_time_s
        self.liftoff_lead_s = liftoff_lead_s
        self.touchdown_window_s = touchdown_window_s
        self.relative_to_pelvis = relative_to_pelvis
        self._detectors = tuple(TouchdownDetector() for _ in SIDES)

    def begin_running(self, t: float, state: MeasuredState, q: FloatArray) -> None:
        """The pattern's first support (right foot) is half over at the start time t [s]."""
        self.phases.started = True
        self.phases.modes[Side.RIGHT] = LegMode.STANCE
        self.phases.touchdown_s[Side.RIGHT] = t - 0.5 * self.support_time_s
        self.lift(Side.LEFT, t, state, q)

    def update(self, t: float, state: MeasuredState, q: FloatArray, contacts: FootContacts) -> None:
        """Lift the stance legs whose support is over, land the swing feet that touched down.

        Args:
            t: Time in [s].
            state: The measured state.
            q: Joint positions (n,) in [rad].
            contacts: Both feet's contact readings.
        """
        phases = self.phases
        support_s = self.support_time_s - self.liftoff_lead_s
        for side in SIDES:
            if phases.in_stance(side) and phases.time_since_touchdown_s(side, t) >= support_s:
                self.lift(side, t, state, q)
        readings = (contacts.left, contacts.right)
        for side in SIDES:
            if phases.in_stance(side):
                continue
            swing = self.swings[side.index]
            touchdown_s = self._detectors[side.index].update(
                t,
                readings[side.index],
                t - swing.liftoff_s,
                swing.time_to_touchdown_s,
                self.touchdown_window_s,
            )
            if touchdown_s is not None:
                self.touch_down(side, touchdown_s, t, state, q)

    def lift(self, side: Side, t: float, state: MeasuredState, q: FloatArray) -> None:
        """Lift leg ``side`` off at time t [s]: its swing starts from the measured sole."""
        leg = side.index
        origin, origin_velocity = swing_origin(state, self.relative_to_pelvis)
        self.swings[leg].lift_off(
            t,
            state.sole_position_in_world[leg],
            state.sole_velocity_in_world[leg],
            origin,
            origin_velocity,
            q[self.legs[leg]],
            state.sole_rotation_in_world[leg],
        )
        self._detectors[leg].reset()
        self.phases.lift(side, t)

    def touch_down(
        self, side: Side, touchdown_s: float, t: float, state: MeasuredState, q: FloatArray
    ) -> None:
        """A touchdown confirmed at t [s]: the stance clock starts at the contact's start."""
        self.phases.touch_down(side, touchdown_s)
        leg = side.index
        origin, _ = swing_origin(state, self.relative_to_pelvis)
        # Continuous with the swing reference (matched to the ground: at rest in the world).
        self.landing.start(leg, self.swings[leg].sole_reference_in_world(origin), t)
        if self.phases.in_stance(side.other):
            self.lift(side.other, t, state, q)
        self.phases.events.append((touchdown_s, side.value, "touchdown"))
