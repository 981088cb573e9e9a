"""Magnitudes below which a joint quantity is negligible.

A ratio against a walking baseline below its floor (a wrist that barely moves
while walking) is a division by noise, and a stride-to-stride change of a
per-stride peak below its floor is noise too. One floor per physical kind of
quantity, in the quantity's unit.
"""

from __future__ import annotations

__all__ = ["POWER_FLOOR_W", "SPEED_FLOOR_RAD_S", "TORQUE_FLOOR_NM"]

SPEED_FLOOR_RAD_S = 0.1
"""Joint speeds below 0.1 rad/s are negligible."""

TORQUE_FLOOR_NM = 1.0
"""Joint torques (motor side, gearbox side, stop) below 1 N·m are negligible."""

POWER_FLOOR_W = 1.0
"""Joint powers below 1 W are negligible."""
