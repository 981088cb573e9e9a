"""Stance-leg force control: ground wrenches that the sole can carry, mapped to joint torques.

The stabilised controller commands each stance foot's ground reaction as a
wrench [F; M] at the sole centre (world axes, moment about the sole origin).
A wrench is only realisable if the centre of pressure stays inside the sole and
the force inside the friction cone, so the moment is clipped to the sole
(|M_x| ≤ F_z·w/2, |M_y| ≤ F_z·l/2 in sole axes, since a normal force at the
centre of pressure (c_x, c_y) has moment (c_y·F_z, −c_x·F_z) about the sole
origin), the yaw moment to torsional friction, and the horizontal force to
μ·F_z. What the foot cannot make of a wanted moment about the CoM is made by
tilting the force instead ((p − c) × ΔF, docs/controller.md, "The stabilised running controller").

The joint torques follow from the principle of virtual work: a massless leg
holding the ground wrench W needs τ = −Jᵀ·W, J the sole's frame Jacobian
(LOCAL_WORLD_ALIGNED, linear rows first) restricted to the leg's joint columns.

A geared joint also spends N²·I_rotor·q̈ on its own rotor (the reflected
inertia, ``model.armature``), which −Jᵀ·W does not include. A planted sole
does not accelerate, J_leg·q̈ + J_base·a_base + J̇·v = 0, so the stance leg's
joint accelerations follow from the base's acceleration
(:func:`leg_joint_accelerations`), and the rotor torque from them; the same
relation with the swing path's acceleration gives the swing leg's. At the
velocity level, J_leg·q̇ + J_base·v_base = 0 gives the rates of a leg whose sole
does not slip (:func:`planted_leg_rates`); damping the measured rates towards
them resists the sole's slip and twist through the leg.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

__all__ = [
    "SoleLimits",
    "StanceWrench",
    "clip_moment_to_sole",
    "clip_to_friction_cone",
    "joint_torques_from_wrench",
    "leg_joint_accelerations",
    "planted_leg_rates",
    "tilt_for_moment",
]

FloatArray = NDArray[np.float64]

MIN_LEVER_HEIGHT_M = 0.05
"""Smallest CoM height above the sole in [m] used when tilting the force (avoids division by 0)."""


@dataclass(frozen=True)
class SoleLimits:
    """What one sole can carry.

    Attributes:
        half_length_m: Usable half length of the sole along its x axis in [m].
        half_width_m: Usable half width along its y axis in [m].
        friction_coefficient: Usable Coulomb coefficient μ for the force (dimensionless).
        torsion_radius_m: Lever in [m] of torsional friction: |M_z| ≤ μ·F_z·radius.
    """

    half_length_m: float
    half_width_m: float
    friction_coefficient: float
    torsion_radius_m: float

    def __post_init__(self) -> None:
        for name in ("half_length_m", "half_width_m", "friction_coefficient", "torsion_radius_m"):
            value = getattr(self, name)
            if not value >= 0.0:
                raise SimulationError(f"SoleLimits.{name} = {value!r}: must be non-negative")


@dataclass(frozen=True)
class StanceWrench:
    """A realisable ground wrench on one foot.

    Attributes:
        force_N: Ground reaction force on the robot (3,) in [N], world axes.
        moment_Nm: Ground reaction moment about the sole origin (3,) in [N·m], world axes.
        unmet_moment_Nm: Part of the wanted moment about the CoM in [N·m] that
            neither the sole nor the tilt could make (3,).
    """

    force_N: FloatArray
    moment_Nm: FloatArray
    unmet_moment_Nm: FloatArray

    @property
    def wrench(self) -> FloatArray:
        """[F; M] (6,) in [N] and [N·m], the order of the Jacobian's rows."""
        return np.concatenate((self.force_N, self.moment_Nm))


def clip_moment_to_sole(
    moment_Nm: FloatArray, normal_force_N: float, sole_rotation: FloatArray, limits: SoleLimits
) -> FloatArray:
    """The moment about the sole origin nearest the wanted one that the sole can carry.

    Args:
        moment_Nm: Wanted moment (3,) in [N·m], world axes.
        normal_force_N: Normal force F_z in [N] (no moment is possible without it).
        sole_rotation: Sole orientation (3, 3), sole axes to world axes.
        limits: The sole's size and friction.

    Returns:
        The clipped moment (3,) in [N·m], world axes.
    """
    fz = max(normal_force_N, 0.0)
    in_sole = sole_rotation.T @ moment_Nm
    bound = np.array(
        [
            fz * limits.half_width_m,  # centre of pressure within ±w/2 across the sole
            fz * limits.half_length_m,  # within ±l/2 along it
            fz * limits.friction_coefficient * limits.torsion_radius_m,
        ]
    )
    return np.asarray(sole_rotation @ np.clip(in_sole, -bound, bound), dtype=float)


