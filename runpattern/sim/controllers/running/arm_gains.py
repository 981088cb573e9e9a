"""Arm joint gains of the stabilised controller, from each joint's inertia (rotor included).

The arms swing at the stride frequency f = 1 / (2·(T_support + T_flight)), and
a PD-held joint of inertia I follows a target well below its natural frequency
ω_n = sqrt(kp/I) only if it is well damped. Hand-set light gains (wrists kp 5,
kv 0.05 on 0.0166 kg·m², 0.011 of it rotor) resonated at 2.76 Hz with damping
ratio 0.087, close to the 3.44 Hz step frequency, and the hands swung stop to
stop (docs/controller.md, "Arms"). Here every arm joint gets
kp = I·ω_n², kv = 2·ζ·I·ω_n (:func:`runpattern.robot.gains.gains_from_inertia`'s
rule) with ω_n = ARM_BANDWIDTH_PER_STRIDE × 2π·f and ζ = ARM_DAMPING_RATIO,
I the joint's effective inertia at the controller's posture, reflected rotor
inertia included (:func:`arm_inertias_kgm2`), and each gain pair is checked
against the discrete stability bound at the control step.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import RobotDescriptionError, SimulationError
from runpattern.robot.gains import check_pd_stability
from runpattern.robot.model import BASE_NV, IDENTITY_QUATERNION_XYZW, RobotModel, import_pinocchio

from ..gains import PDGain

__all__ = [
    "ARM_BANDWIDTH_PER_STRIDE",
    "ARM_DAMPING_RATIO",
    "arm_gains",
    "arm_inertias_kgm2",
    "stride_angular_frequency_rad_s",
]

FloatArray = NDArray[np.float64]

ARM_BANDWIDTH_PER_STRIDE = 10.0
"""Arm natural frequency ω_n as a multiple of the stride angular frequency (dimensionless)."""

ARM_DAMPING_RATIO = 0.8
"""Damping ratio ζ of every arm joint (dimensionless, ≥ 0.7)."""


def stride_angular_frequency_rad_s(support_time_s: float, flight_time_s: float) -> float:
    """2π / (2·(T_support + T_flight)) in [rad/s]: one stride is two steps."""
    return 2.0 * math.pi / (2.0 * (support_time_s + flight_time_s))


def arm_inertias_kgm2(
    robot: RobotModel,
    posture_rad: FloatArray,
    arm_joints: Iterable[str],
    rotor_share: float = 1.0,
) -> dict[str, float]:
    """Effective inertia in [kg·m²] of each arm joint at a posture, rotors included.

    The inertia a joint's own torque meets while the other joints move freely,
    1 / (M⁻¹)_ii of the joint-space inertia M (links by pinocchio's CRBA, plus the
    reflected rotor inertia on the diagonal). It is at most the diagonal M_ii, much
    less for a light distal joint coupled to its neighbours: gains on M_ii made the
    HRP1 wrists and fingers diverge without the rotors modelled.

    Args:
        robot: The robot model (armature from its actuators.yaml, if any).
        posture_rad: Every actuated joint's angle in the robot's joint order (n,) in [rad].
        arm_joints: The joints wanted.
        rotor_share: Share of the reflected rotor inertia the simulated joint carries
            (1 with the rotors modelled, 0 without: gains for the inertia that is there).
    """
    pin = import_pinocchio()
    model = pin.Model(robot.model)
    model.armature[:] = 0.0
    q = robot.q_from(np.zeros(3), IDENTITY_QUATERNION_XYZW, posture_rad)
    mass_matrix = np.asarray(pin.crba(model, model.createData(), q), dtype=float)
    upper = np.triu(mass_matrix[BASE_NV:, BASE_NV:])  # CRBA fills the upper triangle
    joints = upper + np.triu(upper, 1).T + np.diag(rotor_share * robot.armature_kgm2)
    effective = 1.0 / np.diag(np.linalg.inv(joints))
    return {name: float(effective[robot.joint_index(name)]) for name in arm_joints}


def arm_gains(
    inertias_kgm2: Mapping[str, float], omega_n_rad_s: float, dt_s: float
) -> dict[str, PDGain]:
    """Gains kp = I·ω_n², kv = 2ζ·I·ω_n per arm joint, checked for stability at dt.

    Args:
        inertias_kgm2: Joint → inertia I in [kg·m²].
        omega_n_rad_s: Natural frequency ω_n in [rad/s].
        dt_s: Control step in [s].

    Raises:
        SimulationError: A gain pair diverges at dt (the joint and numbers named).
    """
    gains = {}
    for name, inertia in inertias_kgm2.items():
        kp = inertia * omega_n_rad_s**2
        kv = 2.0 * ARM_DAMPING_RATIO * inertia * omega_n_rad_s
        try:
            check_pd_stability(name, inertia, kp, kv, dt_s)
        except RobotDescriptionError as error:
            raise SimulationError(str(error)) from None
        gains[name] = PDGain(kp, kv)
    return gains
