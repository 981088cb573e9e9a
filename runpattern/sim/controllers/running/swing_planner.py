"""Swing-foot paths: cubic Hermite segments, re-aimed every step at a moving target.

A feasibility model found the swing-leg velocity profile the largest single
effect on running (docs/controller.md): a swing that starts and ends at rest throws the legs'
angular momentum into the trunk (pitch 0.67 rad), while one that starts at the
foot's measured liftoff velocity and ends moving backward relative to the body
cancels most of it (0.22 rad). A cubic Hermite segment fixes position and
velocity at both ends, which is exactly that freedom.

The touchdown target (foot placement, touchdown time) changes while the foot
swings, as the prediction of the flight improves. :func:`advance` therefore
re-plans each step from the current reference state (not the measured one, so
the reference stays smooth) to the current target, and steps along it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

__all__ = ["HermitePoint", "advance", "hermite"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class HermitePoint:
    """Position, velocity and acceleration on a path.

    Attributes:
        position_m: Position (d,) in [m].
        velocity_m_s: Velocity (d,) in [m/s].
        acceleration_m_s2: Acceleration (d,) in [m/s²].
    """

    position_m: FloatArray
    velocity_m_s: FloatArray
    acceleration_m_s2: FloatArray


def hermite(
    start_m: FloatArray,
    start_velocity_m_s: FloatArray,
    end_m: FloatArray,
    end_velocity_m_s: FloatArray,
    duration_s: float,
    time_s: float,
) -> HermitePoint:
    """Evaluate the cubic with given end positions and velocities.

    p(s) = h00·p0 + h10·T·v0 + h01·p1 + h11·T·v1 with u = s/T and the Hermite
    basis h00 = 2u³ − 3u² + 1, h10 = u³ − 2u² + u, h01 = −2u³ + 3u², h11 = u³ − u².

    Args:
        start_m: p0 (d,) in [m].
        start_velocity_m_s: v0 (d,) in [m/s].
        end_m: p1 (d,) in [m].
        end_velocity_m_s: v1 (d,) in [m/s].
        duration_s: T in [s], positive.
        time_s: s in [s] since the start; values outside [0, T] extrapolate the cubic.

    Raises:
        SimulationError: duration_s is not positive.
    """
    if not duration_s > 0.0:
        raise SimulationError(f"swing segment duration_s = {duration_s!r}: must be positive")
    T = duration_s
    u = time_s / T
    p0, v0 = np.asarray(start_m, dtype=float), np.asarray(start_velocity_m_s, dtype=float)
    p1, v1 = np.asarray(end_m, dtype=float), np.asarray(end_velocity_m_s, dtype=float)
    # The basis weights as plain floats, then the same sums per component as numpy
    # would make (elementwise, left to right), without numpy's per-operation overhead.
    u_2, u_3 = u**2, u**3
    h00, h10_T, h01, h11_T = (
        2 * u_3 - 3 * u_2 + 1,
        (u_3 - 2 * u_2 + u) * T,
        -2 * u_3 + 3 * u_2,
        (u_3 - u_2) * T,
    )
    d00, d10, d01, d11 = 6 * u_2 - 6 * u, 3 * u_2 - 4 * u + 1, -6 * u_2 + 6 * u, 3 * u_2 - 2 * u
    a00, a10, a01, a11 = 12 * u - 6, 6 * u - 4, -12 * u + 6, 6 * u - 2
    T_2 = T**2
    if not (p0.ndim == 1 and p0.shape == v0.shape == p1.shape == v1.shape):
        position = h00 * p0 + h10_T * v0 + h01 * p1 + h11_T * v1
        velocity = d00 * p0 / T + d10 * v0 + d01 * p1 / T + d11 * v1
        acceleration = a00 * p0 / T_2 + a10 * v0 / T + a01 * p1 / T_2 + a11 * v1 / T
        return HermitePoint(position, velocity, acceleration)
    rows = list(zip(p0.tolist(), v0.tolist(), p1.tolist(), v1.tolist(), strict=True))
    position = np.array([h00 * a + h10_T * b + h01 * c + h11_T * d for a, b, c, d in rows])
    velocity = np.array([d00 * a / T + d10 * b + d01 * c / T + d11 * d for a, b, c, d in rows])
    acceleration = np.array(
        [a00 * a / T_2 + a10 * b / T + a01 * c / T_2 + a11 * d / T for a, b, c, d in rows]
    )
    return HermitePoint(position, velocity, acceleration)


def advance(
    current: HermitePoint,
    target_m: FloatArray,
    target_velocity_m_s: FloatArray,
    remaining_s: float,
    dt_s: float,
    min_remaining_s: float,
) -> HermitePoint:
    """One step along the cubic from the current reference state to the target.

    Near or past the target time (remaining_s < min_remaining_s) the cubic is
    planned over ``min_remaining_s`` instead, to the target moved on along its
    end velocity by the difference, so the reference arrives with the end
    velocity and keeps it (without the shift it slowed to rest at the target:
    a landing foot kept the pelvis's speed instead of the ground's).

    Args:
        current: The reference state now.
        target_m: Position to reach (d,) in [m].
        target_velocity_m_s: Velocity to reach with it (d,) in [m/s].
        remaining_s: Time left until the target time in [s].
        dt_s: Step in [s].
        min_remaining_s: Shortest planning horizon in [s], > dt_s.

    Returns:
        The reference state dt_s later.
    """
    horizon = max(remaining_s, min_remaining_s)
    late_s = horizon - max(remaining_s, 0.0) if remaining_s < min_remaining_s else 0.0
    goal = np.asarray(target_m, dtype=float) + np.asarray(target_velocity_m_s) * late_s
    return hermite(
        current.position_m,
        current.velocity_m_s,
        goal,
        target_velocity_m_s,
        horizon,
        min(dt_s, horizon),
    )