def clip_to_friction_cone(force_N: FloatArray, friction_coefficient: float) -> FloatArray:
    """Scale the horizontal part of a force into the cone |F_xy| ≤ μ·F_z; F_z ≥ 0.

    Args:
        force_N: Wanted force (3,) in [N], world axes (z up, normal of the ground).
        friction_coefficient: μ (dimensionless).

    Returns:
        The clipped force (3,) in [N].
    """
    fz = max(float(force_N[2]), 0.0)
    horizontal = force_N[:2]
    norm = float(np.hypot(horizontal[0], horizontal[1]))
    limit = friction_coefficient * fz
    scale = 1.0 if norm <= limit else limit / norm
    return np.array([horizontal[0] * scale, horizontal[1] * scale, fz])


def tilt_for_moment(moment_Nm: FloatArray, sole_to_com_m: FloatArray) -> FloatArray:
    """Horizontal force change whose moment about the CoM is the given roll/pitch moment.

    With r = p − c (sole relative to CoM, r_z < 0) and ΔF = (a, b, 0),
    r × ΔF = (−r_z·b, r_z·a, r_x·b − r_y·a); so a = M_y/r_z, b = −M_x/r_z. The yaw
    moment is not made by the tilt.

    Args:
        moment_Nm: Wanted moment about the CoM (3,) in [N·m]; only x and y are used.
        sole_to_com_m: c − p, the CoM relative to the sole (3,) in [m].

    Returns:
        ΔF (3,) in [N], with ΔF_z = 0.
    """
    r_z = -max(float(sole_to_com_m[2]), MIN_LEVER_HEIGHT_M)
    return np.array([moment_Nm[1] / r_z, -moment_Nm[0] / r_z, 0.0])


def joint_torques_from_wrench(jacobian_leg: FloatArray, wrench: FloatArray) -> FloatArray:
    """τ = −Jᵀ·W: leg torques that hold the ground wrench W at the sole.

    Args:
        jacobian_leg: Sole frame Jacobian (6, n_leg) over the leg's joint columns,
            LOCAL_WORLD_ALIGNED (linear rows first).
        wrench: Ground wrench on the robot [F; M] (6,) in [N] and [N·m].

    Returns:
        Leg joint torques (n_leg,) in [N·m].
    """
    return np.asarray(-(jacobian_leg.T @ wrench), dtype=float)


def leg_joint_accelerations(
    jacobian_leg: FloatArray,
    jacobian_base: FloatArray,
    base_acceleration: FloatArray,
    sole_drift_acceleration: FloatArray,
    sole_acceleration: FloatArray | None = None,
) -> FloatArray:
    """Leg joint accelerations giving a sole acceleration: q̈ = J_leg⁻¹·(a − J_base·a_base − J̇·v).

    Args:
        jacobian_leg: Sole Jacobian (6, n_leg) over the leg's joint columns,
            LOCAL_WORLD_ALIGNED (linear rows first).
        jacobian_base: Sole Jacobian (6, 6) over the free flyer's columns.
        base_acceleration: Free-flyer acceleration (6,) in pinocchio's base-frame
            convention, linear [m/s²] then angular [rad/s²].
        sole_drift_acceleration: J̇·v (6,), linear [m/s²] then angular [rad/s²].
        sole_acceleration: Wanted sole acceleration a (6,), linear [m/s²] (world
            axes) then angular [rad/s²]; None for a planted sole (a = 0).

    Returns:
        Leg joint accelerations (n_leg,) in [rad/s²] (least squares for a leg that
        is not 6-DoF or is singular).
    """
    wanted = np.zeros(6) if sole_acceleration is None else sole_acceleration
    return _solve_leg(
        jacobian_leg, wanted - jacobian_base @ base_acceleration - sole_drift_acceleration
    )


def planted_leg_rates(
    jacobian_leg: FloatArray, jacobian_base: FloatArray, base_velocity: FloatArray
) -> FloatArray:
    """Leg joint rates that keep the sole still while the base moves: −J_leg⁻¹·J_base·v_base.

    Args:
        jacobian_leg: Sole Jacobian (6, n_leg) over the leg's joint columns,
            LOCAL_WORLD_ALIGNED (linear rows first).
        jacobian_base: Sole Jacobian (6, 6) over the free flyer's columns.
        base_velocity: Free-flyer velocity (6,) in pinocchio's base-frame convention,
            linear [m/s] then angular [rad/s].

    Returns:
        Leg joint rates (n_leg,) in [rad/s] (least squares for a singular leg).
    """
    return _solve_leg(jacobian_leg, -(jacobian_base @ base_velocity))


def _solve_leg(jacobian_leg: FloatArray, rhs: FloatArray) -> FloatArray:
    """J_leg⁻¹·rhs for a square, regular leg Jacobian; least squares otherwise."""
    rows, columns = jacobian_leg.shape
    if rows == columns:
        try:
            return np.asarray(np.linalg.solve(jacobian_leg, rhs), dtype=float)
        except np.linalg.LinAlgError:
            pass
    solution, *_ = np.linalg.lstsq(jacobian_leg, rhs, rcond=None)
    return np.asarray(solution, dtype=float)
