"""A humanoid loaded from its description into pinocchio (imported lazily).

The URDF is read with a free-flyer root at the body link, so the configuration
vector is q = [base position (3) in [m], base quaternion (x, y, z, w),
actuated joint angles in pinocchio order in [rad]] and the velocity vector
v = [base linear (3), base angular (3), joint rates]. Offset frames of the
description (soles, wrists) are added to the model; the actuators' reflected
rotor inertia (gear_ratio² × rotor inertia) is set as ``model.armature``.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from runpattern.errors import RobotDescriptionError

from .actuators import ActuatorTable, load_actuator_table
from .description import (
    ArmSpec,
    FrameSpec,
    LegSpec,
    RobotDescription,
    closest_names,
    load_robot_description,
)
from .masses import check_link_masses, stand_in_inertias

__all__ = [
    "BASE_NQ",
    "BASE_NV",
    "IDENTITY_QUATERNION_XYZW",
    "FramePose",
    "JointAxis",
    "RobotModel",
    "body_rotation_in_root_link",
    "import_pinocchio",
]

FloatArray = NDArray[np.float64]

#: Entries of q taken by the free-flyer root: position (3) and quaternion (4).
BASE_NQ = 7
#: Quaternion (x, y, z, w) of the upright, unrotated base.
IDENTITY_QUATERNION_XYZW = np.array([0.0, 0.0, 0.0, 1.0])
#: Entries of v taken by the free-flyer root: linear (3) and angular (3) velocity.
BASE_NV = 6


def import_pinocchio() -> Any:
    """Import pinocchio on first use, so that pattern generation never needs it.

    Returns:
        The ``pinocchio`` module.

    Raises:
        RobotDescriptionError: pinocchio is not installed (with the install command).
    """
    try:
        return importlib.import_module("pinocchio")
    except ImportError as exc:
        raise RobotDescriptionError(
            "the robot model needs pinocchio, which is not installed: `pip install pin`"
        ) from exc


@dataclass(frozen=True)
class FramePose:
    """Pose of a frame in the world.

    Attributes:
        position_in_world: Origin, (3,) in [m].
        rotation_in_world: Rotation matrix (3, 3) from frame to world axes.
    """

    position_in_world: FloatArray
    rotation_in_world: FloatArray


@dataclass(frozen=True)
class JointAxis:
    """Axis of a 1-DoF joint in the world.

    Attributes:
        direction_in_world: Unit vector (3,): rotation axis of a revolute joint,
            sliding direction of a prismatic one.
        origin_in_world: The joint frame's origin (3,) in [m], on the axis.
        revolute: True for a revolute joint, False for a prismatic one.
    """

    direction_in_world: FloatArray
    origin_in_world: FloatArray
    revolute: bool


class RobotModel:
    """A robot description with its pinocchio model.

    Attributes:
        description: The checked robot description.
        actuators: The actuator table, or None when the description has none.
        model: The pinocchio model (free-flyer root).
        data: A pinocchio data object used by this class's computations.
    """

    def __init__(self, description: RobotDescription) -> None:
        """Load the URDF of ``description`` into pinocchio.

        Args:
            description: A description from :func:`load_robot_description`.

        Raises:
            RobotDescriptionError: The URDF fails to load, a joint has more than one
                degree of freedom, or a leg is not a serial chain from the body.
        """
        pin = import_pinocchio()
        self._pin = pin
        self.description = description
        self.model = _build_model(pin, description)
        self._add_frames(description)
        self.actuators = _load_actuators(description, self.joint_names)
        if self.actuators is not None:
            self._set_armature(self.actuators)
        self.data = self.model.createData()
        self._check_legs()
        self._check_arms()

    @classmethod
    def load(cls, robot_yaml: Path | str) -> RobotModel:
        """Read ``robot.yaml`` and load the robot it describes.

        Args:
            robot_yaml: Path of the description.

        Returns:
            The loaded robot.
        """
        return cls(load_robot_description(robot_yaml))

    # ------------------------------------------------------------------ layout

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Actuated joint names in pinocchio order (the order of q[7:] and v[6:])."""
        return tuple(self.model.names[i] for i in range(2, self.model.njoints))

    @property
    def n_joints(self) -> int:
        """Number of actuated joints."""
        return int(self.model.njoints) - 2

    def joint_id(self, joint_name: str) -> int:
        """Pinocchio joint index of ``joint_name`` (error naming the valid joints)."""
        if joint_name not in self.joint_names:
            raise RobotDescriptionError(
                f"joint {joint_name!r} not in robot {self.description.name!r}; valid joints: "
                f"{', '.join(closest_names(joint_name, self.joint_names))}"
            )
        return int(self.model.getJointId(joint_name))

    def joint_index(self, joint_name: str) -> int:
        """Index of ``joint_name`` among :attr:`joint_names` (q[7 + i], v[6 + i])."""
        return self.joint_id(joint_name) - 2

    def frame_id(self, frame_name: str) -> int:
        """Pinocchio frame index of ``frame_name`` (error naming the valid frames)."""
        if not self.model.existFrame(frame_name):
            valid = [f.name for f in self.model.frames]
            raise RobotDescriptionError(
                f"frame {frame_name!r} not in robot {self.description.name!r}; valid frames: "
                f"{', '.join(closest_names(frame_name, valid))}"
            )
        return int(self.model.getFrameId(frame_name))

    @property
    def lower_limits_rad(self) -> FloatArray:
        """Lower position limit of each actuated joint, (n_joints,) in [rad]."""
        return np.asarray(self.model.lowerPositionLimit[BASE_NQ:], dtype=float).copy()

    @property
    def upper_limits_rad(self) -> FloatArray:
        """Upper position limit of each actuated joint, (n_joints,) in [rad]."""
        return np.asarray(self.model.upperPositionLimit[BASE_NQ:], dtype=float).copy()

    @property
    def velocity_limits_rad_s(self) -> FloatArray:
        """URDF velocity limit of each actuated joint, (n_joints,) in [rad/s]."""
        return np.asarray(self.model.velocityLimit[BASE_NV:], dtype=float).copy()

    @property
    def effort_limits_Nm(self) -> FloatArray:
        """URDF effort limit of each actuated joint, (n_joints,) in [N·m]."""
        return np.asarray(self.model.effortLimit[BASE_NV:], dtype=float).copy()

    @property
    def armature_kgm2(self) -> FloatArray:
        """Reflected rotor inertia of each actuated joint, (n_joints,) in [kg·m²]."""
        return np.asarray(self.model.armature[BASE_NV:], dtype=float).copy()

    def neutral_joint_angles_rad(self) -> FloatArray:
        """Zero angle for every joint, moved into its limits where 0 lies outside, in [rad]."""
        return np.clip(np.zeros(self.n_joints), self.lower_limits_rad, self.upper_limits_rad)

    def zero_configuration(self) -> FloatArray:
        """Configuration with the base at the origin, upright, and every joint angle 0."""
        return self.q_from(np.zeros(3), IDENTITY_QUATERNION_XYZW, np.zeros(self.n_joints))

    def q_from(
        self,
        position_base_in_world: FloatArray,
        quaternion_base_xyzw: FloatArray,
        joint_angles_rad: FloatArray | Mapping[str, float],
    ) -> FloatArray:
        """Assemble a configuration vector.

        Args:
            position_base_in_world: Base origin (3,) in [m].
            quaternion_base_xyzw: Base orientation as a unit quaternion (x, y, z, w).
            joint_angles_rad: All n_joints angles in pinocchio order, or a mapping of
                some joint names to angles (the others at their neutral angle), in [rad].

        Returns:
            q of size nq.
        """
        if isinstance(joint_angles_rad, Mapping):
            angles = self.neutral_joint_angles_rad()
            for name, value in joint_angles_rad.items():
                angles[self.joint_index(name)] = value
        else:
            angles = np.asarray(joint_angles_rad, dtype=float)
        return np.concatenate([position_base_in_world, quaternion_base_xyzw, angles])

    # ------------------------------------------------------------------ physics

    @property
    def total_mass_kg(self) -> float:
        """Sum of all link masses, in [kg]."""
        return float(self._pin.computeTotalMass(self.model))

    def com_in_world(self, q: FloatArray) -> FloatArray:
        """Whole-body centre of mass at configuration q, (3,) in [m]."""
        return np.asarray(self._pin.centerOfMass(self.model, self.data, q, False), dtype=float)

    def com_jacobian(self, q: FloatArray) -> FloatArray:
        """d(CoM)/dv at q, (3, nv) in [m] per unit of v."""
        return np.asarray(self._pin.jacobianCenterOfMass(self.model, self.data, q), dtype=float)

    def frame_pose(self, q: FloatArray, frame_name: str) -> FramePose:
        """World pose of a frame at configuration q."""
        pin = self._pin
        frame = self.frame_id(frame_name)
        pin.framesForwardKinematics(self.model, self.data, q)
        placement = self.data.oMf[frame]
        return FramePose(
            position_in_world=np.array(placement.translation, dtype=float),
            rotation_in_world=np.array(placement.rotation, dtype=float),
        )

    def frame_jacobian(self, q: FloatArray, frame_name: str) -> FloatArray:
        """Jacobian (6, nv) of a frame, linear rows first, axes of the world at the frame.

        Uses pinocchio's LOCAL_WORLD_ALIGNED convention: the linear rows give the
        velocity of the frame origin in [m/s] per unit of v.
        """
        pin = self._pin
        frame = self.frame_id(frame_name)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        return np.asarray(
            pin.getFrameJacobian(self.model, self.data, frame, pin.LOCAL_WORLD_ALIGNED),
            dtype=float,
        )

    def joint_axis(self, q: FloatArray, joint_name: str) -> JointAxis:
        """Axis of a joint at configuration q, read from its Jacobian column.

        At the joint's own origin a revolute column is (0, axis) and a prismatic
        one (axis, 0), whatever the URDF's axis convention.
        """
        pin = self._pin
        joint = self.joint_id(joint_name)
        pin.computeJointJacobians(self.model, self.data, q)
        column = np.asarray(
            pin.getJointJacobian(self.model, self.data, joint, pin.LOCAL_WORLD_ALIGNED),
            dtype=float,
        )[:, self.model.joints[joint].idx_v]
        revolute = bool(np.linalg.norm(column[3:]) > np.linalg.norm(column[:3]))
        direction = column[3:] if revolute else column[:3]
        return JointAxis(
            direction_in_world=direction / np.linalg.norm(direction),
            origin_in_world=np.array(self.data.oMi[joint].translation, dtype=float),
            revolute=revolute,
        )

    def sole_frame(self, side: str) -> str:
        """Sole frame name of the ``left`` or ``right`` leg."""
        return self.leg(side).sole.name

    def wrist_frame(self, side: str) -> str:
        """Wrist frame name of the ``left`` or ``right`` arm."""
        return self.arm(side).wrist.name

    def leg(self, side: str) -> LegSpec:
        """The leg of one side (``left`` or ``right``)."""
        return self.description.legs[_side_index(side)]

    def arm(self, side: str) -> ArmSpec:
        """The arm of one side; RobotDescriptionError for a robot without arms."""
        if self.description.arms is None:
            raise RobotDescriptionError(f"robot {self.description.name!r} has no arms")
        return self.description.arms[_side_index(side)]

    # ------------------------------------------------------------------ set-up

    def _add_frames(self, description: RobotDescription) -> None:
        specs = [leg.sole for leg in description.legs]
        if description.arms is not None:
            specs += [arm.wrist for arm in description.arms]
        for spec in specs:
            if spec.parent_link is not None:
                self._add_offset_frame(spec)

    def _add_offset_frame(self, spec: FrameSpec) -> None:
        pin = self._pin
        parent = self.model.frames[self.model.getFrameId(spec.parent_link, pin.BODY)]
        offset = pin.SE3(np.eye(3), np.asarray(spec.offset_m, dtype=float))
        frame = pin.Frame(
            spec.name,
            parent.parentJoint,
            int(self.model.getFrameId(spec.parent_link, pin.BODY)),
            parent.placement * offset,
            pin.FrameType.OP_FRAME,
        )
        self.model.addFrame(frame)

    def _set_armature(self, actuators: ActuatorTable) -> None:
        for actuator in actuators.actuators:
            index = BASE_NV + self.joint_index(actuator.joint_name)
            self.model.armature[index] = actuator.reflected_inertia_kgm2

    def _check_arms(self) -> None:
        for arm in self.description.arms or ():
            wrist_joint = int(self.model.frames[self.frame_id(arm.wrist.name)].parentJoint)
            moving = {int(j) for j in self.model.supports[wrist_joint]}
            for name in arm.swing_joint_names:
                if self.joint_id(name) not in moving:
                    raise RobotDescriptionError(
                        f"arms.{arm.side}.swing_joints: {name!r} does not move the wrist "
                        f"frame {arm.wrist.name!r}"
                    )

    def _check_legs(self) -> None:
        for leg in self.description.legs:
            ids = [self.joint_id(name) for name in leg.joint_names]
            parents = [1, *ids[:-1]]
            for name, joint, parent in zip(leg.joint_names, ids, parents, strict=True):
                if int(self.model.parents[joint]) != parent:
                    raise RobotDescriptionError(
                        f"legs.{leg.side}.joints: {name!r} does not follow "
                        f"{self.model.names[parent]!r} in a serial chain from the body; "
                        "list the leg's joints from hip to ankle"
                    )
            sole_joint = int(self.model.frames[self.frame_id(leg.sole.name)].parentJoint)
            if sole_joint != ids[-1]:
                raise RobotDescriptionError(
                    f"legs.{leg.side}.sole_frame: {leg.sole.name!r} is moved by joint "
                    f"{self.model.names[sole_joint]!r}, not by the leg's last joint "
                    f"{leg.joint_names[-1]!r}"
                )


