"""Foot contact from the logged vertical contact forces: touchdowns and flight.

The planned ``phase`` column says when the pattern wanted a foot down; the
contact forces ``fz_left`` and ``fz_right`` [N] say when it was. A foot is on
the ground while its vertical force exceeds :data:`CONTACT_FORCE_THRESHOLD_N`
(pybullet reports exactly 0 N for a foot in the air, so any small threshold
gives the same times). A touchdown is the first sample on the ground after the
foot was in the air for at least :data:`MIN_AIR_TIME_S`: a landing that
bounces (touches for a few ms, lifts for about 15 ms, lands again) is one
touchdown, at its first touch. The robot is airborne (in flight) while no foot
is on the ground; a bounce's air gap counts as flight.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..side import SIDES
from .run_data import RunData

__all__ = [
    "CONTACT_FORCE_THRESHOLD_N",
    "FOOT_FORCE_COLUMNS",
    "MIN_AIR_TIME_S",
    "airborne",
    "has_contact_forces",
    "touchdown_times_s",
]

CONTACT_FORCE_THRESHOLD_N = 1.0
"""A foot is on the ground while its vertical contact force exceeds 1 N."""

MIN_AIR_TIME_S = 0.05
"""A touchdown needs the foot in the air for at least 50 ms before it: longer
than a landing bounce's air gap (about 15 ms), shorter than any swing (≥ 0.1 s)."""

FOOT_FORCE_COLUMNS = tuple(f"fz_{side.value}" for side in SIDES)
"""Log columns of the feet's vertical contact forces in [N]."""


def has_contact_forces(run: RunData) -> bool:
    """Whether the log holds both feet's vertical contact forces."""
    return all(column in run.log.columns for column in FOOT_FORCE_COLUMNS)


def _on_ground(run: RunData, column: str) -> NDArray[np.bool_]:
    """Samples at which the foot of this force column is on the ground."""
    return run.log[column].to_numpy(dtype=float) > CONTACT_FORCE_THRESHOLD_N


def airborne(run: RunData) -> NDArray[np.bool_]:
    """Samples at which no foot is on the ground (the log must have contact forces)."""
    on_ground = np.zeros(len(run.log), dtype=bool)
    for column in FOOT_FORCE_COLUMNS:
        on_ground |= _on_ground(run, column)
    return ~on_ground


def touchdown_times_s(run: RunData) -> NDArray[np.float64]:
    """Times in [s] of every touchdown of either foot, sorted (the log must have contact forces).

    A foot in the air at the first sample counts as lifted then.
    """
    time_s = run.time_s
    times: list[NDArray[np.float64]] = []
    for column in FOOT_FORCE_COLUMNS:
        on_ground = _on_ground(run, column).astype(np.int8)
        change = np.diff(on_ground)
        lands = np.flatnonzero(change == 1) + 1  # first sample on the ground
        lifts = np.flatnonzero(change == -1) + 1  # first sample in the air
        if not on_ground[0]:
            lifts = np.concatenate(([0], lifts))
        # the last lift before each landing (every landing follows at least one lift)
        last_lift = np.searchsorted(lifts, lands, side="right") - 1
        air_s = time_s[lands] - time_s[lifts[last_lift]]
        times.append(time_s[lands[air_s >= MIN_AIR_TIME_S]])
    return np.sort(np.concatenate(times))
