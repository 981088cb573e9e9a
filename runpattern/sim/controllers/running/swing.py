"""The swing leg of the stabilised controller: a sole path, its IK, joint PD with a gain ramp.

The path is planned relative to the measured pelvis horizontally (a world-frame
swing fell after 9 steps at 3.3 m/s on a feasibility model, docs/controller.md:
the foot leaves the leg's reach) and in world height vertically (the ground is in the world).
It starts at the foot's measured liftoff velocity relative to the body and
ends moving backward relative to it (:mod:`.swing_planner`). Vertically it
rises towards the clearance height, then descends to reach the ground at the
predicted touchdown time with a small downward speed.

The leg follows the path through runpattern's leg IK and joint PD, with the
gains ramped up from zero over a few tens of milliseconds after liftoff (without
the ramp the liftoff torque peaks reached 1.7 kN·m, docs/controller.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import ReachError
from runpattern.kinematics.leg_ik import LegIK, axes_meet

from .estimate import MeasuredState
from .placement import TouchdownPrediction
from .swing_planner import HermitePoint, advance

__all__ = [
    "SOLE_PRESS_M",
    "SwingLeg",
    "SwingSettings",
    "SwingTarget",
    "swing_origin",
    "swing_target",
]

FloatArray = NDArray[np.float64]

REACH_SHRINK = 0.97
"""Factor by which an unreachable target is pulled towards the hip per retry."""

SOLE_PRESS_M = 0.005
"""Depth in [m] below the planned touchdown height the sole reference descends to at most."""

REACH_RETRIES = 20
"""Retries before an unreachable target falls back to the last solution."""


@dataclass(frozen=True)
class SwingSettings:
    """How a swing is shaped.

    Attributes:
        clearance_m: Sole height to rise towards in [m].
        descent_s: Time before touchdown in [s] at which the sole turns to descend.
        approach_s: Time before touchdown in [s] from which the sole moves in a
            straight line at its touchdown velocity, horizontally and vertically
            (so the lagging foot lands with it).
        touchdown_vertical_speed_m_s: Downward sole speed at touchdown in [m/s] (≥ 0).
        min_horizon_s: Shortest re-planning horizon in [s].
        relative_to_pelvis: Plan horizontally relative to the measured pelvis (else world).
        match_velocity: Start at the measured foot velocity (else at rest) and end at
            the commanded relative velocity (else at rest).
        gain_ramp_s: Time in [s] over which the PD gains rise from 0 after liftoff (0: none).
        lift_speed_m_s: Least upward sole speed in [m/s] the path starts with: a fast
            initial lift keeps the trailing foot from scuffing (docs/controller.md).
        yaw_from_liftoff: Turn the sole's yaw from where the stance left it to the
            touchdown yaw over the swing (else the touchdown yaw from liftoff on: a sole
            the stance had spun was snapped back within the gain ramp, kicking the trunk).
    """

    clearance_m: float
    descent_s: float
    approach_s: float
    touchdown_vertical_speed_m_s: float
    min_horizon_s: float
    relative_to_pelvis: bool
    match_velocity: bool
    gain_ramp_s: float
    lift_speed_m_s: float
    yaw_from_liftoff: bool = True


@dataclass(frozen=True)
class SwingTarget:
    """Where the current swing must end.

    Attributes:
        time_to_touchdown_s: Predicted time left in [s].
        foot_in_world: Planned sole centre at touchdown (3,) in [m].
        origin_at_touchdown_in_world: The planning origin (pelvis, or 0) predicted at
            touchdown (3,) in [m].
        relative_velocity_m_s: Horizontal sole velocity relative to the origin at
            touchdown (2,) in [m/s].
    """

    time_to_touchdown_s: float
    foot_in_world: FloatArray
    origin_at_touchdown_in_world: FloatArray
    relative_velocity_m_s: FloatArray


class SwingLeg:
    """State and references of one leg while it swings.

    Args:
        ik: The leg's inverse kinematics.
        settings: Path shape and gain ramp.
        kp_Nm_rad: Leg joint stiffness (n_leg,) in [N·m/rad].
        kv_Nms_rad: Leg joint damping (n_leg,) in [N·m·s/rad].
        lower_rad: Least joint target (n_leg,) in [rad]; None: the IK's own.
        upper_rad: Greatest joint target (n_leg,) in [rad]; None: the IK's own.
    """

    def __init__(
        self,
        ik: LegIK,
        settings: SwingSettings,
        kp_Nm_rad: FloatArray,
        kv_Nms_rad: FloatArray,
        lower_rad: FloatArray | None = None,
        upper_rad: FloatArray | None = None,
    ) -> None:
        self.ik = ik
        self._lower_rad = lower_rad
        self._upper_rad = upper_rad
        self.settings = settings
        self.kp_Nm_rad = kp_Nm_rad
        self.kv_Nms_rad = kv_Nms_rad
        self._liftoff_s = 0.0
        self._time_to_touchdown_s = float("inf")
        self._horizontal = HermitePoint(np.zeros(2), np.zeros(2), np.zeros(2))
        self._vertical = HermitePoint(np.zeros(1), np.zeros(1), np.zeros(1))
        self._q_ref = ik.chain.seed_rad.copy()
        self._yaw_offset_rad = 0.0
        chain = ik.chain
        hip = axes_meet(chain.axes_in_body[:3], chain.points_in_body[:3])
        self._hip_in_body = chain.points_in_body[0] if hip is None else hip

    @property
    def liftoff_s(self) -> float:
        """Time of the last liftoff in [s]."""
        return self._liftoff_s

    def lift_off(
        self,
        time_s: float,
        sole_in_world: FloatArray,
        sole_velocity_in_world: FloatArray,
        origin_in_world: FloatArray,
        origin_velocity_in_world: FloatArray,
        leg_angles_rad: FloatArray,
        sole_rotation_in_world: FloatArray | None = None,
    ) -> None:
        """Start a swing from the measured sole state.

        ``sole_rotation_in_world`` (3, 3), the measured sole orientation, starts the
        sole's yaw where the stance left it (None: at the touchdown yaw at once).
        """
        self._yaw_offset_rad = 0.0
        if sole_rotation_in_world is not None and self.settings.yaw_from_liftoff:
            self._yaw_offset_rad = _yaw_rad(sole_rotation_in_world) - _yaw_rad(
                self.ik.chain.sole_rotation_in_body
            )
            self._yaw_offset_rad = float(np.angle(np.exp(1j * self._yaw_offset_rad)))
        match = self.settings.match_velocity
        relative_velocity = sole_velocity_in_world[:2] - origin_velocity_in_world[:2]
        self._liftoff_s = time_s
        self._time_to_touchdown_s = float("inf")
        self._horizontal = HermitePoint(
            sole_in_world[:2] - origin_in_world[:2],
            relative_velocity if match else np.zeros(2),
            np.zeros(2),
        )
        vertical_velocity = max(float(sole_velocity_in_world[2]), self.settings.lift_speed_m_s)
        if not match:
            vertical_velocity = 0.0
        self._vertical = HermitePoint(
            np.array([sole_in_world[2]]), np.array([vertical_velocity]), np.zeros(1)
        )
        self._q_ref = leg_angles_rad.copy()

    def sole_rotation_in_world(self, touchdown_rotation: FloatArray, time_s: float) -> FloatArray:
        """The sole orientation (3, 3) the leg should have now, world axes.

        Roll and pitch are the touchdown orientation's throughout; the yaw turns from
        the measured yaw at liftoff to the touchdown yaw along a quintic
        10u³ − 15u⁴ + 6u⁵ (at rest in yaw at both ends), u the share of the time from
        liftoff to the start of the touchdown approach.

        Args:
            touchdown_rotation: The sole orientation at touchdown (3, 3), world axes.
            time_s: Now in [s].
        """
        if self._yaw_offset_rad == 0.0:
            return touchdown_rotation
        elapsed = max(time_s - self._liftoff_s, 0.0)
        left = max(self._time_to_touchdown_s - self.settings.approach_s, 0.0)
        u = 1.0 if elapsed + left <= 0.0 else min(elapsed / (elapsed + left), 1.0)
        share = 1.0 - u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
        angle = share * self._yaw_offset_rad
        c, s_ = np.cos(angle), np.sin(angle)
        turn = np.array([[c, -s_, 0.0], [s_, c, 0.0], [0.0, 0.0, 1.0]])
        return np.asarray(turn @ touchdown_rotation, dtype=float)

    @property
    def horizontal_reference(self) -> HermitePoint:
        """Horizontal sole reference relative to the planning origin, (2,) entries."""
        return self._horizontal

    @property
    def vertical_reference(self) -> HermitePoint:
        """Sole height reference in the world, (1,) entries."""
        return self._vertical

    def sole_reference_acceleration_m_s2(
        self, origin_acceleration_in_world: FloatArray
    ) -> FloatArray:
        """The sole reference's world acceleration (3,) in [m/s²].

        Args:
            origin_acceleration_in_world: Acceleration of the planning origin (the
                pelvis, or 0) (3,) in [m/s²]; the path is relative to it horizontally.
        """
        horizontal = self._horizontal.acceleration_m_s2 + origin_acceleration_in_world[:2]
        return np.array([horizontal[0], horizontal[1], self._vertical.acceleration_m_s2[0]])

    @property
    def time_to_touchdown_s(self) -> float:
        """The last predicted time to touchdown in [s]."""
        return self._time_to_touchdown_s

    def step(self, target: SwingTarget, dt_s: float) -> None:
        """Move the sole references one step towards the target."""
        s = self.settings
        self._time_to_touchdown_s = target.time_to_touchdown_s
        end_velocity = target.relative_velocity_m_s if s.match_velocity else np.zeros(2)
        end = target.foot_in_world[:2] - target.origin_at_touchdown_in_world[:2]
        remaining = target.time_to_touchdown_s
        if remaining > s.approach_s:
            # To the approach point, from which the foot moves at its touchdown
            # velocity (at rest in the world when matched to the ground).
            end = end - end_velocity * s.approach_s
            remaining -= s.approach_s
        self._horizontal = advance(
            self._horizontal, end, end_velocity, remaining, dt_s, s.min_horizon_s
        )
        ground_m = float(target.foot_in_world[2])
        speed = s.touchdown_vertical_speed_m_s
        if target.time_to_touchdown_s > s.descent_s:
            goal, goal_velocity = s.clearance_m, 0.0
            remaining = target.time_to_touchdown_s - s.descent_s
        elif target.time_to_touchdown_s > s.approach_s:
            # Down to the approach point, reached at the touchdown speed.
            goal, goal_velocity = ground_m + speed * s.approach_s, -speed
            remaining = target.time_to_touchdown_s - s.approach_s
        else:
            # The approach: a straight line at the touchdown speed through the ground
            # at the predicted touchdown, on past it only SOLE_PRESS_M into the ground,
            # then held there (the foot stays matched to the ground until the stance
            # is confirmed; before, the reference kept descending).
            remaining = max(target.time_to_touchdown_s, s.min_horizon_s)
            depth = speed * (remaining - target.time_to_touchdown_s)
            goal_velocity = -speed if depth < SOLE_PRESS_M else 0.0
            goal = ground_m - min(depth, SOLE_PRESS_M)
        self._vertical = advance(
            self._vertical,
            np.array([goal]),
            np.array([goal_velocity]),
            remaining,
            dt_s,
            s.min_horizon_s,
        )

    def sole_reference_in_world(self, origin_in_world: FloatArray) -> FloatArray:
        """The sole centre the leg should be at now (3,) in [m]."""
        xy = self._horizontal.position_m + origin_in_world[:2]
        return np.array([xy[0], xy[1], self._vertical.position_m[0]])

    def torques(
        self,
        time_s: float,
        dt_s: float,
        sole_target_in_world: FloatArray,
        sole_rotation_in_world: FloatArray,
        base_position_in_world: FloatArray,
        base_rotation_in_world: FloatArray,
        leg_angles_rad: FloatArray,
        leg_rates_rad_s: FloatArray,
        feedforward_Nm: FloatArray | None = None,
    ) -> FloatArray:
        """Joint PD towards the IK of the sole target plus a feedforward torque.

        The PD gains and the feedforward are ramped up together after liftoff.

        Args:
            time_s: Now in [s].
            dt_s: Step in [s].
            sole_target_in_world: Wanted sole centre (3,) in [m].
            sole_rotation_in_world: Wanted sole orientation (3, 3).
            base_position_in_world: Measured base origin (3,) in [m].
            base_rotation_in_world: Measured base orientation (3, 3).
            leg_angles_rad: Measured leg angles (n_leg,) in [rad].
            leg_rates_rad_s: Measured leg rates (n_leg,) in [rad/s].
            feedforward_Nm: Torque added to the PD (n_leg,) in [N·m] (the rotors'
                armature·q̈_ref, :mod:`.stabilised`); None for none.

        Returns:
            Leg joint torques (n_leg,) in [N·m].
        """
        position = base_rotation_in_world.T @ (sole_target_in_world - base_position_in_world)
        rotation = base_rotation_in_world.T @ sole_rotation_in_world
        q_ref = self._solve(position, rotation, time_s)
        if self._lower_rad is not None or self._upper_rad is not None:
            q_ref = np.clip(q_ref, self._lower_rad, self._upper_rad)
        if feedforward_Nm is None:
            feedforward_Nm = np.zeros_like(q_ref)
        dq_ref = (q_ref - self._q_ref) / dt_s
        self._q_ref = q_ref
        ramp_s = self.settings.gain_ramp_s
        age = time_s - self._liftoff_s
        scale = 1.0 if ramp_s <= 0.0 else min(1.0, age / ramp_s)
        return np.asarray(
            scale
            * (
                self.kp_Nm_rad * (q_ref - leg_angles_rad)
                + self.kv_Nms_rad * (dq_ref - leg_rates_rad_s)
                + feedforward_Nm
            ),
            dtype=float,
        )

    def _solve(self, position: FloatArray, rotation: FloatArray, time_s: float) -> FloatArray:
        """IK of the target; an unreachable target is pulled towards the hip until it fits."""
        target = position
        for _ in range(REACH_RETRIES):
            try:
                return self.ik.solve(target, rotation, self._q_ref, time_s)
            except ReachError:
                target = self._hip_in_body + REACH_SHRINK * (target - self._hip_in_body)
        return self._q_ref.copy()


def _yaw_rad(rotation: FloatArray) -> float:
    """Heading in [rad] of a rotation's x axis about the world z."""
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


