"""Foot placement from the measured CoM: the paper's law at the predicted touchdown.

The placement law (eq. 14) gives the next touchdown offset x_i' (mass relative
to the foot) from the takeoff speed ẋ_f; the lateral orbit law does the same
for y with velocity feedback −k_y(ẏ_f − s·v) (docs/controller.md: with the
sign flipped the robot fell in 5 steps). Both need the takeoff state, which the
controller does not know before takeoff, and the touchdown place, which depends
on the flight. They are predicted from the measured CoM:

* in support, by the pendulum's state-transition matrices (eq. 13 is linear in
  (x, ẋ)): [x, ẋ](T_s) = Φ(T_s)·Φ(τ)⁻¹·[x, ẋ](τ), τ the time since touchdown;
* in flight, ballistically: the horizontal velocity is the takeoff velocity and
  the touchdown comes when the CoM falls to its planned touchdown height.

Open loop (planned instead of measured velocity) drifts (−0.65 m in 9 s of
hopping in place, docs/controller.md), so the measured state is used throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.pattern.running import RunningSolution
from runpattern.side import Side

from .estimate import MeasuredState
from .phases import LegPhases

__all__ = ["GROUND_HEIGHT_M", "PlacementPlanner", "TouchdownPrediction", "predict_touchdown"]

FloatArray = NDArray[np.float64]

GROUND_HEIGHT_M = 0.0
"""Height of the (flat) ground in the world in [m], where every foot is placed."""

MIN_FLIGHT_S = 0.0
"""Shortest predicted remaining flight in [s] (the CoM already below touchdown height)."""


@dataclass(frozen=True)
class TouchdownPrediction:
    """Where and when the next foot should land.

    Attributes:
        time_to_touchdown_s: Predicted time from now to touchdown in [s].
        com_at_touchdown_in_world: Predicted whole-body CoM at touchdown (3,) in [m].
        foot_in_world: Sole centre placement (3,) in [m], on the ground (z = 0).
        takeoff_velocity_in_world: Predicted CoM velocity at takeoff/touchdown (3,) in [m/s].
    """

    time_to_touchdown_s: float
    com_at_touchdown_in_world: FloatArray
    foot_in_world: FloatArray
    takeoff_velocity_in_world: FloatArray


class PlacementPlanner:
    """Placement laws and touchdown prediction of one running solution.

    Args:
        solution: The solved running problem (placement laws, J_Φ, timing).
        com_height_offset_m: Whole-body CoM height minus pendulum height l in [m].
        dt_s: Control step in [s], the grid of the precomputed Φ(τ).
        speed_scale: Factor on the commanded speed (over-commanding makes up
            the Raibert law's steady-state error, eq. 14).
        lateral_feedback_sign: +1 for the orbit law as derived, −1 flips the
            velocity feedback (kept only to reproduce that failure).
    """

    def __init__(
        self,
        solution: RunningSolution,
        com_height_offset_m: float,
        dt_s: float,
        speed_scale: float = 1.0,
        lateral_feedback_sign: float = 1.0,
    ) -> None:
        self.solution = solution
        self.com_height_offset_m = com_height_offset_m
        self.dt_s = dt_s
        self.speed_scale = speed_scale
        self.lateral_feedback_sign = lateral_feedback_sign
        support = solution.problem.support_time_s
        grid = np.arange(0.0, support + 0.5 * dt_s, dt_s)
        phi = solution.dynamics.fundamental_matrix(np.clip(grid, 0.0, support))
        end = solution.dynamics.transition_matrix
        # Φ(T_s)·Φ(τ)⁻¹ for every grid τ: the remaining support's transition.
        self._to_takeoff = np.einsum("ij,njk->nik", end, np.linalg.inv(phi))

    @property
    def touchdown_com_height_m(self) -> float:
        """Planned whole-body CoM height at touchdown in [m] (= takeoff height, eqs 5, 10)."""
        return self.solution.vertical.takeoff_height_m + self.com_height_offset_m

    def desired_speed_m_s(self, step_index: int) -> float:
        """Commanded speed for placing foot number step_index+1, ramped like the pattern.

        Args:
            step_index: Number of the current support, 0 for the first.
        """
        p = self.solution.problem
        ramp = min(1.0, (step_index + 1) / p.ramp_steps)
        return self.speed_scale * p.speed_m_s * ramp

    def takeoff_state(
        self,
        com_rel_foot_m: FloatArray,
        com_velocity_m_s: FloatArray,
        time_since_touchdown_s: float,
    ) -> tuple[FloatArray, FloatArray]:
        """Predicted horizontal takeoff state from a support state (eq. 13, linear in (x, ẋ)).

        Args:
            com_rel_foot_m: CoM minus stance sole (x, y) in [m].
            com_velocity_m_s: CoM velocity (x, y) in [m/s].
            time_since_touchdown_s: Time since touchdown in [s].

        Returns:
            (position rel. foot, velocity) at takeoff, each (2,), in [m] and [m/s].
        """
        k = min(max(round(time_since_touchdown_s / self.dt_s), 0), self._to_takeoff.shape[0] - 1)
        m = self._to_takeoff[k]
        position = m[0, 0] * com_rel_foot_m + m[0, 1] * com_velocity_m_s
        velocity = m[1, 0] * com_rel_foot_m + m[1, 1] * com_velocity_m_s
        return np.asarray(position, dtype=float), np.asarray(velocity, dtype=float)

    def flight_time_s(self, com_height_m: float, com_vertical_velocity_m_s: float) -> float:
        """Time in [s] for a ballistic CoM to fall to the touchdown height (the later root)."""
        g = self.solution.problem.gravity_m_s2
        drop = com_height_m - self.touchdown_com_height_m
        # z + ż·t − g·t²/2 = z_td  ⇔  t = (ż + sqrt(ż² + 2·g·drop))/g.
        disc = com_vertical_velocity_m_s**2 + 2.0 * g * drop
        if disc <= 0.0:
            return MIN_FLIGHT_S
        return max((com_vertical_velocity_m_s + math.sqrt(disc)) / g, MIN_FLIGHT_S)

    def offsets_m(
        self, takeoff_velocity_xy_m_s: FloatArray, desired_speed_m_s: float, landing_side: Side
    ) -> FloatArray:
        """Touchdown offsets (x_i', y_i') of the mass relative to the next foot in [m].

        Args:
            takeoff_velocity_xy_m_s: (ẋ_f, ẏ_f) in [m/s].
            desired_speed_m_s: ẋ_d in [m/s].
            landing_side: The side of the next foot (its lateral sign enters the law).
        """
        x = self.solution.sagittal.placement_m(float(takeoff_velocity_xy_m_s[0]), desired_speed_m_s)
        lateral = self.solution.lateral
        phi21, phi22 = lateral.transition_matrix[1]
        vy = float(takeoff_velocity_xy_m_s[1])
        symmetric = -(1.0 + phi22) / phi21 * vy
        feedback = -lateral.gain_m_per_m_s * (vy - landing_side.lateral_sign * lateral.speed_m_s)
        return np.array([x, symmetric + self.lateral_feedback_sign * feedback])

    def predict_from_flight(
        self,
        com_in_world: FloatArray,
        mass_velocity_in_world: FloatArray,
        desired_speed_m_s: float,
        landing_side: Side,
    ) -> TouchdownPrediction:
        """Touchdown prediction in flight (ballistic CoM)."""
        t_fl = self.flight_time_s(float(com_in_world[2]), float(mass_velocity_in_world[2]))
        return self._prediction(
            t_fl, com_in_world, mass_velocity_in_world, desired_speed_m_s, landing_side
        )

    def predict_from_support(
        self,
        com_in_world: FloatArray,
        mass_velocity_in_world: FloatArray,
        stance_foot_in_world: FloatArray,
        time_since_touchdown_s: float,
        desired_speed_m_s: float,
        landing_side: Side,
    ) -> TouchdownPrediction:
        """Touchdown prediction during the other foot's support: pendulum, then flight.

        The vertical takeoff state is the planned one (z_A, ż_A, eqs 3–4), since the
        height controller tracks it.
        """
        v = self.solution.vertical
        rel, vel = self.takeoff_state(
            com_in_world[:2] - stance_foot_in_world[:2],
            mass_velocity_in_world[:2],
            time_since_touchdown_s,
        )
        remaining = max(v.support_time_s - time_since_touchdown_s, 0.0)
        takeoff_com = np.array([*(stance_foot_in_world[:2] + rel), self.touchdown_com_height_m])
        takeoff_vel = np.array([vel[0], vel[1], v.takeoff_speed_m_s])
        prediction = self.predict_from_flight(
            takeoff_com, takeoff_vel, desired_speed_m_s, landing_side
        )
        return TouchdownPrediction(
            time_to_touchdown_s=remaining + prediction.time_to_touchdown_s,
            com_at_touchdown_in_world=prediction.com_at_touchdown_in_world,
            foot_in_world=prediction.foot_in_world,
            takeoff_velocity_in_world=takeoff_vel,
        )

    def predict_later(
        self, first: TouchdownPrediction, desired_speed_m_s: float, landing_side: Side
    ) -> TouchdownPrediction:
        """The touchdown after ``first``: one nominal support and flight later, same velocity."""
        p = self.solution.problem
        step_s = p.support_time_s + p.flight_time_s
        com_td = first.com_at_touchdown_in_world + first.takeoff_velocity_in_world * step_s
        com_td[2] = self.touchdown_com_height_m
        offsets = self.offsets_m(
            first.takeoff_velocity_in_world[:2], desired_speed_m_s, landing_side
        )
        foot = np.array([com_td[0] - offsets[0], com_td[1] - offsets[1], GROUND_HEIGHT_M])
        return TouchdownPrediction(
            first.time_to_touchdown_s + step_s, com_td, foot, first.takeoff_velocity_in_world
        )

    def _prediction(
        self,
        flight_s: float,
        com_in_world: FloatArray,
        mass_velocity_in_world: FloatArray,
        desired_speed_m_s: float,
        landing_side: Side,
    ) -> TouchdownPrediction:
        g = self.solution.problem.gravity_m_s2
        com_td = com_in_world + mass_velocity_in_world * flight_s
        com_td[2] -= 0.5 * g * flight_s**2
        offsets = self.offsets_m(mass_velocity_in_world[:2], desired_speed_m_s, landing_side)
        foot = np.array([com_td[0] - offsets[0], com_td[1] - offsets[1], GROUND_HEIGHT_M])
        return TouchdownPrediction(flight_s, com_td, foot, mass_velocity_in_world.copy())


def predict_touchdown(
    planner: PlacementPlanner,
    side: Side,
    t: float,
    state: MeasuredState,
    phases: LegPhases,
    liftoff_s: tuple[float, float],
) -> TouchdownPrediction:
    """The next touchdown of the foot of ``side``: after the other's support or landing.

    In flight the foot that lifted first lands next; the other (trailing) foot
    lands one support and one flight later, with the same velocity to first order.

    Args:
        planner: The placement laws.
        side: The swinging foot.
        t: Time in [s].
        state: The measured state.
        phases: Both legs' phases.
        liftoff_s: Last liftoff time in [s] of the (left, right) foot.
    """
    other = side.other
    speed = planner.desired_speed_m_s(phases.step_index)
    com, velocity = state.com_in_world, state.mass_velocity_in_world
    if phases.in_stance(other):
        return planner.predict_from_support(
            com, velocity, state.sole_position_in_world[other.index],
            phases.time_since_touchdown_s(other, t), speed, side,
        )  # fmt: skip
    if liftoff_s[side.index] <= liftoff_s[other.index]:
        return planner.predict_from_flight(com, velocity, speed, side)
    first = planner.predict_from_flight(com, velocity, speed, other)
    return planner.predict_later(first, speed, side)
