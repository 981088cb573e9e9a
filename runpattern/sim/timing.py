"""How long a run took on this machine: kept apart from its results.

The wall-clock time of a run differs from one run of the same spec to the
next, so it is not part of ``summary.json`` (whose bytes a spec determines);
the CLI writes it beside it as ``timing.json``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["RunTiming"]


@dataclass(frozen=True)
class RunTiming:
    """Wall-clock cost of the simulate loop.

    Attributes:
        wall_time_s: Wall-clock duration of the loop in [s].
        sim_steps: Physics steps taken.
    """

    wall_time_s: float
    sim_steps: int

    @property
    def sim_steps_per_s(self) -> float:
        """Physics steps per wall-clock second in [1/s]; NaN for a zero duration."""
        return self.sim_steps / self.wall_time_s if self.wall_time_s > 0.0 else math.nan

    def to_dict(self) -> dict[str, object]:
        """The ``timing.json`` mapping; NaN becomes None."""
        rate = self.sim_steps_per_s
        return {
            "wall_time_s": self.wall_time_s,
            "sim_steps": self.sim_steps,
            "sim_steps_per_s": None if math.isnan(rate) else rate,
        }
