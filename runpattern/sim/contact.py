"""Contact parameters of the feet: what a flat sole adds to pybullet's box contact.

pybullet's box-on-plane contact resists twisting about the contact normal only
through the lateral friction at its few contact points; a real flat sole also
carries a torsional friction torque up to μ·N·r̄, with r̄ the mean distance of
the sole's points from the centre of pressure. Bullet limits the torsional
impulse to (spinning friction of the foot × lateral friction of the ground) ×
the normal impulse, so the foot's spinning friction is the length r̄ in [m]:
0.074 m for the HRP1's 0.24 × 0.14 m sole under uniform pressure.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["FootContact"]


@dataclass(frozen=True)
class FootContact:
    """Contact parameters applied to every link of each foot (the foot and its sole frame).

    Attributes:
        spinning_friction_m: Torsional friction length r̄ in [m] (pybullet's
            ``spinningFriction`` of the foot links); 0 leaves pybullet's default (none).
    """

    spinning_friction_m: float = 0.0

    def dynamics(self) -> dict[str, float]:
        """``changeDynamics`` keyword arguments for the foot links; empty for the defaults."""
        if self.spinning_friction_m == 0.0:
            return {}
        return {"spinningFriction": self.spinning_friction_m}