def swing_origin(state: MeasuredState, relative_to_pelvis: bool) -> tuple[FloatArray, FloatArray]:
    """The swing's planning origin (3,) in [m] and its velocity (3,) in [m/s], in the world.

    Args:
        state: The measured state.
        relative_to_pelvis: Whether the swing is planned relative to the pelvis: the
            origin is then the measured pelvis, else the world origin.
    """
    if relative_to_pelvis:
        return state.base_position_in_world, state.base_velocity_in_world
    return np.zeros(3), np.zeros(3)


def swing_target(
    prediction: TouchdownPrediction,
    com_in_world: FloatArray,
    origin_in_world: FloatArray,
    relative_to_pelvis: bool,
    touchdown_relative_speed_ratio: float,
) -> SwingTarget:
    """Where and how the swing foot should land, from the predicted touchdown.

    Args:
        prediction: The foot's predicted touchdown.
        com_in_world: The measured CoM (3,) in [m].
        origin_in_world: The planning origin now (3,) in [m]: the pelvis, or the world origin.
        relative_to_pelvis: Whether the swing is planned relative to the pelvis.
        touchdown_relative_speed_ratio: Horizontal foot velocity at touchdown relative
            to the pelvis, as a multiple of the CoM velocity.
    """
    if relative_to_pelvis:
        # The pelvis keeps its offset from the CoM through the flight.
        origin_td = prediction.com_at_touchdown_in_world - (com_in_world - origin_in_world)
    else:
        origin_td = origin_in_world
    ratio = touchdown_relative_speed_ratio
    velocity = prediction.takeoff_velocity_in_world[:2]
    relative = ratio * velocity if relative_to_pelvis else (1 + ratio) * velocity
    return SwingTarget(
        prediction.time_to_touchdown_s, prediction.foot_in_world, origin_td, relative
    )