def _side_index(side: str) -> int:
    if side not in ("left", "right"):
        raise RobotDescriptionError(f"side = {side!r}: valid sides: left, right")
    return 0 if side == "left" else 1


def _build_model(pin: Any, description: RobotDescription) -> Any:
    try:
        model = pin.buildModelFromUrdf(str(description.urdf_path), pin.JointModelFreeFlyer())
    except (RuntimeError, ValueError) as exc:
        raise RobotDescriptionError(
            f"{description.urdf_path}: pinocchio cannot load it: {exc}"
        ) from exc
    for joint_id in range(2, model.njoints):
        if model.joints[joint_id].nq != 1 or model.joints[joint_id].nv != 1:
            raise RobotDescriptionError(
                f"{description.urdf_path}: joint {model.names[joint_id]!r} has "
                f"{model.joints[joint_id].nq} position coordinates; only 1-DoF joints "
                "(revolute, prismatic) are supported"
            )
    # Joints moving only links of mass 0 get the simulator's stand-in body (masses.py).
    stand_in_inertias(pin, model, check_link_masses(description.urdf_path))
    if description.body_frame_rotation_rpy_rad is not None:
        _rotate_root(pin, model, body_rotation_in_root_link(description))
    return model


def body_rotation_in_root_link(description: RobotDescription) -> FloatArray:
    """Rotation (3, 3) of the body frame relative to the root link (identity if not given).

    The columns are the body's x (forward), y (left) and z (up) axes in the root
    link's frame, from ``robot.yaml``'s ``body_frame_rotation_rpy_rad``
    (roll, pitch, yaw about fixed axes X-Y-Z, R = Rz(yaw)·Ry(pitch)·Rx(roll)).
    """
    rpy = description.body_frame_rotation_rpy_rad
    if rpy is None:
        return np.eye(3)
    roll, pitch, yaw = rpy
    cr, sr, cp, sp, cy, sy = (
        np.cos(roll),
        np.sin(roll),
        np.cos(pitch),
        np.sin(pitch),
        np.cos(yaw),
        np.sin(yaw),
    )
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    return np.asarray(rz @ ry @ rx, dtype=float)


