"""The stabilised running controller: stance force control, measured foot placement, swing IK.

Not the paper's controller (that is :mod:`..paper.pd`, joint PD on the IK
references, eq. 23), but one built from the paper's own laws that runs the
HRP1-class robot at 3.3 m/s in pybullet. It puts together the parts of this
package: event-driven phases (:mod:`.phases`, advanced by :mod:`.leg_events`),
the stance leg in force control on the paper's force sinusoid with trunk
attitude by foot moments (:mod:`.stance`), foot placement by eq. 14 and the
lateral law on the measured CoM (:mod:`.placement`), the swing leg on a path relative to the pelvis
(:mod:`.swing`), the arms by eq. 24 (:mod:`.arms`), each joint's gravity of the
links beyond it, and the compensation of the rotor inertia the simulator
models (``armature_scale``), with the landing leg handed over from holding its
sole (:mod:`.landing`). Before the pattern's start time both legs track the IK
references by PD with the planned force split by the lever rule
(:mod:`.double_support`).
docs/controller.md, "The stabilised running controller", says what each part
was measured to be worth; every part is switchable through
:class:`~.options.StabilisedOptions`.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError
from runpattern.kinematics.leg_ik import LegIK, make_leg_ik
from runpattern.kinematics.whole_body import HELD_JOINT_LIMIT_MARGIN_RAD
from runpattern.pattern.running import RunningSolution
from runpattern.pattern.trajectory import Pattern
from runpattern.robot.model import RobotModel
from runpattern.side import SIDES, Side

from ...backend import BaseState, FootContacts
from ..base import Controller, JointReferences
from ..gains import PDGain
from .double_support import DoubleSupport
from .estimate import MeasuredState, StateEstimator
from .landing import LandingHold
from .leg_events import LegEvents
from .options import StabilisedGains, StabilisedOptions
from .phases import LegPhases
from .placement import PlacementPlanner, predict_touchdown
from .stance import (
    attitude_moment_Nm,
    free_floating_joint_inertias_kgm2,
    pendulum_wrench,
    rotor_torques_Nm,
    slip_damping_torques_Nm,
    stance_ramp,
    vertical_force_N,
)
from .stance_force import StanceWrench, joint_torques_from_wrench
from .swing import SwingLeg, SwingTarget, swing_origin, swing_target
from .upper_body import UpperBodyLimits, build_upper_body

__all__ = [
    "GRID_TOLERANCE_S",
    "JOINT_LIMIT_MARGIN_RAD",
    "POSTURE_LIMIT_MARGIN_RAD",
    "StabilisedController",
]

FloatArray = NDArray[np.float64]

GRID_TOLERANCE_S = 1e-12
"""Largest difference in [s] between the references' period and the control step."""

JOINT_LIMIT_MARGIN_RAD = 0.02
"""Least distance in [rad] of every joint target (swing legs, arms, posture) from its limits."""

POSTURE_LIMIT_MARGIN_RAD = HELD_JOINT_LIMIT_MARGIN_RAD - JOINT_LIMIT_MARGIN_RAD
"""Further distance in [rad] of a held (posture) target from its limits: held joints sit
where the references hold them (``kinematics.whole_body.HELD_JOINT_LIMIT_MARGIN_RAD``)."""


