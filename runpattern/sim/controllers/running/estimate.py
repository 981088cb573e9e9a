"""One pinocchio pass per control step: CoM, sole poses, velocities, Jacobians, J̇·v.

pybullet's ``calculateJacobian`` on a floating base did not match finite
differences (0.02–0.05 m/rad off, docs/controller.md), so every kinematic
quantity the stabilised controller needs comes from pinocchio, from the
measured base state and joint angles. Pinocchio's free-flyer velocity is
expressed in the base frame, the backend's in the world: v = [Rᵀ·v_base,
Rᵀ·ω, q̇].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import SimulationError
from runpattern.robot.model import BASE_NV, RobotModel, import_pinocchio
from runpattern.side import SIDES

from ...backend import BaseState

__all__ = ["MeasuredState", "StateEstimator", "rotation_from_xyzw"]

FloatArray = NDArray[np.float64]


def rotation_from_xyzw(quaternion_xyzw: FloatArray) -> FloatArray:
    """Rotation matrix (3, 3) of a unit quaternion (x, y, z, w)."""
    x, y, z, w = (float(c) for c in quaternion_xyzw)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@dataclass(frozen=True)
class MeasuredState:
    """What the controller knows at one step, all in world axes.

    Attributes:
        base_position_in_world: Base link origin (3,) in [m].
        base_rotation_in_world: Base orientation (3, 3).
        base_velocity_in_world: Base link origin velocity (3,) in [m/s].
        base_rpy_rad: Base roll, pitch, yaw (3,) in [rad].
        base_angular_velocity_in_world: (3,) in [rad/s].
        com_in_world: Whole-body CoM (3,) in [m].
        mass_velocity_in_world: Its velocity (3,) in [m/s].
        sole_position_in_world: Sole centres, (2, 3) in [m], rows left, right.
        sole_rotation_in_world: Sole orientations, (2, 3, 3).
        sole_velocity_in_world: Sole origin velocities, (2, 3) in [m/s].
        leg_jacobians: Sole Jacobians over each leg's own joint columns, (2, 6, n_leg),
            LOCAL_WORLD_ALIGNED, linear rows first.
        base_jacobians: Sole Jacobians over the free flyer's columns, (2, 6, 6),
            LOCAL_WORLD_ALIGNED, linear rows first; the columns take pinocchio's
            base-frame velocity [Rᵀ·v_base, Rᵀ·ω].
        sole_drift_acceleration_in_world: Sole accelerations at zero generalised
            acceleration, J̇·v, (2, 6), linear [m/s²] (classical) then angular
            [rad/s²], world axes.
        gravity_torques_Nm: Joint rows of the generalised gravity g(q), in the
            controller's joint order, (n,) in [N·m]: the torque each joint needs to
            hold the links beyond it against gravity.
    """

    base_position_in_world: FloatArray
    base_rotation_in_world: FloatArray
    base_velocity_in_world: FloatArray
    base_rpy_rad: FloatArray
    base_angular_velocity_in_world: FloatArray
    com_in_world: FloatArray
    mass_velocity_in_world: FloatArray
    sole_position_in_world: FloatArray
    sole_rotation_in_world: FloatArray
    sole_velocity_in_world: FloatArray
    leg_jacobians: FloatArray
    base_jacobians: FloatArray
    sole_drift_acceleration_in_world: FloatArray
    gravity_torques_Nm: FloatArray


class StateEstimator:
    """Kinematics of the measured state with pinocchio.

    Args:
        robot: The robot model (pinocchio, free flyer at the base link).
        joint_names: Actuated joints in the order of the controller's arrays.

    Raises:
        SimulationError: The joint names are not the robot's actuated joints.
    """

    def __init__(self, robot: RobotModel, joint_names: tuple[str, ...]) -> None:
        if sorted(joint_names) != sorted(robot.joint_names):
            raise SimulationError(
                f"controller joints {joint_names} are not the robot's joints {robot.joint_names}"
            )
        self._pin: Any = import_pinocchio()
        self.robot = robot
        self.joint_names = joint_names
        self._data = robot.model.createData()
        # to_model[i]: pinocchio index of array joint i.
        self.to_model = np.array([robot.joint_index(n) for n in joint_names])
        self.leg_array_indices = tuple(
            np.array([joint_names.index(n) for n in robot.leg(side.value).joint_names])
            for side in SIDES
        )
        self._leg_columns = tuple(
            BASE_NV + self.to_model[indices] for indices in self.leg_array_indices
        )
        self._sole_ids = tuple(robot.frame_id(robot.sole_frame(side.value)) for side in SIDES)
        self._q = robot.zero_configuration()
        self._v = np.zeros(robot.model.nv)
        self._zero_acceleration = np.zeros(robot.model.nv)

    def configuration(
        self, base: BaseState, q_rad: FloatArray, dq_rad_s: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """Pinocchio (q, v) of a measured state."""
        return self._configuration(base, q_rad, dq_rad_s, rotation_from_xyzw(base.orientation_xyzw))

    def _configuration(
        self, base: BaseState, q_rad: FloatArray, dq_rad_s: FloatArray, rotation: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """:meth:`configuration` with the base rotation (3, 3) already computed."""
        q = self._q.copy()
        q[:3] = base.position_in_world
        q[3:7] = base.orientation_xyzw
        q[7 + self.to_model] = q_rad
        v = self._v.copy()
        v[:3] = rotation.T @ base.linear_velocity_in_world
        v[3:6] = rotation.T @ base.angular_velocity_in_world
        v[BASE_NV + self.to_model] = dq_rad_s
        return q, v

    def frame_position_in_world(self, frame_id: int) -> FloatArray:
        """A frame's origin (3,) in [m] at the state of the last :meth:`measure`."""
        return np.array(self._data.oMf[frame_id].translation, dtype=float)

    def measure(self, base: BaseState, q_rad: FloatArray, dq_rad_s: FloatArray) -> MeasuredState:
        """Run the kinematics once and collect the controller's quantities."""
        pin, model, data = self._pin, self.robot.model, self._data
        rotation = rotation_from_xyzw(base.orientation_xyzw)
        q, v = self._configuration(base, q_rad, dq_rad_s, rotation)
        # Kinematics to the acceleration level at zero acceleration: data.a is then J̇·v.
        com = np.array(
            pin.centerOfMass(model, data, q, v, self._zero_acceleration, False), dtype=float
        )
        com_velocity = np.array(data.vcom[0], dtype=float)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        n_sides = len(self._sole_ids)
        positions = np.empty((n_sides, 3))
        rotations = np.empty((n_sides, 3, 3))
        velocities = np.empty((n_sides, 3))
        jacobians = np.empty((n_sides, 6, len(self._leg_columns[0])))
        bases = np.empty((n_sides, 6, BASE_NV))
        drifts = np.empty((n_sides, 6))
        world = pin.LOCAL_WORLD_ALIGNED
        for row, (frame, columns) in enumerate(zip(self._sole_ids, self._leg_columns, strict=True)):
            jacobian = pin.getFrameJacobian(model, data, frame, world)
            placement = data.oMf[frame]
            positions[row] = placement.translation
            rotations[row] = placement.rotation
            velocities[row] = jacobian[:3] @ v
            jacobians[row] = jacobian[:, columns]
            bases[row] = jacobian[:, :BASE_NV]
            drifts[row] = pin.getFrameClassicalAcceleration(model, data, frame, world).vector
        gravity = np.asarray(pin.computeGeneralizedGravity(model, data, q), dtype=float)
        return MeasuredState(
            base_position_in_world=np.asarray(base.position_in_world, dtype=float),
            base_rotation_in_world=rotation,
            base_velocity_in_world=np.asarray(base.linear_velocity_in_world, dtype=float),
            base_rpy_rad=np.asarray(base.rpy_rad, dtype=float),
            base_angular_velocity_in_world=np.asarray(base.angular_velocity_in_world, dtype=float),
            com_in_world=com,
            mass_velocity_in_world=com_velocity,
            sole_position_in_world=positions,
            sole_rotation_in_world=rotations,
            sole_velocity_in_world=velocities,
            leg_jacobians=jacobians,
            base_jacobians=bases,
            sole_drift_acceleration_in_world=drifts,
            gravity_torques_Nm=gravity[BASE_NV + self.to_model],
        )