def _rotate_root(pin: Any, model: Any, rotation_body_in_link: FloatArray) -> None:
    """Make the free flyer carry the body frame instead of the root link's frame.

    Everything attached to the root joint is given in the root link's frame L;
    with the body frame B = L·R (R the body axes in L), each such placement X
    becomes (B⁻¹L)·X = Rᵀ·X: the child joints' placements, the frames on the
    root joint and the root's inertia. The root link's own frame then lies at
    Rᵀ from the free flyer, so it still names the URDF's link.
    """
    link_in_body = pin.SE3(np.asarray(rotation_body_in_link, dtype=float).T, np.zeros(3))
    for joint_id in range(2, model.njoints):
        if int(model.parents[joint_id]) == 1:
            model.jointPlacements[joint_id] = link_in_body * model.jointPlacements[joint_id]
    for index in range(len(model.frames)):
        frame = model.frames[index]
        if int(frame.parentJoint) == 1 and frame.type != pin.FrameType.JOINT:
            frame.placement = link_in_body * frame.placement
            model.frames[index] = frame
    model.inertias[1] = model.inertias[1].se3Action(link_in_body)


def _load_actuators(
    description: RobotDescription, joint_names: tuple[str, ...]
) -> ActuatorTable | None:
    if description.actuators_path is None:
        return None
    return load_actuator_table(description.actuators_path, joint_names)