class StabilisedController(Controller):
    """Runs a humanoid on a running solution and its pattern, from the measured state.

    Args:
        robot: The robot model (pinocchio).
        solution: The solved running problem (timing, α, ω, placement laws).
        pattern: The solution's pattern (the planned force before the start time).
        joint_gains: PD gains per joint name (swing legs, arms, double support), every
            actuated joint, e.g. from
            :func:`~runpattern.sim.controllers.factory.controller_gains`.
        options: Switches and settings.
        gains: Height and attitude gains.
        fixed_gain_joints: Joints whose ``joint_gains`` were set by the user (``sim.gains``):
            the arm joints among them keep those gains; every other arm joint gets
            gains from its inertia (:mod:`.arm_gains`).
    """

    name = "stabilised"

    def __init__(
        self,
        robot: RobotModel,
        solution: RunningSolution,
        pattern: Pattern,
        joint_gains: Mapping[str, PDGain],
        options: StabilisedOptions | None = None,
        gains: StabilisedGains | None = None,
        fixed_gain_joints: frozenset[str] = frozenset(),
    ) -> None:
        self.robot = robot
        self.solution = solution
        self.pattern = pattern
        self.joint_gains: Mapping[str, PDGain] = dict(joint_gains)
        self.options = options or StabilisedOptions()
        self.gains = gains or StabilisedGains()
        self.fixed_gain_joints = fixed_gain_joints
        self._mass_kg = robot.total_mass_kg
        self._offset_m = robot.description.pendulum.height_offset_m
        self._limits = self.options.sole_limits()
        self._iks = tuple(make_leg_ik(robot, side.value) for side in SIDES)
        self.phases = LegPhases()
        self._kp = np.zeros(0)
        self._kv = np.zeros(0)

    @property
    def kp_Nm_rad(self) -> FloatArray:
        """Joint PD stiffness (n,) in [N·m/rad] in the references' joint order (after reset)."""
        return self._kp

    @property
    def kv_Nms_rad(self) -> FloatArray:
        """Joint PD damping (n,) in [N·m·s/rad] in the references' joint order (after reset)."""
        return self._kv

    @property
    def events(self) -> list[tuple[float, str, str]]:
        """(time [s], side, "touchdown"/"liftoff") of every phase change, for analysis."""
        return self.phases.events

    # ------------------------------------------------------------------ reset

    def reset(self, references: JointReferences, dt_s: float) -> None:
        """Prepare a run: joint order, gains, posture, the start state of both legs."""
        if abs(references.dt_s - dt_s) > GRID_TOLERANCE_S:
            raise SimulationError(
                f"references sampled every {references.dt_s} s, controller steps {dt_s} s: "
                "resample them first"
            )
        self._dt_s = dt_s
        self._names = references.joint_names
        missing = [name for name in self._names if name not in self.joint_gains]
        if missing:
            raise SimulationError(
                f"no PD gains for joints {missing}; given: {sorted(self.joint_gains)}"
            )
        self._estimator = StateEstimator(self.robot, self._names)
        self._kp = np.array([self.joint_gains[name].kp_Nm_rad for name in self._names])
        self._kv = np.array([self.joint_gains[name].kv_Nms_rad for name in self._names])
        self._armature_kgm2 = self.robot.armature_kgm2[self._estimator.to_model]
        to_model = self._estimator.to_model
        self._lower_rad = self.robot.lower_limits_rad[to_model] + JOINT_LIMIT_MARGIN_RAD
        self._upper_rad = self.robot.upper_limits_rad[to_model] - JOINT_LIMIT_MARGIN_RAD
        # Held joints well inside their limits (grippers and elbows rest on a stop at 0
        # in the references; 0.02 rad inside, the swinging arm still pushed them onto it).
        self._posture = np.clip(
            references.q_ref_rad[0],
            self._lower_rad + POSTURE_LIMIT_MARGIN_RAD,
            self._upper_rad - POSTURE_LIMIT_MARGIN_RAD,
        )
        # The slip damping's scale: each joint's own inertia, links and simulated rotors.
        robot_order = self._posture[to_model.argsort()]
        self._slip_inertia_kgm2 = free_floating_joint_inertias_kgm2(
            self.robot, robot_order, self.options.armature_scale
        )[to_model]
        self._q_ref = references.q_ref_rad
        self._dq_ref = references.dq_ref_rad_s
        self._legs = self._estimator.leg_array_indices
        leg_set = set(np.concatenate(self._legs).tolist())
        self._others = np.array([i for i in range(len(self._names)) if i not in leg_set])
        self._swings = tuple(
            self._make_swing(indices, ik) for indices, ik in zip(self._legs, self._iks, strict=True)
        )
        self._upper_body = build_upper_body(
            self.robot,
            self._estimator,
            self._others,
            UpperBodyLimits(self._posture, self._lower_rad, self._upper_rad),
            self.solution.problem,
            self.options,
            self.gains.arm_hip_gain,
            self.fixed_gain_joints,
            dt_s,
            self._kp,
            self._kv,
        )
        self.phases = LegPhases()
        self._landing = LandingHold(self.options.touchdown_vertical_speed_m_s)
        self._leg_events = LegEvents(
            self.phases,
            self._swings,
            self._landing,
            self._legs,
            self.solution.problem.support_time_s,
            self.options.liftoff_lead_s,
            self.options.touchdown_window_s,
            self.options.swing_relative_to_pelvis,
        )
        self._double_support = DoubleSupport(
            self.pattern,
            self._q_ref,
            self._dq_ref,
            self._kp,
            self._kv,
            self._legs,
            self._mass_kg,
            self.solution.problem.gravity_m_s2,
            dt_s,
        )
        self._planner = PlacementPlanner(
            self.solution,
            self._offset_m,
            dt_s,
            self.options.speed_scale,
            self.options.lateral_feedback_sign,
        )

    def _make_swing(self, indices: NDArray[np.int64], ik: LegIK) -> SwingLeg:
        settings = self.options.swing_settings(self.solution.problem.swing_height_m)
        return SwingLeg(
            ik,
            settings,
            self._kp[indices],
            self._kv[indices],
            self._lower_rad[indices],
            self._upper_rad[indices],
        )

    # ------------------------------------------------------------------ step

    def torques(
        self,
        t: float,
        q: FloatArray,
        dq: FloatArray,
        base_state: BaseState,
        contacts: FootContacts,
    ) -> FloatArray:
        """Joint torques (n,) in [N·m] for the coming step."""
        state = self._estimator.measure(base_state, q, dq)
        tau = np.zeros(len(self._names))
        start_s = self.solution.problem.start_time_s
        if t < start_s - 0.5 * self._dt_s:
            self._double_support.torques(t, state, q, dq, tau)
        else:
            if not self.phases.started:
                self._leg_events.begin_running(t, state, q)
            self._leg_events.update(t, state, q, contacts)
            self._single_support(t, state, q, dq, tau)
        tau[self._others] = self._upper_body.torques(
            t, state, q, dq, self._legs, self._kp, self._kv, self.phases.started
        )
        return tau

    # ------------------------------------------------------------------ legs

    def _single_support(
        self, t: float, state: MeasuredState, q: FloatArray, dq: FloatArray, tau: FloatArray
    ) -> None:
        """After the start time: stance legs in force control, swing legs on their paths."""
        o = self.options
        moment = attitude_moment_Nm(state, self.gains, o)
        wrenches: dict[Side, StanceWrench] = {}
        ramps = {
            side: stance_ramp(self.phases.time_since_touchdown_s(side, t), o.stance_force_ramp_s)
            for side in SIDES
        }
        for side in SIDES:
            if not self.phases.in_stance(side):
                continue
            leg = side.index
            since_s = self.phases.time_since_touchdown_s(side, t)
            fz = ramps[side] * vertical_force_N(
                self.solution.vertical,
                since_s,
                state,
                float(state.sole_position_in_world[leg, 2]),
                self._mass_kg,
                self._offset_m,
                self.gains,
            )
            wrenches[side] = pendulum_wrench(state, leg, fz, moment, self._limits, o.tilt_remainder)
        force = sum((w.force_N for w in wrenches.values()), np.zeros(3))
        gravity = np.array([0.0, 0.0, -self.solution.problem.gravity_m_s2])
        # The body is taken to accelerate like the CoM under the commanded force.
        acceleration_in_world = force / self._mass_kg + gravity
        for side in SIDES:
            leg = side.index
            indices = self._legs[leg]
            if side in wrenches:
                tau[indices] = joint_torques_from_wrench(
                    state.leg_jacobians[leg], wrenches[side].wrench
                )
                if o.stance_rotor_feedforward and o.armature_scale:
                    tau[indices] += self._rotor_torques(leg, state, acceleration_in_world, None)
                # Ramped in with the force: at first touch the leg still moves, and full
                # damping towards the planted rates kicked it off the ground.
                damping = (
                    ramps[side] * o.stance_slip_damping_rate_1_s * self._slip_inertia_kgm2[indices]
                )
                tau[indices] += slip_damping_torques_Nm(state, leg, dq[indices], damping)
                if o.landing_hold and ramps[side] < 1.0:
                    # The landing leg hands over from holding its sole on the ground.
                    hold = self._landing.torques(
                        leg,
                        self._swings[leg],
                        self._iks[leg].chain.sole_rotation_in_body,
                        t,
                        self._dt_s,
                        state,
                        q[indices],
                        dq[indices],
                    )
                    tau[indices] = ramps[side] * tau[indices] + (1.0 - ramps[side]) * hold
            else:
                tau[indices] = self._swing_torques(side, t, state, q, dq, acceleration_in_world)
            # The legs are not massless: each joint also holds the links beyond it.
            tau[indices] += state.gravity_torques_Nm[indices]

    def _rotor_torques(
        self,
        leg: int,
        state: MeasuredState,
        base_acceleration_in_world: FloatArray,
        sole_acceleration_in_world: FloatArray | None,
    ) -> FloatArray:
        """The simulated rotors' share of a leg's torques, see :func:`.stance.rotor_torques_Nm`."""
        armature = self.options.armature_scale * self._armature_kgm2[self._legs[leg]]
        return rotor_torques_Nm(
            state, leg, armature, base_acceleration_in_world, sole_acceleration_in_world
        )

    # ------------------------------------------------------------------ swing

    def _swing_origin(self, state: MeasuredState) -> tuple[FloatArray, FloatArray]:
        """Planning origin and its velocity: the measured pelvis, or the world origin."""
        return swing_origin(state, self.options.swing_relative_to_pelvis)

    def _swing_target(self, side: Side, t: float, state: MeasuredState) -> SwingTarget:
        liftoff_s = (self._swings[0].liftoff_s, self._swings[1].liftoff_s)
        prediction = predict_touchdown(self._planner, side, t, state, self.phases, liftoff_s)
        origin, _ = self._swing_origin(state)
        return swing_target(
            prediction,
            state.com_in_world,
            origin,
            self.options.swing_relative_to_pelvis,
            self.options.touchdown_relative_speed_ratio,
        )

    def _swing_torques(
        self,
        side: Side,
        t: float,
        state: MeasuredState,
        q: FloatArray,
        dq: FloatArray,
        base_acceleration_in_world: FloatArray,
    ) -> FloatArray:
        leg = side.index
        swing = self._swings[leg]
        swing.step(self._swing_target(side, t, state), self._dt_s)
        origin, _ = self._swing_origin(state)
        indices = self._legs[leg]
        feedforward = None
        if self.options.swing_rotor_feedforward and self.options.armature_scale:
            origin_acceleration = (
                base_acceleration_in_world if self.options.swing_relative_to_pelvis else np.zeros(3)
            )
            sole = swing.sole_reference_acceleration_m_s2(origin_acceleration)
            feedforward = self._rotor_torques(leg, state, base_acceleration_in_world, sole)
        return swing.torques(
            t,
            self._dt_s,
            swing.sole_reference_in_world(origin),
            swing.sole_rotation_in_world(self._iks[leg].chain.sole_rotation_in_body, t),
            state.base_position_in_world,
            state.base_rotation_in_world,
            q[indices],
            dq[indices],
            feedforward,
        )

    # ------------------------------------------------------------------ diagnostics

    def diagnostics(self, since_s: float = 0.0) -> dict[str, float]:
        """Eq. 24's k_arm commanded and realised from ``since_s`` [s] on (:class:`.UpperBody`)."""
        return self._upper_body.diagnostics(since_s)
