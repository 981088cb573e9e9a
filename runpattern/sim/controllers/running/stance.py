"""The stance leg of the stabilised running controller: the wrench it asks of the ground.

Vertical force on the paper's sinusoid M(g + z̈_ref) (eqs 1–2) plus PD on the
CoM height; horizontal force along the foot-to-CoM line (zero moment about the
CoM, eq. 11); trunk roll, pitch and yaw held by foot moments clipped to the
sole, the remainder made by tilting the force. Also the two parts that act on
the reflected rotor inertia (docs/controller.md, "Rotor inertia"): the rotors'
share armature·q̈ of the joint torques, and the slip damping towards the rates
of a planted leg. The wrench algebra itself is in :mod:`.stance_force`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from runpattern.pattern.vertical import VerticalSolution
from runpattern.robot.model import BASE_NV, IDENTITY_QUATERNION_XYZW, RobotModel, import_pinocchio

from .estimate import MeasuredState
from .options import StabilisedGains, StabilisedOptions
from .stance_force import (
    SoleLimits,
    StanceWrench,
    clip_moment_to_sole,
    clip_to_friction_cone,
    leg_joint_accelerations,
    planted_leg_rates,
    tilt_for_moment,
)

__all__ = [
    "MIN_COM_HEIGHT_M",
    "attitude_moment_Nm",
    "base_twist_in_base",
    "free_floating_joint_inertias_kgm2",
    "pendulum_wrench",
    "rotor_torques_Nm",
    "slip_damping_torques_Nm",
    "stance_ramp",
    "vertical_force_N",
]

FloatArray = NDArray[np.float64]

MIN_COM_HEIGHT_M = 1e-3
"""Smallest CoM height above a sole in [m] used in the pendulum direction (eq. 11)."""


def attitude_moment_Nm(
    state: MeasuredState, gains: StabilisedGains, options: StabilisedOptions
) -> FloatArray:
    """Wanted moment on the trunk about the CoM (3,) in [N·m], world axes (PD on the attitude)."""
    if not options.trunk_moment:
        return np.zeros(3)
    error = state.base_rpy_rad.copy()
    rate = state.base_angular_velocity_in_world.copy()
    if not options.yaw_feedback:
        error[2] = rate[2] = 0.0
    return np.asarray(
        -np.asarray(gains.attitude_kp_Nm_rad) * error
        - np.asarray(gains.attitude_kv_Nms_rad) * rate,
        dtype=float,
    )


def pendulum_wrench(
    state: MeasuredState,
    leg: int,
    vertical_N: float,
    moment_Nm: FloatArray,
    limits: SoleLimits,
    tilt_remainder: bool,
) -> StanceWrench:
    """Pendulum force with vertical part F_z, moment clipped to the sole, remainder by tilting.

    Args:
        state: The measured state.
        leg: Index of the stance leg (:attr:`~runpattern.side.Side.index`).
        vertical_N: Wanted vertical force F_z in [N] (negative is taken as 0).
        moment_Nm: Wanted moment about the CoM (3,) in [N·m].
        limits: Sole and friction limits.
        tilt_remainder: Make what the sole cannot carry by tilting the force.
    """
    sole = state.sole_position_in_world[leg]
    lever = state.com_in_world - sole
    height = max(float(lever[2]), MIN_COM_HEIGHT_M)
    fz = max(vertical_N, 0.0)
    # eq. 11: F_x/F_z = x/z, the force points at the CoM (no moment about it).
    force = np.array([fz * lever[0] / height, fz * lever[1] / height, fz])
    rotation = state.sole_rotation_in_world[leg]
    foot_moment = clip_moment_to_sole(moment_Nm, fz, rotation, limits)
    remainder = moment_Nm - foot_moment
    if tilt_remainder:
        force = force + tilt_for_moment(remainder, lever)
    force = clip_to_friction_cone(force, limits.friction_coefficient)
    made = foot_moment + _cross(sole - state.com_in_world, force)
    return StanceWrench(force, foot_moment, moment_Nm - made)


def stance_ramp(time_since_touchdown_s: float, ramp_s: float) -> float:
    """Share in [0, 1] of the stance force and slip damping applied after touchdown.

    Rises linearly from 0 at the touchdown to 1 after ``ramp_s`` [s] (0: at once),
    so the stance leg takes over the load from the landing foot without a step.

    Args:
        time_since_touchdown_s: Time since the stance began in [s].
        ramp_s: Duration of the ramp in [s].
    """
    if ramp_s <= 0.0:
        return 1.0
    return float(min(max(time_since_touchdown_s / ramp_s, 0.0), 1.0))


def vertical_force_N(
    vertical: VerticalSolution,
    time_since_touchdown_s: float,
    state: MeasuredState,
    sole_z_m: float,
    mass_kg: float,
    height_offset_m: float,
    gains: StabilisedGains,
) -> float:
    """M(g + z̈_ref) plus PD on the CoM height in [N], the reference on eqs 1–2.

    Args:
        vertical: The pattern's vertical solution (α, ω, φ_A, l0).
        time_since_touchdown_s: Time since this stance began in [s].
        state: The measured state.
        sole_z_m: Height of the stance sole in [m].
        mass_kg: Robot mass M in [kg].
        height_offset_m: Whole-body CoM height minus the pendulum's l in [m].
        gains: The height PD gains.
    """
    v = vertical
    theta = v.support_start_phase_rad + v.omega_rad_s * time_since_touchdown_s
    sin, cos = np.sin(theta), np.cos(theta)
    z_ref = sole_z_m + v.leg_length_m + v.alpha_m * sin + height_offset_m
    zdot_ref = v.alpha_m * v.omega_rad_s * cos
    feedforward = mass_kg * (v.gravity_m_s2 - v.alpha_m * v.omega_rad_s**2 * sin)
    feedback = gains.height_kp_N_m * (z_ref - state.com_in_world[2]) + gains.height_kv_Ns_m * (
        zdot_ref - state.mass_velocity_in_world[2]
    )
    return float(feedforward + feedback)


def slip_damping_torques_Nm(
    state: MeasuredState,
    leg: int,
    dq_leg_rad_s: FloatArray,
    damping_Nms_rad: FloatArray,
) -> FloatArray:
    """−D·(q̇ − q̇_planted) (n_leg,) in [N·m]: resists the sole's slip and twist.

    q̇_planted = −J_leg⁻¹·J_base·v_base are the rates that keep the sole still
    while the base moves as measured, so the damping acts only on the sole's
    motion relative to the ground, through the leg.

    Args:
        state: The measured state.
        leg: Index of the stance leg.
        dq_leg_rad_s: The leg's joint rates (n_leg,) in [rad/s].
        damping_Nms_rad: D per leg joint (n_leg,) in [N·m·s/rad] (rate · the joint's
            free-floating inertia, so D·dt stays below the inertia the joint feels).
    """
    if not np.any(damping_Nms_rad > 0.0):
        return np.zeros(len(dq_leg_rad_s))
    velocity_b, omega_b = base_twist_in_base(state)
    twist_b = np.concatenate((velocity_b, omega_b))
    planted = planted_leg_rates(state.leg_jacobians[leg], state.base_jacobians[leg], twist_b)
    return np.asarray(-damping_Nms_rad * (dq_leg_rad_s - planted), dtype=float)


def free_floating_joint_inertias_kgm2(
    robot: RobotModel, posture_rad: FloatArray, rotor_share: float
) -> FloatArray:
    """Each actuated joint's smallest inertia (n,) in [kg·m²], robot joint order, rotors included.

    1 / (M⁻¹)_ii of the free-floating joint-space inertia M at the posture (links by
    pinocchio's CRBA, the base and every other joint free, ``rotor_share`` of the
    reflected rotor inertia on the diagonal): the inertia a torque on that joint
    alone meets, the least it can feel (a planted foot or a stiff neighbour only
    adds to it). A damping D on the joint stepped every dt stays stable while
    D·dt is well below it.

    Args:
        robot: The robot model (armature from its actuators.yaml, if any).
        posture_rad: Every actuated joint's angle in the robot's joint order (n,) in [rad].
        rotor_share: Share of the reflected rotor inertia the simulated joints carry
            (1 with the rotors modelled, 0 without).
    """
    pin = import_pinocchio()
    model = pin.Model(robot.model)
    model.armature[:] = 0.0
    q = robot.q_from(np.zeros(3), IDENTITY_QUATERNION_XYZW, posture_rad)
    upper = np.triu(np.asarray(pin.crba(model, model.createData(), q), dtype=float))
    mass_matrix = upper + np.triu(upper, 1).T  # CRBA fills the upper triangle
    mass_matrix[BASE_NV:, BASE_NV:] += np.diag(rotor_share * robot.armature_kgm2)
    return np.asarray(1.0 / np.diag(np.linalg.inv(mass_matrix))[BASE_NV:], dtype=float)


def rotor_torques_Nm(
    state: MeasuredState,
    leg: int,
    armature_kgm2: FloatArray,
    base_acceleration_in_world: FloatArray,
    sole_acceleration_in_world: FloatArray | None,
) -> FloatArray:
    """The rotors' share armature·q̈ (n_leg,) in [N·m] of a leg's joint torques.

    q̈ makes the sole accelerate as wanted (None: planted) while the base moves
    with the given linear acceleration and no angular acceleration; in
    pinocchio's base-frame convention that base acceleration is Rᵀ·p̈ − ω_b × v_b.

    Args:
        state: The measured state.
        leg: Index of the leg.
        armature_kgm2: The leg joints' simulated armature (n_leg,) in [kg·m²].
        base_acceleration_in_world: Wanted base acceleration (3,) in [m/s²].
        sole_acceleration_in_world: Wanted sole acceleration (3,) in [m/s²], or None.
    """
    rotation = state.base_rotation_in_world
    velocity_b, omega_b = base_twist_in_base(state)
    base_acceleration = np.zeros(6)
    base_acceleration[:3] = rotation.T @ base_acceleration_in_world - _cross(omega_b, velocity_b)
    sole = None
    if sole_acceleration_in_world is not None:
        sole = np.concatenate((sole_acceleration_in_world, np.zeros(3)))
    ddq = leg_joint_accelerations(
        state.leg_jacobians[leg],
        state.base_jacobians[leg],
        base_acceleration,
        state.sole_drift_acceleration_in_world[leg],
        sole,
    )
    return np.asarray(armature_kgm2 * ddq, dtype=float)


def base_twist_in_base(state: MeasuredState) -> tuple[FloatArray, FloatArray]:
    """The base's velocity (3,) in [m/s] and angular velocity (3,) in [rad/s], base axes.

    Pinocchio's free-flyer velocity convention (see :mod:`.estimate`).
    """
    rotation = state.base_rotation_in_world
    return (
        rotation.T @ state.base_velocity_in_world,
        rotation.T @ state.base_angular_velocity_in_world,
    )


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Cross product a × b of two (3,) vectors (np.cross is slow on single vectors)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )
