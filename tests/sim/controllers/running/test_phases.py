"""The stance switch: hysteresis on force and time, the stance clock from the real touchdown."""

from __future__ import annotations

import pytest

from runpattern.sim.backend import ContactReading
from runpattern.sim.controllers.running.phases import (
    CONTACT_HOLD_FORCE_N,
    MIN_SWING_S,
    TOUCHDOWN_CONFIRM_S,
    TOUCHDOWN_FORCE_N,
    TouchdownDetector,
)
from runpattern.sim.controllers.running.stance import stance_ramp

DT_S = 1e-3
WINDOW_S = 0.1


def _feed(forces_N: list[float], swing_age_s: float = 0.2, time_to_touchdown_s: float = 0.0):
    """Step a detector through forces (one per 1 ms step); the confirmed touchdown or None."""
    detector = TouchdownDetector()
    for k, force in enumerate(forces_N):
        reading = ContactReading(normal_force_N=force, in_contact=force > 0.0)
        touchdown = detector.update(
            k * DT_S, reading, swing_age_s + k * DT_S, time_to_touchdown_s, WINDOW_S
        )
        if touchdown is not None:
            return touchdown, k * DT_S
    return None


def test_a_single_touch_does_not_start_a_stance() -> None:
    heavy = 100.0 * TOUCHDOWN_FORCE_N
    assert _feed([heavy] + [0.0] * 20) is None
    # Nor does a touch that rebounds before the confirmation time.
    steps = round(TOUCHDOWN_CONFIRM_S / DT_S)
    assert _feed([heavy] * (steps - 1) + [0.0] * 20) is None


def test_a_held_contact_is_a_touchdown_dated_at_its_start() -> None:
    light = 0.5 * (TOUCHDOWN_FORCE_N + CONTACT_HOLD_FORCE_N)  # between the two thresholds
    forces = [0.0, 0.0, 2.0 * TOUCHDOWN_FORCE_N] + [light] * 20
    touchdown_s, confirmed_s = _feed(forces)
    assert touchdown_s == pytest.approx(2 * DT_S, abs=1e-12)
    assert confirmed_s == pytest.approx(touchdown_s + TOUCHDOWN_CONFIRM_S, abs=1e-12)


def test_a_contact_must_exceed_the_upper_threshold_to_start() -> None:
    light = 0.5 * (TOUCHDOWN_FORCE_N + CONTACT_HOLD_FORCE_N)
    assert _feed([light] * 50) is None


def test_young_swings_and_early_scuffs_are_not_touchdowns() -> None:
    heavy = [10.0 * TOUCHDOWN_FORCE_N] * 20
    # A contact of a swing younger than MIN_SWING_S is liftoff chatter ...
    assert _feed(heavy[: round(0.5 * MIN_SWING_S / DT_S)], swing_age_s=0.0) is None
    # ... one long before the predicted touchdown a scuff.
    assert _feed(heavy, time_to_touchdown_s=2.0 * WINDOW_S) is None


def test_stance_ramp_rises_linearly_from_touchdown() -> None:
    assert stance_ramp(0.0, 0.02) == 0.0
    assert stance_ramp(0.005, 0.02) == pytest.approx(0.25)
    assert stance_ramp(0.05, 0.02) == 1.0
    assert stance_ramp(0.0, 0.0) == 1.0
