"""Joint stops whose torque is known: a one-sided spring-damper at each position limit.

pybullet enforces a URDF joint's position limits with a constraint whose
torque it does not report, so a load carried by a stop would be missing from
every table. The backend therefore loads the robot with no position limit on
its actuated joints (:func:`urdf_without_limits`: pybullet adds a limit
constraint only to a joint whose lower limit does not exceed its upper limit)
and the simulate loop applies, on top of the controller's torque, the stop
torque of :class:`JointStops` (docs/controller.md, "Joint stops"):

* below the lower limit, δ = q_lower − q > 0: τ_stop = max(0, k·δ − c·q̇);
* above the upper limit, δ = q − q_upper > 0: τ_stop = −max(0, k·δ + c·q̇);
* inside the limits τ_stop = 0.

The stop only pushes (the max(0, ·)): it never pulls a joint back onto its
limit. Stiffness and damping of each joint follow from its inertia I (the
effective inertia the joint feels with every other joint and the base free,
rotor included) and the step Δt: k = (w/Δt)²·I and c = 2ζ·(w/Δt)·I with
w = :data:`STOP_FREQUENCY_TIMES_STEP` and ζ = :data:`STOP_DAMPING_RATIO`;
the explicit damping then satisfies c·Δt = 2ζw·I = I < 2·I, the discrete
bound of a damper applied once per step.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError

__all__ = [
    "STOP_DAMPING_RATIO",
    "STOP_FREQUENCY_TIMES_STEP",
    "JointStops",
    "urdf_joint_limits",
    "urdf_without_limits",
]

FloatArray = NDArray[np.float64]

STOP_FREQUENCY_TIMES_STEP = 0.5
"""Natural frequency of a joint on its stop times the step, w = ω_stop·Δt (dimensionless).

At Δt = 1 ms, ω_stop = 500 rad/s (80 Hz). A stepped spring-damper with damping
ratio 1 is stable for w < 2(√2 − 1) ≈ 0.83: w = 0.5 leaves a factor 2.7 on the
inertia the stiffness was sized for (docs/controller.md, "Joint stops")."""

STOP_DAMPING_RATIO = 1.0
"""Damping ratio ζ of a joint on its stop (dimensionless): critically damped, no bounce."""

LIMITED_JOINT_TYPES = ("revolute", "prismatic")
"""URDF joint types whose <limit> holds position limits (continuous joints have none)."""

NO_LIMIT_LOWER = 1.0
"""Lower limit written into the loader's URDF copy: above NO_LIMIT_UPPER, so no constraint."""

NO_LIMIT_UPPER = -1.0
"""Upper limit written into the loader's URDF copy (below NO_LIMIT_LOWER)."""


