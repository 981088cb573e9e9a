"""Which side of the robot: the one ``Side`` type every stage uses.

Left is +y in the robot's frame (x forward, z up). Arrays indexed by side hold
the left side first (``Side.LEFT.index == 0``), as ``robot.yaml`` lists legs.
"""

from __future__ import annotations

import enum

__all__ = ["SIDES", "Side"]


class Side(enum.Enum):
    """Left or right; its value is the name used in files and logs (``"left"``)."""

    LEFT = "left"
    RIGHT = "right"

    @property
    def lateral_sign(self) -> float:
        """+1 for the left side (y to the left), −1 for the right."""
        return 1.0 if self is Side.LEFT else -1.0

    @property
    def index(self) -> int:
        """Position in left-first arrays: 0 left, 1 right."""
        return 0 if self is Side.LEFT else 1

    @property
    def other(self) -> Side:
        """The opposite side."""
        return Side.RIGHT if self is Side.LEFT else Side.LEFT

    @classmethod
    def from_index(cls, index: int) -> Side:
        """The side at ``index`` of a left-first array (0 left, 1 right)."""
        return SIDES[index]


#: Both sides, left first: the order of every per-side array and of robot.yaml.
SIDES: tuple[Side, Side] = (Side.LEFT, Side.RIGHT)
