"""Footstep plan of a straight walk, and the feet and ZMP reference it implies on a time grid.

Conventions (the choices this module makes):

* The robot stands with the feet side by side, sole centres at (0, ±w/2, 0),
  for ``stand_time_s`` before the first step and after the last one; the ZMP
  reference then sits midway between the feet.
* Footprints are spaced by the step length L = v·T_step along x. The first
  swing (right foot, the left foot supporting) lands at x = L and the last
  swing brings the trailing foot alongside the leading one: both move the foot
  by L, half the steady stride 2L. With n swings the robot advances (n − 1)·L.
* Each step k = 1..n lasts T_step: a double-support phase of
  T_ds = ratio·T_step, during which the ZMP moves linearly from the previous
  stance sole to the new one, then a single-support phase of T_step − T_ds
  with the swing foot in the air. A last double-support phase of T_ds brings
  the ZMP back between the feet.
* Swing feet stay flat, follow a minimum-jerk profile in x and y and a bump
  h·64 s³(1 − s)³ in z (s the normalised swing time), so they lift off and
  touch down with zero velocity and zero acceleration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import PatternError
from ..side import Side

__all__ = [
    "DEFAULT_DOUBLE_SUPPORT_RATIO",
    "DEFAULT_N_STEPS",
    "DEFAULT_SPEED_M_S",
    "DEFAULT_STAND_TIME_S",
    "DEFAULT_STEP_PERIOD_S",
    "DEFAULT_STEP_WIDTH_M",
    "EVENT_TIME_TOLERANCE_S",
    "MIN_N_STEPS",
    "FeetTrajectory",
    "FootstepPlan",
    "feet_trajectory",
    "plan_straight_walk",
    "zmp_reference_in_world",
]

FloatArray = NDArray[np.float64]

#: Walking speed of the paper's baseline (Table 3) in [m/s].
DEFAULT_SPEED_M_S = 0.5
#: Duration of one step (double plus single support) in [s].
DEFAULT_STEP_PERIOD_S = 0.6
#: Fraction of a step spent in double support.
DEFAULT_DOUBLE_SUPPORT_RATIO = 0.2
#: Lateral distance between the sole centres in [m].
DEFAULT_STEP_WIDTH_M = 0.2
#: Number of swings, first and closing one included.
DEFAULT_N_STEPS = 10
#: Standing time before the first and after the last step in [s]; longer than the
#: default 1.6 s preview window so the CoM starts exactly at rest and settles at the end.
DEFAULT_STAND_TIME_S = 2.0

#: Peak of s³(1 − s)³ on [0, 1] is 1/64 (at s = 1/2): scale of the lift bump.
LIFT_BUMP_SCALE = 64.0
#: Slack in [s] when comparing sample times with event times, so that a sample that
#: falls on a lift-off or touch-down counts as on the ground despite round-off.
EVENT_TIME_TOLERANCE_S = 1e-9
#: Minimum number of swings: one step forward and the closing step.
MIN_N_STEPS = 2


@dataclass(frozen=True)
class FootstepPlan:
    """Footsteps and their timing for a straight walk along +x (see module conventions).

    Attributes:
        speed_m_s: Walking speed v in [m/s].
        step_period_s: Step duration T_step in [s].
        double_support_ratio: T_ds / T_step, in (0, 1).
        step_width_m: Lateral distance w between sole centres in [m].
        stand_time_s: Standing time before and after the walk in [s].
        swing_side: Foot moved by each swing k = 1..n, alternating, right first.
        lift_off_time_s: Lift-off time of each swing (n,) in [s].
        touch_down_time_s: Touch-down time of each swing (n,) in [s].
        lift_off_position_in_world: Sole centre at lift-off (n, 3) in [m].
        touch_down_position_in_world: Sole centre at touch-down (n, 3) in [m].
    """

    speed_m_s: float
    step_period_s: float
    double_support_ratio: float
    step_width_m: float
    stand_time_s: float
    swing_side: tuple[Side, ...]
    lift_off_time_s: FloatArray
    touch_down_time_s: FloatArray
    lift_off_position_in_world: FloatArray
    touch_down_position_in_world: FloatArray

    @property
    def n_steps(self) -> int:
        """Number n of swings."""
        return len(self.swing_side)

    @property
    def step_length_m(self) -> float:
        """Distance L = v·T_step between successive footprints in [m]."""
        return self.speed_m_s * self.step_period_s

    @property
    def double_support_time_s(self) -> float:
        """T_ds in [s]."""
        return self.double_support_ratio * self.step_period_s

    @property
    def single_support_time_s(self) -> float:
        """T_ss = T_step − T_ds in [s]."""
        return self.step_period_s - self.double_support_time_s

    @property
    def walk_start_time_s(self) -> float:
        """Start of the first double support (end of the initial stand) in [s]."""
        return self.stand_time_s

    @property
    def walk_end_time_s(self) -> float:
        """End of the final double support (start of the final stand) in [s]."""
        return self.stand_time_s + self.n_steps * self.step_period_s + self.double_support_time_s

    @property
    def duration_s(self) -> float:
        """Total duration, stands included, in [s]."""
        return self.walk_end_time_s + self.stand_time_s

    def initial_position_in_world(self, side: Side) -> FloatArray:
        """Sole centre of ``side`` while standing at the start (3,) in [m]."""
        return np.array([0.0, side.lateral_sign * self.step_width_m / 2.0, 0.0])

    def final_position_in_world(self, side: Side) -> FloatArray:
        """Sole centre of ``side`` after its last touch-down (3,) in [m]."""
        last = max(k for k, s in enumerate(self.swing_side) if s is side)
        return np.asarray(self.touch_down_position_in_world[last], dtype=float)

    def stance_position_in_world(self, step_index: int) -> FloatArray:
        """Sole centre of the supporting foot during swing ``step_index`` (0-based) (3,) in [m]."""
        if step_index == 0:
            return self.initial_position_in_world(self.swing_side[0].other)
        # The other foot landed on the previous swing.
        return np.asarray(self.touch_down_position_in_world[step_index - 1], dtype=float)


def plan_straight_walk(
    speed_m_s: float = DEFAULT_SPEED_M_S,
    step_period_s: float = DEFAULT_STEP_PERIOD_S,
    double_support_ratio: float = DEFAULT_DOUBLE_SUPPORT_RATIO,
    step_width_m: float = DEFAULT_STEP_WIDTH_M,
    n_steps: int = DEFAULT_N_STEPS,
    stand_time_s: float = DEFAULT_STAND_TIME_S,
) -> FootstepPlan:
    """Plan a straight walk from rest to rest (see the module conventions).

    Args:
        speed_m_s: Walking speed v in [m/s], ≥ 0 (0: stepping in place).
        step_period_s: Step duration T_step in [s], > 0.
        double_support_ratio: T_ds / T_step in (0, 1).
        step_width_m: Lateral distance between sole centres in [m], > 0.
        n_steps: Number of swings, first and closing one included, ≥ 2.
        stand_time_s: Standing time before and after the walk in [s], > 0.

    Returns:
        The plan: swing k (0-based) lands at x = min(k + 1, n − 1)·L.

    Raises:
        PatternError: If an argument is out of range (the spec-level check is
            :meth:`runpattern.pattern.walking.WalkingParameters.check`).
    """
    _check_plan_arguments(speed_m_s, step_period_s, double_support_ratio, n_steps)
    sides = tuple(Side.RIGHT if k % 2 == 0 else Side.LEFT for k in range(n_steps))
    length = speed_m_s * step_period_s
    landing_x = np.minimum(np.arange(1, n_steps + 1), n_steps - 1) * length
    lateral = np.array([s.lateral_sign for s in sides]) * step_width_m / 2.0
    touch_down = np.column_stack((landing_x, lateral, np.zeros(n_steps)))
    # A foot lifts off where it last landed: two swings earlier, or at x = 0 for the first two.
    lift_off = touch_down.copy()
    lift_off[2:, 0] = landing_x[:-2]
    lift_off[:2, 0] = 0.0
    step_start = stand_time_s + np.arange(n_steps, dtype=np.float64) * step_period_s
    return FootstepPlan(
        speed_m_s=speed_m_s,
        step_period_s=step_period_s,
        double_support_ratio=double_support_ratio,
        step_width_m=step_width_m,
        stand_time_s=stand_time_s,
        swing_side=sides,
        lift_off_time_s=step_start + double_support_ratio * step_period_s,
        touch_down_time_s=step_start + step_period_s,
        lift_off_position_in_world=lift_off,
        touch_down_position_in_world=touch_down,
    )


def _check_plan_arguments(
    speed_m_s: float, step_period_s: float, double_support_ratio: float, n_steps: int
) -> None:
    """Raise PatternError for arguments that would give a meaningless plan."""
    if not speed_m_s >= 0.0 or not step_period_s > 0.0:
        raise PatternError(
            f"speed_m_s = {speed_m_s!r} must be ≥ 0 and step_period_s = {step_period_s!r} > 0"
        )
    if not 0.0 < double_support_ratio < 1.0:
        raise PatternError(f"double_support_ratio = {double_support_ratio!r}: must be in (0, 1)")
    if n_steps < MIN_N_STEPS:
        raise PatternError(f"n_steps = {n_steps!r}: must be ≥ {MIN_N_STEPS}")


def zmp_reference_in_world(plan: FootstepPlan, time_s: FloatArray) -> FloatArray:
    """Piecewise-linear ZMP reference (N, 2) in [m] on the grid ``time_s``.

    Midway between the feet while standing, at the stance sole centre in single
    support, moving linearly between soles in double support.
    """
    middle_start = (
        plan.initial_position_in_world(Side.LEFT) + plan.initial_position_in_world(Side.RIGHT)
    ) / 2.0
    middle_end = (
        plan.final_position_in_world(Side.LEFT) + plan.final_position_in_world(Side.RIGHT)
    ) / 2.0
    knot_time = [0.0, plan.walk_start_time_s]
    knot_point = [middle_start, middle_start]
    for k in range(plan.n_steps):
        stance = plan.stance_position_in_world(k)
        knot_time += [float(plan.lift_off_time_s[k]), float(plan.touch_down_time_s[k])]
        knot_point += [stance, stance]
    knot_time += [plan.walk_end_time_s, plan.duration_s]
    knot_point += [middle_end, middle_end]
    points = np.array(knot_point)
    return np.column_stack([np.interp(time_s, knot_time, points[:, i]) for i in range(2)])


@dataclass(frozen=True)
class FeetTrajectory:
    """Sole-centre trajectories of both feet on a time grid.

    Attributes:
        left_position_in_world: Left sole centre (N, 3) in [m].
        right_position_in_world: Right sole centre (N, 3) in [m].
        left_velocity_in_world: Left sole velocity (N, 3) in [m/s].
        right_velocity_in_world: Right sole velocity (N, 3) in [m/s].
        contact_left: Left foot planned on the ground (N,) bool.
        contact_right: Right foot planned on the ground (N,) bool.
    """

    left_position_in_world: FloatArray
    right_position_in_world: FloatArray
    left_velocity_in_world: FloatArray
    right_velocity_in_world: FloatArray
    contact_left: NDArray[np.bool_]
    contact_right: NDArray[np.bool_]


def feet_trajectory(
    plan: FootstepPlan, time_s: FloatArray, swing_height_m: float
) -> FeetTrajectory:
    """Both feet on the grid ``time_s``, airborne strictly between lift-off and touch-down.

    Args:
        plan: Footstep plan.
        time_s: Sample times (N,) in [s].
        swing_height_m: Peak sole height of a swing in [m].

    Returns:
        Positions, velocities and contact flags of both feet.
    """
    left = _one_foot(plan, time_s, swing_height_m, Side.LEFT)
    right = _one_foot(plan, time_s, swing_height_m, Side.RIGHT)
    return FeetTrajectory(left[0], right[0], left[1], right[1], left[2], right[2])


def _one_foot(
    plan: FootstepPlan, time_s: FloatArray, swing_height_m: float, side: Side
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """Position (N, 3), velocity (N, 3) and contact (N,) of one foot."""
    n_samples = time_s.shape[0]
    position = np.tile(plan.initial_position_in_world(side), (n_samples, 1))
    velocity = np.zeros((n_samples, 3))
    contact = np.ones(n_samples, dtype=bool)
    for k, swing_side in enumerate(plan.swing_side):
        if swing_side is not side:
            continue
        start, end = plan.lift_off_time_s[k], plan.touch_down_time_s[k]
        origin = plan.lift_off_position_in_world[k]
        target = plan.touch_down_position_in_world[k]
        position[time_s >= end - EVENT_TIME_TOLERANCE_S] = target
        airborne = (time_s > start + EVENT_TIME_TOLERANCE_S) & (
            time_s < end - EVENT_TIME_TOLERANCE_S
        )
        contact[airborne] = False
        duration = end - start
        s = (time_s[airborne] - start) / duration
        blend, blend_rate = _minimum_jerk(s)
        lift, lift_rate = _lift_bump(s)
        position[airborne] = origin + np.outer(blend, target - origin)
        position[airborne, 2] = swing_height_m * lift
        velocity[airborne] = np.outer(blend_rate / duration, target - origin)
        velocity[airborne, 2] = swing_height_m * lift_rate / duration
    return position, velocity, contact


def _minimum_jerk(s: FloatArray) -> tuple[FloatArray, FloatArray]:
    """10s³ − 15s⁴ + 6s⁵ and its derivative in s: zero slope and curvature at s = 0, 1."""
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2), 30.0 * s**2 * (1.0 - s) ** 2


def _lift_bump(s: FloatArray) -> tuple[FloatArray, FloatArray]:
    """64 s³(1 − s)³ (peak 1 at s = 1/2) and its derivative in s: flat at both ends."""
    value = LIFT_BUMP_SCALE * s**3 * (1.0 - s) ** 3
    rate = 3.0 * LIFT_BUMP_SCALE * s**2 * (1.0 - s) ** 2 * (1.0 - 2.0 * s)
    return value, rate