@dataclass(frozen=True)
class JointStops:
    """One-sided spring-damper stops at the position limits of every actuated joint.

    Arrays are in the backend's joint order, (n,) each.

    Attributes:
        lower_rad: Lower limits in [rad] (−inf: no stop).
        upper_rad: Upper limits in [rad] (+inf: no stop).
        stiffness_Nm_rad: Stop stiffness k in [N·m/rad].
        damping_Nms_rad: Stop damping c in [N·m·s/rad].
    """

    lower_rad: FloatArray
    upper_rad: FloatArray
    stiffness_Nm_rad: FloatArray
    damping_Nms_rad: FloatArray

    def __post_init__(self) -> None:
        shapes = {
            a.shape
            for a in (self.lower_rad, self.upper_rad, self.stiffness_Nm_rad, self.damping_Nms_rad)
        }
        if len(shapes) != 1:
            raise SimulationError(f"joint stop arrays differ in shape: {sorted(shapes)}")
        if np.any(self.lower_rad > self.upper_rad):
            raise SimulationError("a joint stop's lower limit lies above its upper limit")

    @classmethod
    def from_inertia(
        cls,
        lower_rad: FloatArray,
        upper_rad: FloatArray,
        inertia_kg_m2: FloatArray,
        dt_s: float,
    ) -> JointStops:
        """Stops sized for each joint's inertia I [kg·m²] and the step Δt [s].

        k = (w/Δt)²·I [N·m/rad], c = 2ζ·(w/Δt)·I [N·m·s/rad] with
        w = STOP_FREQUENCY_TIMES_STEP, ζ = STOP_DAMPING_RATIO.

        Raises:
            SimulationError: An inertia is not positive or the step is not positive.
        """
        inertia = np.asarray(inertia_kg_m2, dtype=float)
        if dt_s <= 0.0 or not np.all(inertia > 0.0):
            raise SimulationError(
                f"joint stops need positive inertias and step; got dt_s = {dt_s!r}, "
                f"smallest inertia {float(np.min(inertia, initial=math.inf))!r} kg·m²"
            )
        omega_rad_s = STOP_FREQUENCY_TIMES_STEP / dt_s
        return cls(
            lower_rad=np.asarray(lower_rad, dtype=float).copy(),
            upper_rad=np.asarray(upper_rad, dtype=float).copy(),
            stiffness_Nm_rad=omega_rad_s**2 * inertia,
            damping_Nms_rad=2.0 * STOP_DAMPING_RATIO * omega_rad_s * inertia,
        )

    @classmethod
    def none(cls, n_joints: int) -> JointStops:
        """No stop on any of n joints: every limit infinite (unit gains, never reached)."""
        inf = np.full(n_joints, math.inf)
        return cls(-inf, inf.copy(), np.ones(n_joints), np.ones(n_joints))

    def torques(self, q_rad: FloatArray, dq_rad_s: FloatArray) -> FloatArray:
        """Stop torque τ_stop (n,) in [N·m] at joint positions q [rad] and speeds q̇ [rad/s]."""
        lower = self.lower_rad
        # Depth past the nearer limit (> 0 outside) and the direction the stop pushes.
        depth = np.maximum(lower - q_rad, q_rad - self.upper_rad)
        direction = np.where(q_rad < lower, 1.0, -1.0)
        magnitude = self.stiffness_Nm_rad * depth - direction * self.damping_Nms_rad * dq_rad_s
        # The stop pushes back, never pulls.
        return np.where(depth > 0.0, direction * np.maximum(magnitude, 0.0), 0.0)


def _joints_by_name(root: ET.Element, joint_names: Sequence[str]) -> list[ET.Element]:
    """The URDF joint elements of the named joints, in that order."""
    joints = {joint.get("name", ""): joint for joint in root.findall("joint")}
    missing = [name for name in joint_names if name not in joints]
    if missing:
        raise SimulationError(f"joints {missing} are not in the URDF; valid: {sorted(joints)}")
    return [joints[name] for name in joint_names]


def _parse(urdf_text: str) -> ET.Element:
    try:
        return ET.fromstring(urdf_text)
    except ET.ParseError as exc:
        raise SimulationError(f"URDF does not parse: {exc}") from exc


def urdf_joint_limits(urdf_text: str, joint_names: Sequence[str]) -> tuple[FloatArray, FloatArray]:
    """Position limits (lower, upper) (n,) of the named joints as the URDF states them.

    Revolute limits are in [rad], prismatic ones in [m]; a continuous joint, or a
    limited joint whose <limit> gives no position bounds, gets (−inf, +inf).

    Raises:
        SimulationError: The URDF does not parse or lacks a named joint.
    """
    lower = np.full(len(joint_names), -math.inf)
    upper = np.full(len(joint_names), math.inf)
    for i, joint in enumerate(_joints_by_name(_parse(urdf_text), joint_names)):
        limit = joint.find("limit")
        if joint.get("type") not in LIMITED_JOINT_TYPES or limit is None:
            continue
        if limit.get("lower") is None and limit.get("upper") is None:
            continue
        lower[i] = float(limit.get("lower", "0"))
        upper[i] = float(limit.get("upper", "0"))
    return lower, upper


def urdf_without_limits(urdf_text: str, joint_names: Sequence[str]) -> str:
    """A copy of the URDF in which pybullet enforces no position limit on the named joints.

    The <limit> of each named revolute or prismatic joint keeps its effort and
    velocity but gets lower = NO_LIMIT_LOWER > upper = NO_LIMIT_UPPER: pybullet's
    URDF importer then adds no limit constraint (tests/sim/test_joint_stops.py
    drives a joint past its URDF limit to check it). Only for pybullet's loader:
    the limits themselves come from :func:`urdf_joint_limits`.

    Raises:
        SimulationError: The URDF does not parse or lacks a named joint.
    """
    root = _parse(urdf_text)
    for joint in _joints_by_name(root, joint_names):
        limit = joint.find("limit")
        if joint.get("type") in LIMITED_JOINT_TYPES and limit is not None:
            limit.set("lower", repr(NO_LIMIT_LOWER))
            limit.set("upper", repr(NO_LIMIT_UPPER))
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")
